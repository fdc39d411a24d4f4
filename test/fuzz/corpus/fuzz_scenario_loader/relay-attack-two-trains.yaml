name: relay-attack-two-trains
description: Attack on the RBC relay train 1 -> train 2, cutting trains 2 and 3 for 3 s
simulation:
  duration: 100
  sampling_period: 0.001
  seed: 1
trains:
  spacing: 8000
  leader:
    position: 24000
    velocity: 60
  followers:
    - position: 16000
      velocity: 55
    - position: 8000
      velocity: 65
    - position: 0
      velocity: 70
topology: chain
gusts:
  - train: 1
    model: harmonic
    frequency: 1.2
    state:
      - 1
      - 1
  - train: 2
    model: harmonic
    frequency: 2.3
    state:
      - 4
      - 2.5
  - train: 3
    model: harmonic
    frequency: 3.1
    state:
      - 3
      - 1.5
controller:
  disturbance_observer: local
  leader_acceleration: feedforward
  C:
    - 1
    - 1
  D:
    -
      - 0
      - 0
    -
      - -0.6
      - -0.6
  E:
    -
      - 0
      - 0
    -
      - -0.3
      - -0.3
  F:
    - -0.6
    - -0.6
amets:
  weights:
    - 0.85
    - 0.1
    - 0.05
  rho_min: 0.05
  rho_max: 0.3
  gamma: 0.1
  threshold: adaptive
  attack_period: 0.04
lmi:
  X1: 1
  X2: 21
  H1: 10
  H2: 1.65
  epsilon: 0.25
  varphi: 0.001
  Lambda: 5
  sigma: 0.005
gains:
  K:
    - 0.25
    - 1.0
  L:
    - 2.0
    - 2.0
detector:
  alpha: 2
  epsilon: 0.1
  period: 0.05
network:
  model: ideal
outputs:
  record_period: 0.1
attacks:
  - target: "relay:1->2"
    start: 40
    end: 43
