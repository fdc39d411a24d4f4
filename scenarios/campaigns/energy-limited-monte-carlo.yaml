# An energy-limited attacker, sampled. The paper's section 2.4 (Remark 4): "DoS attacks consume a
# huge amount of energy, yet energy of the attacker is limited", so an attacker denies one link at
# a time and only for a while. Each run is one denial burst on one follower's radio, starting
# uniformly in [20, 70) s and lasting uniformly [0.5, 6) s: 6 s is the energy budget assumed here
# (not a number from the paper). It straddles condition (31)'s bound of about 4.7 s of attack
# (1.17 fixed-period attempts per second at vartheta = 0.04 s over the 100 s run), and every burst
# outlasts the identification period tau_I = 0.05 s, as Remark 4 requires for detection.
# Asks: which share of such bursts is negligible, benign or severe, and for which target train?
#
# The base's attack gives `end: 34`, and an attack entry takes exactly one of end and duration
# (docs/scenarios.md, attacks). Sampling attacks[0].duration on top of that end would be refused,
# so the grid first replaces the whole entry with one in duration form (a single value: every run
# gets it); the sampled keys are applied after the grid and set its start, duration and target.
name: energy-limited-monte-carlo
description: 200 energy-limited denial bursts (start, duration <= 6 s, target follower sampled)
base: ../paper/attack-train3.yaml
seed: 1
grid:
  attacks[0]: [{target: "radio:3", start: 30, duration: 4}]
monte_carlo:
  runs: 200
  sample:
    attacks[0].start: {uniform: [20, 70]}      # s
    attacks[0].duration: {uniform: [0.5, 6]}   # s
    attacks[0].target: {choice: ["radio:1", "radio:2", "radio:3"]}
