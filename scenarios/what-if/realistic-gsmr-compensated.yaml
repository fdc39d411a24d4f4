# The mitigation for realistic-gsmr.yaml, with scenario keys only (docs/paper-reproduction.md):
#   * h = 0.2 s: at most 5 triggers per second, so the 2 x 65 ms per trigger cannot outrun the
#     4.8 kbit/s radio (train 2's downlink carries trains 1 and 3);
#   * tau_I = 1 s (identification 52 ms per second instead of per 50 ms), guard 0.5 s for the
#     delay jitter; attack_period (vartheta) 0.5 s < tau_I;
#   * slower gains K = [0.04, 0.4] (closed-loop poles -0.2, -0.2 instead of -0.5, -0.5) and
#     L = [0.5, 0.5] (A - lambda L C Hurwitz for every lambda > 0): a larger delay margin for the
#     1.15-2.72 s (median 1.24 s) a state sample is old when it arrives. These gains are
#     hand-picked, not certified by the LMIs (`railcosim gains` shows the Theorem 1 check).
#   * estimate_prediction: nominal. With samples 1.15-2.72 s old on arrival, predicting a neighbour's
#     estimate with its closed loop and the correction input it sent (the default) did worse when
#     measured (final errors 14-30 m instead of 0.6-1.2 m, before the fix that sends q after the
#     memory update).
# MEASURED (seed 1, issue 14 model: memory at t_0, maximum sample age 2.5 s): not diverged; 0
# queue drops; final position errors 2.6 / 4.3 / 5.1 m, peak 14 / 32 / 48 m; 0 + 1 + 4 false
# alarms (interference periods longer than the guard); 22 / 82 / 16 periodic attempts because a
# sample was older than 2.5 s (1.15-2.72 s latency on top of the leader's 1 s heartbeat; with
# max_sample_age 5 s the final errors were 4.8 / 14 / 11 m). The latency is that of the 567
# delivered state_sample copies, measured 2026-12-25 with `railcosim run THIS --out o` and
#   awk -F, '$3 == "state_sample" && $8 == "delivered" {print $9}' o/packets.csv | sort -g | sed -n '1p;$p'
# (1.1549 and 2.7212 s; estimates arrive 1.24-2.89 s old). The results are sensitive to any
# change: this bearer is at its limit. Costs: only 72-82 % of the samples are suppressed (the
# paper claims > 85 %), and with vartheta = 0.5 s condition (31)'s bound falls to 0.093 attempts
# per s, below the rate measured.
base: ../paper/attack-train3.yaml
name: realistic-gsmr-compensated
description: The attack on train 3 over realistic GSM-R, with h, tau_I and gains chosen for a 4.8 kbit/s bearer
network: {model: gsmr}
simulation: {duration: 100, sampling_period: 0.2}
outputs: {record_period: 0.2}
detector: {period: 1, guard: 0.5}
amets: {attack_period: 0.5}
gains: {K: [0.04, 0.4], L: [0.5, 0.5]}
controller: {estimate_prediction: nominal}
