# Table 2: the AMETS with its adaptive threshold degenerated to the fixed threshold
# rho = (rho_min + rho_max)/2; compare the trigger counts with no-attack.yaml over 100 s.
# Gains and Theorem 1: no-attack.yaml (rho_M = 0.175 is still far above the certifiable 0.0098).
# Measured (100 s): final |position error| 1.9e-7 / 1.5e-6 / 3.5e-5 m (trains 1-3), peak demanded
# acceleration 35.0 m/s^2.
base: no-attack.yaml
name: fixed-threshold
description: Paper Table 2, fixed trigger threshold (rho_min + rho_max)/2
amets:
  threshold: fixed
