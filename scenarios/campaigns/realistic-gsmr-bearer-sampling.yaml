# Which radio bearer rate and sampling period keep tracking over the realistic GSM-R network?
# The base (what-if/realistic-gsmr.yaml) loses tracking at 4.8 kbit/s CSD with h = 1 ms because
# the fixed-period attempts and identification relays overload the radio FIFOs. The grid raises
# the bearer rate from CSD (4.8 kbit/s) through 9.6 and 14.4 kbit/s to a 64 kbit/s channel and
# lowers the trigger rate with h = 1 ms (the base), 10 ms and 25 ms; seeds 1 and 2 draw different
# GSM-R delays and interference periods. h must divide the identification period tau_I = 50 ms and
# stay below the attack-time trigger period vartheta = 40 ms (the loader checks both), so 25 ms
# is the coarsest h this base allows. 4 rates x 3 periods x 2 seeds = 24 runs.
# MEASURED (2026-12-25, railcosim campaign, -j 2, 1.3 s on a loaded machine): all 24 runs diverge,
# between 44.8 and 70.3 s, and so do all 24 golden runs without the attack (44.8-78.6 s): neither
# a 13x faster bearer nor a 25x lower trigger rate keeps tracking. Past the bandwidth, the ~1.15 s
# end-to-end path of this preset is what breaks the loop; what-if/realistic-gsmr-compensated.yaml
# is the way out.
name: realistic-gsmr-bearer-sampling
description: Realistic GSM-R, radio rate (4.8-64 kbit/s) x sampling period (1, 10, 25 ms)
base: ../what-if/realistic-gsmr.yaml
grid:
  network.radio_rate: [4800, 9600, 14400, 64000]   # bit/s
  simulation.sampling_period: [0.001, 0.01, 0.025]  # s, h
seeds: [1, 2]
