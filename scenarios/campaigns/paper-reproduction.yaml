# The reproduction of the paper's section 4 (docs/paper-reproduction.md, first section): every
# case of the example with the certified-design gains K = [5.0 5.6], L = [40.5; 27.0] of
# no-attack.yaml, in both information models (docs/model.md 2.3a).
# One command regenerates the table of docs/paper-reproduction.md:
#   tools/paper-reproduction.sh results/paper-reproduction
# (it runs `railcosim campaign scenarios/campaigns/paper-reproduction.yaml --out DIR -j 2`, then
# reads DIR/campaign.sqlite).
# The zip walks the cases (one value per case in every list, in this order):
#   1 no-attack       no attack, local DOB, adaptive threshold, h = 1 ms (paper/no-attack.yaml; Figs. 4-5)
#   2 no-dob          the same without the disturbance observer (paper/no-attack-no-dob.yaml)
#   3 fixed           the fixed threshold (rho_min + rho_max)/2 = 0.175 (paper/fixed-threshold.yaml; Table 2)
#   4 h10ms           case 1 with h = 10 ms (record_period 0.1 s, vartheta 0.04 s and tau_I 0.05 s
#                     are whole multiples of it, and vartheta < tau_I, as the loader requires)
#   5 attack-train3   the base: train 3's radio denied on [30, 34) s (paper/attack-train3.yaml; Figs. 8-10, 13)
#   6 continuous      the leader's continuous-operation profile, no attack (paper/continuous-operation.yaml; Figs. 6-7)
#   7 attack-cont     the same with the three attacks of paper/attack-continuous.yaml (Figs. 11-12)
# `attacks: []` removes the base's attack. The profile of cases 1-5 is one cruise phase: the
# leader cruises after the last phase anyway, so it is the base's default constant speed (checked:
# no-attack.yaml with and without it writes identical timeseries.csv and packets.csv).
# The grid crosses the cases with controller.information: network (messages) and paper (the
# paper's instant knowledge). 7 cases x 2 information models, one seed (the base's, 1): 14 runs.
# The golden run of case 5 is case 1 of the same model, that of case 7 is case 6 (10 golden runs).
# MEASURED (railcosim campaign, -j 2, 2-core machine): 14 runs in about 1-2 s.
name: paper-reproduction
description: Paper section 4 with the certified gains, 7 cases x information model network/paper
base: ../paper/attack-train3.yaml
grid:
  controller.information: [network, paper]
zip:
  attacks:
    - []
    - []
    - []
    - []
    - [{target: "radio:3", start: 30, end: 34}]
    - []
    - [{target: "radio:3", start: 20, end: 21.5}, {target: "radio:2", start: 34.5, end: 36}, {target: "radio:3", start: 69.5, end: 70.5}]
  controller.disturbance_observer: [local, none, local, local, local, local, local]
  amets.threshold: [adaptive, adaptive, fixed, adaptive, adaptive, adaptive, adaptive]
  simulation.sampling_period: [0.001, 0.001, 0.001, 0.01, 0.001, 0.001, 0.001]   # s, h
  leader_profile:
    - {phases: [{phase: cruise, duration: 100}]}
    - {phases: [{phase: cruise, duration: 100}]}
    - {phases: [{phase: cruise, duration: 100}]}
    - {phases: [{phase: cruise, duration: 100}]}
    - {phases: [{phase: cruise, duration: 100}]}
    - {phases: [{phase: cruise, duration: 10}, {phase: traction, duration: 25, accel: 0.3}, {phase: cruise, duration: 15}, {phase: coast, duration: 20, accel: -0.05}, {phase: braking, duration: 20, accel: -0.4}, {phase: cruise, duration: 10}]}
    - {phases: [{phase: cruise, duration: 10}, {phase: traction, duration: 25, accel: 0.3}, {phase: cruise, duration: 15}, {phase: coast, duration: 20, accel: -0.05}, {phase: braking, duration: 20, accel: -0.4}, {phase: cruise, duration: 10}]}
