# Figures 11 and 12: attacks during continuous operation, in the traction phase, at the
# traction/idle transition and at the coast/braking transition (times follow
# continuous-operation.yaml: traction 10-35 s, cruise 35-50 s, coast 50-70 s, braking 70-90 s).
# Theorem 1 with the gains of no-attack.yaml: as for attack-train3.yaml, (31) with the Lambda = 313
# that (30) needs cannot admit these 4 s of attack. Measured (100 s): final |position error|
# 3.5e-6 / 1.9e-5 / 5.6e-5 m (trains 1-3), peak demanded acceleration 34.4 m/s^2.
base: continuous-operation.yaml
name: attack-continuous
description: Paper section 4, interruption attacks during continuous operation (figs. 11-12)
attacks:
  - {target: "radio:3", start: 20, end: 21.5}   # traction
  - {target: "radio:2", start: 34.5, end: 36}   # traction -> idle
  - {target: "radio:3", start: 69.5, end: 70.5} # coast -> braking
