# What if the paper's line is a long one? 50 followers on the chain topology (train i hears trains
# i-1 and i+1), 8 km apart, starting 1 m/s above or below the leader's 60 m/s in turn, and the
# attacker denies the radio of train 25 in the middle of the line for 4 s: trains 25-50 then hear
# only one another, 26 trains cut off from the leader. The paper's gains and AMETS as in
# no-attack.yaml; the paper's gusts act on trains 1-3 only. Also the 50-train report rendered by
# test/outputs/extra.cmake (tools/check-report.sh).
# MEASURED (seed 1, 0.8 s of wall time, the certified gains of no-attack.yaml since issue 14):
# completed; all 26 cut-offs detected, train 25 after 0.002 s and each train further down
# tau_I = 0.05 s later (train 50 after 1.2 s), no false alarm; 968 copies dropped by the attack;
# 98.4 % of the samples suppressed (lowest 97.0 %, train 5). At 100 s the largest position error
# is 0.063 m (trains 47-50; peak 0.42 m, train 2); without the attack (--set 'attacks=[]')
# 0.078 m (train 50). With the earlier hand-picked gains K = [0.25, 1], L = [2, 2]: 3.7 m
# (peak 4.0 m, train 50), without the attack 1.0 m.
base: ../paper/no-attack.yaml
name: fifty-trains
description: 50 followers on a chain; the radio of train 25 denied for 4 s cuts off trains 25-50

trains:
  leader: {position: 400000, velocity: 60}
  followers:                     # train i at 8000 (50 - i) m
    - {position: 392000, velocity: 60}   # train 1
    - {position: 384000, velocity: 61}
    - {position: 376000, velocity: 59}
    - {position: 368000, velocity: 60}
    - {position: 360000, velocity: 61}
    - {position: 352000, velocity: 59}
    - {position: 344000, velocity: 60}
    - {position: 336000, velocity: 61}
    - {position: 328000, velocity: 59}
    - {position: 320000, velocity: 60}   # train 10
    - {position: 312000, velocity: 61}
    - {position: 304000, velocity: 59}
    - {position: 296000, velocity: 60}
    - {position: 288000, velocity: 61}
    - {position: 280000, velocity: 59}
    - {position: 272000, velocity: 60}
    - {position: 264000, velocity: 61}
    - {position: 256000, velocity: 59}
    - {position: 248000, velocity: 60}
    - {position: 240000, velocity: 61}   # train 20
    - {position: 232000, velocity: 59}
    - {position: 224000, velocity: 60}
    - {position: 216000, velocity: 61}
    - {position: 208000, velocity: 59}
    - {position: 200000, velocity: 60}   # train 25
    - {position: 192000, velocity: 61}
    - {position: 184000, velocity: 59}
    - {position: 176000, velocity: 60}
    - {position: 168000, velocity: 61}
    - {position: 160000, velocity: 59}   # train 30
    - {position: 152000, velocity: 60}
    - {position: 144000, velocity: 61}
    - {position: 136000, velocity: 59}
    - {position: 128000, velocity: 60}
    - {position: 120000, velocity: 61}
    - {position: 112000, velocity: 59}
    - {position: 104000, velocity: 60}
    - {position: 96000, velocity: 61}
    - {position: 88000, velocity: 59}
    - {position: 80000, velocity: 60}   # train 40
    - {position: 72000, velocity: 61}
    - {position: 64000, velocity: 59}
    - {position: 56000, velocity: 60}
    - {position: 48000, velocity: 61}
    - {position: 40000, velocity: 59}
    - {position: 32000, velocity: 60}
    - {position: 24000, velocity: 61}
    - {position: 16000, velocity: 59}
    - {position: 8000, velocity: 60}
    - {position: 0, velocity: 61}   # train 50

attacks:
  - {target: "radio:25", start: 30, end: 34}
