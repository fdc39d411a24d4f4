# Which radio bearer rate and sampling period keep tracking over the realistic GSM-R network?
# The base (what-if/realistic-gsmr.yaml) loses tracking at 4.8 kbit/s CSD with h = 1 ms because
# the triggers and identification relays overload the radio FIFOs. The grid raises the bearer
# rate from CSD (4.8 kbit/s) through 9.6 and 14.4 kbit/s to a 64 kbit/s channel and lowers the
# trigger rate with h = 0.01 s and 0.1 s; seeds 1 and 2 draw different GSM-R delays and
# interference periods. 4 rates x 2 periods x 2 seeds = 16 runs.
name: realistic-gsmr-bearer-sampling
description: Realistic GSM-R, radio rate (4.8-64 kbit/s) x sampling period (0.01, 0.1 s)
base: ../what-if/realistic-gsmr.yaml
grid:
  network.radio_rate: [4800, 9600, 14400, 64000]   # bit/s
  simulation.sampling_period: [0.01, 0.1]          # s, h
seeds: [1, 2]
