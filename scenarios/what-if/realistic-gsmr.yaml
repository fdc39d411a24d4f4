# What if the paper's example runs over the realistic GSM-R network (preset realistic: 4.8 kbit/s
# CSD radio, 16-message radio FIFOs, 250 ms bearer + 10 ms core + 500 ms RBC per path, random
# extra delay and interference periods; ~1.15 s end to end for an idle path)?
# MEASURED (seed 1): tracking is lost. The run is marked diverged at t = 45.3 s (a position error
# exceeded the default limit s/2 = 4000 m); train 3 came within 2256 m of train 2. Cause: the radio
# links are overloaded, not the bare latency. One trigger sends a state sample and an estimate
# (39 B each on air = 65 ms each at 4.8 kbit/s) and every identification relay (31 B, 52 ms) goes
# out every tau_I = 50 ms, so the identification traffic alone exceeds the uplink capacity; with
# h = 1 ms the trains trigger ~10 times per second. The FIFOs stay full: 11 433 of 13 294 packet
# copies are dropped for a full queue (mostly radio_up:1-3), the state samples that get through
# are 1.16-4.7 s old (median 3.9 s), identification values arrive late, the detector raises
# 53-261 false alarms per train and the fixed-period attempts they cause (eq. 14) add more load.
# The observer predicts neighbour samples to "now" from their sampled_at stamps, which copes with
# a constant 1.02 s latency (measured: final errors <= 4.3 m at h = 0.1 s) but not with 2-4 s:
# with a constant 2.02 s latency it diverges at 68.7 s. See realistic-gsmr-compensated.yaml.
# GAINS: the hand-picked K = [0.25, 1.0], L = [2.0, 2.0] the paper scenarios used before issue 14
# (closed-loop poles -0.5, -0.5), kept here because every number above was measured with them.
# The certified gains of paper/no-attack.yaml (K = [5.0, 5.6]) fail sooner over this network:
# diverged at t = 12.15 s (velocity error 15 780 m/s), 3 222 of 3 710 copies dropped at full
# queues: faster gains act harder on samples seconds old.
base: ../paper/attack-train3.yaml
name: realistic-gsmr
description: The attack on train 3 over the realistic GSM-R network (4.8 kbit/s CSD, ~1.15 s end to end)
network: {model: gsmr}
gains: {K: [0.25, 1.0], L: [2.0, 2.0]}
