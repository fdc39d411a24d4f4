# Figures 8-10 and 13: a communication-interruption attack on train 3 (its radio is denied, so it
# hears neither train 2 nor, through it, the leader). README default scenario.
# 4 s of attack alone gives n(t0,t) = 4/0.04 = 100 fixed-period attempts in 100 s, below the bound
# of condition (31), (epsilon - sigma)/((epsilon + Lambda) vartheta) = 1.17 per second; detector
# false alarms add attempts: summary.json's condition31 reports the count of the run.
# That bound uses the paper's Lambda = 5; the gains of no-attack.yaml need Lambda >= 312.6 for (30),
# and then (31) admits 0.0196 retries/s (0.078 % of the time): Theorem 1 cannot cover this 4 s
# attack with them (see no-attack.yaml). Measured (100 s): final |position error| 6.3e-6 /
# 2.4e-5 / 7.9e-5 m (trains 1-3), peak demanded acceleration 34.4 m/s^2.
base: no-attack.yaml
name: attack-train3
description: Paper section 4, communication interruption attack on train 3 (figs. 8-10, 13)
attacks:
  - {target: "radio:3", start: 30, end: 34}
