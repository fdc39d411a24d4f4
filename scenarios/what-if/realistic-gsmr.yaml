# What if the paper's example runs over the realistic GSM-R network (preset realistic: 4.8 kbit/s
# CSD radio, 16-message radio FIFOs, 250 ms bearer + 10 ms core + 500 ms RBC per path, random
# extra delay and interference periods; ~1.15 s end to end for an idle path)?
# MEASURED (seed 1, 2026-12-25): tracking is lost. The run is marked diverged at t = 59.47 s:
# train 1's position error exceeded the default limit s/2 = 4000 m (it had come within 4000 m of
# the leader; trains 2 and 3 never came closer than 7978 m to the train ahead). The attack changes
# nothing here: without it the run diverges at 59.47 s too. Cause: the radio links are overloaded,
# not the bare latency. Every identification relay (31 B on air, 52 ms at 4.8 kbit/s) goes out
# every tau_I = 50 ms, so the identification traffic alone exceeds the uplink capacity: 4 814 of
# its 5 950 copies are dropped at full queues, the rest arrive late, so the detector flags the
# followers from t = 1.2-1.3 s on and keeps flagging them (beta_i = 1 for 41-54 s of the 59.5 s;
# 84-331 false alarms per train). While flagged, and whenever a source sample is older than
# controller.max_sample_age (2.5 s), AMETS makes the fixed-period attempts of eq. (14): a state
# sample and an estimate (39 B each on air = 65 ms each) every vartheta = 40 ms. Of the
# 1 452-1 459 state broadcasts per follower all but the hello (and one trigger of train 1) are
# such attempts: 1 040-1 352 under beta_i = 1, 106-410 for a missing sample. The FIFOs stay full:
# 15 347 of 17 660 packet copies are dropped for a full queue (88 % of them on radio_up:1-3), and
# the state samples that get through are 1.16-4.84 s old (median 3.96 s).
# With the same delays but no rate limit (network.preset=ideal: a constant 1.02 s) the run tracks:
# final errors <= 20 m, 2 false alarms. The observer predicts neighbour samples to "now" from
# their sampled_at stamps, which copes with a constant 1.02 s latency (at h = 0.1 s, tau_I = 1 s,
# vartheta = 0.1 s: final errors <= 7.8 m) but not with 2-4 s: with a constant 2.02 s latency it
# diverges at 61.4 s. See realistic-gsmr-compensated.yaml.
# GAINS: the hand-picked K = [0.25, 1.0], L = [2.0, 2.0] the paper scenarios used before issue 14
# (closed-loop poles -0.5, -0.5), kept here because every number above was measured with them.
# The certified gains of paper/no-attack.yaml (K = [5.0, 5.6]) fail sooner over this network:
# diverged at t = 22.73 s (train 3; velocity error 378 m/s), 5 772 of 6 610 copies dropped at
# full queues: faster gains act harder on samples seconds old.
base: ../paper/attack-train3.yaml
name: realistic-gsmr
description: The attack on train 3 over the realistic GSM-R network (4.8 kbit/s CSD, ~1.15 s end to end)
network: {model: gsmr}
gains: {K: [0.25, 1.0], L: [2.0, 2.0]}
