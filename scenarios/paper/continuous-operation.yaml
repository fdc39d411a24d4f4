# Figures 6 and 7: the leader in continuous operation, traction, cruise (idle), coasting and
# braking; no attack. The paper gives no numbers for the phases: these stay within CRH380 limits.
# Gains and Theorem 1: no-attack.yaml. Measured (100 s): final |position error| 1.3e-5 / 1.4e-5 /
# 5.4e-5 m (trains 1-3), peak demanded acceleration 34.4 m/s^2 (at the start, not from the profile).
base: no-attack.yaml
name: continuous-operation
description: Paper section 4, continuous operation (traction, idle, braking), no attack (figs. 6-7)
leader_profile:
  phases:
    - {phase: cruise,   duration: 10}
    - {phase: traction, duration: 25, accel: 0.3}    # 60 -> 67.5 m/s
    - {phase: cruise,   duration: 15}
    - {phase: coast,    duration: 20, accel: -0.05}  # -> 66.5 m/s
    - {phase: braking,  duration: 20, accel: -0.4}   # -> 58.5 m/s
    - {phase: cruise,   duration: 10}
