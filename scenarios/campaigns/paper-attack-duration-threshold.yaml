# How long must the communication interruption of train 3 last before it matters, under the
# adaptive threshold of eq. (13) and under the fixed threshold of Table 2?
# The base attacks train 3's radio from t = 30 s; the grid ends the attack 1, 2, 4, 8 and 16 s
# later. Condition (31) bounds the fixed-period attempts at (epsilon - sigma)/((epsilon + Lambda)
# vartheta) = 1.17 per second, 117 in the 100 s run, i.e. about 4.7 s of attack at vartheta =
# 0.04 s (detector false alarms add attempts): the durations straddle the bound.
# Each point runs with seeds 1, 2, 3. The seeds drive the scenario's random streams (jamming
# losses, GSM-R delays); with this base's full denial on the ideal network the three runs of a
# point are expected to agree, so a difference between them would be a determinism bug.
# 5 durations x 2 thresholds x 3 seeds = 30 runs.
name: paper-attack-duration-threshold
description: Duration of the interruption attack on train 3 (1-16 s) x adaptive/fixed threshold
base: ../paper/attack-train3.yaml
grid:
  attacks[0].end: [31, 32, 34, 38, 46]   # s; start 30: durations 1, 2, 4, 8, 16 s
  amets.threshold: [adaptive, fixed]
replicates: 3
