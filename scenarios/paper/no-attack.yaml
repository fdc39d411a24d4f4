# The paper's section 4 example (figures 4 and 5): one leader at constant speed and three
# followers on the path topology of Fig. 3, every follower hit by a harmonic gust, no attack,
# with the disturbance observer. Every other paper scenario inherits from this file.
name: no-attack
description: Paper section 4, no attack, with disturbance observer (figs. 4-5)

simulation:
  duration: 100          # s
  sampling_period: 0.001 # s, h (AMETS evaluation grid; not given in the paper)
  seed: 1

trains:
  spacing: 8000          # m, s in eq. (4)
  leader:    {position: 24000, velocity: 60}
  followers:
    - {position: 16000, velocity: 55}
    - {position: 8000,  velocity: 65}
    - {position: 0,     velocity: 70}

topology: chain          # L-bar = [[2,-1,0],[-1,2,-1],[0,-1,1]]

gusts:                   # chi_i and d_i(0) of section 4
  - {train: 1, model: harmonic, frequency: 1.2, state: [1, 1]}
  - {train: 2, model: harmonic, frequency: 2.3, state: [4, 2.5]}
  - {train: 3, model: harmonic, frequency: 3.1, state: [3, 1.5]}

controller:
  disturbance_observer: local     # local | literal (eqs. 16-18) | none
  leader_acceleration: feedforward
  C: [1, 1]
  D: [[0, 0], [-0.6, -0.6]]
  E: [[0, 0], [-0.3, -0.3]]
  F: [-0.6, -0.6]

amets:
  weights: [0.85, 0.1, 0.05]
  rho_min: 0.05
  rho_max: 0.3
  gamma: 0.1
  threshold: adaptive
  attack_period: 0.04    # s, vartheta

# Theorem 1's scalars as printed in section 4 (rho1, rho2 are not given: 1, 1), kept because the
# run records' condition (31) and the campaigns use them. With them Theorem 1 certifies nothing
# here, whatever the gains (`railcosim gains` shows each check and the trade-off):
#  * (28) fails for the paper's D, E independently of L, K: ED is not symmetric, lambda_min of
#    sym(mu) = -0.0074;
#  * (29) cannot hold for the trigger's rho_M = amets.rho_max = 0.3: the largest rho_M that the
#    corrected (29) certifies for any K with the poles of A - BK within 5 /s is 0.0098 (towards
#    0.015 as K grows without bound), 30 times less;
#  * (30) needs Lambda >= 312.6 for the gains below (the paper's 5 is far too small), and (31) with
#    Lambda = 313 admits (0.25 - 0.005)/((0.25 + 313) * 0.04) = 0.0196 retries/s, 0.078 % of the
#    time under attack: not the 4 s attack of attack-train3.yaml (4 %; with Lambda = 5, 4.67 %).
# The gains below are certified (verify ACCEPTED; joint (29)+(30) margin 1.90, (29) per mode
# 138, (30) per mode 1.96) for a trigger bound rho_M <= 0.0049 with the scalars the search found:
#   railcosim gains scenarios/paper/no-attack.yaml --set amets.rho_min=0.001
#     --set amets.rho_max=0.0049 --set lmi.X1=1e5 --set lmi.X2=12506 --set lmi.H1=1e5
#     --set lmi.H2=1e5 --set lmi.Lambda=313 --set lmi.rho1=17145 --set lmi.rho2=849
# (that trigger sends about 4 times the messages and converges as well).
lmi: {X1: 1, X2: 21, H1: 10, H2: 1.65, epsilon: 0.25, varphi: 0.001, Lambda: 5, sigma: 0.005}

# The design search of `railcosim gains` (docs/model.md 3.5: the scenario's data, no acceleration
# bound, the poles of A - BK within 5 /s) rounded: K = [4.988 5.623], L = [40.55; 27.03]. The
# paper prints L = [-1.2269, 0.2324], K = [-864.8314, -767.2462] as the solution of LMIs (51)-(52);
# with u = -K x_hat that K makes A - BK unstable. Measured here (100 s, network information
# model): final |position error| 3.6e-6 / 9.5e-7 / 3.2e-5 m (trains 1-3); 4 972 state samples
# sent; peak demanded acceleration 34.4 m/s^2 (train 1 at the
# start: k2 * 5 m/s plus the gust), far more than a train can brake or pull. No certified design
# within about 10 m/s^2 reaches 1 mm in 100 s from the paper's 5-10 m/s initial velocity errors
# (docs/model.md 3.5.3: with lmi.accel_max = 40, 10.3 m/s^2 peak, continuous operation ends 3 mm off).
gains:
  K: [5.0, 5.6]
  L: [40.5, 27.0]

detector:
  alpha: 2
  epsilon: 0.1
  period: 0.05           # s, tau_I > vartheta

network:
  model: ideal

outputs:
  record_period: 0.1     # s
