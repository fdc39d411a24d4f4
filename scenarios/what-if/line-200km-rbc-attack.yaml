# What if one 200 km high-speed line carries 20 platoons, 80 trains, supervised by four RBCs, and
# the attacker takes down the RBC of the second area (50-100 km) for 60 s? Every platoon is its own
# consensus group (a leader and three followers on a chain, 2 km apart, 80 m/s), all sharing one
# GSM-R network: 4 km cells with 400 m of overlap (cell handover: a 0.3 s radio gap) and RBC
# areas 0-50, 50-100, 100-150, 150-200 km (RBC handover: the session with the accepting RBC is
# opened 2 km before the border, 8.5 s to set up; two radios, so no gap if it is ready in time).
# Node ids are allocated per platoon (platoon p's leader is train 4p); events.csv lists every
# cell_handover, rbc_session, rbc_handover and radio_gap. h, tau_I and the gains as in
# realistic-gsmr-compensated.yaml (4.8 kbit/s bearer).
# MEASURED (seed 1, 600 s; 0.4 s of wall time, 0.2 s CPU, on 2026-12-25): completed;
# 960 cell handovers (each a 0.3 s radio gap) and 76 RBC handovers, none with a gap (every
# accepting session was ready at the border); the RBC attack is an interruption cutting off 25
# followers, 24 detected (1-6 s), train 35 missed; 1 774 false alarms over all trains: 220 on the
# first followers (one hop from their leader), 681 / 873 on the second / third. With
# network.line.cell_handover_gap=0 (2026-12-22): 1 110, of which 13 / 532 / 565. So the handover
# gaps (the detector is not told about handovers) cause 664 (nearly all of the first followers');
# the rest is the relay delay over two and three hops, as on one platoon over GSM-R
# (realistic-gsmr-compensated: 10 in 200 s on trains 2 and 3; docs/model.md §4.5.1);
# 5.2 % of 192 516 copies dropped (attack 7 739, loss 2 133: channel and handover gaps, queue 157;
# every platoon's leader counted: until 2026-12-25 the drops line left out all leaders but train 0's);
# final position errors below 0.007 m, peak 6.7 m (train 75), spacing never below 1 996.6 m.
# Shortened in the test suite (test/outputs/line_test.cpp: 60 s, the attack at 20-40 s).
name: line-200km-rbc-attack
description: 20 platoons of 4 on a 200 km line with 4 RBCs; RBC 1 (50-100 km) denied for 60 s
simulation: {duration: 600, sampling_period: 0.2, seed: 1}
outputs: {record_period: 1}
detector: {period: 1, guard: 0.5}
amets: {attack_period: 0.5}
gains: {K: [0.04, 0.4], L: [0.5, 0.5]}
controller: {estimate_prediction: nominal}
network:
  model: gsmr
  line: {length: 200000, cell_spacing: 4000, cell_overlap: 400, rbc_borders: [50000, 100000, 150000],
         rbc_announce: 2000, session_setup: 8.5, cell_handover_gap: 0.3, radios: 2}
attacks:
  - {target: 'rbc:1', start: 200, end: 260}
platoons:
  - name: p1
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 150000, velocity: 80}
      followers:
        - {position: 148000, velocity: 80.5}
        - {position: 146000, velocity: 79.5}
        - {position: 144000, velocity: 80}
  - name: p2
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 142500, velocity: 80}
      followers:
        - {position: 140500, velocity: 80.5}
        - {position: 138500, velocity: 79.5}
        - {position: 136500, velocity: 80}
  - name: p3
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 135000, velocity: 80}
      followers:
        - {position: 133000, velocity: 80.5}
        - {position: 131000, velocity: 79.5}
        - {position: 129000, velocity: 80}
  - name: p4
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 127500, velocity: 80}
      followers:
        - {position: 125500, velocity: 80.5}
        - {position: 123500, velocity: 79.5}
        - {position: 121500, velocity: 80}
  - name: p5
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 120000, velocity: 80}
      followers:
        - {position: 118000, velocity: 80.5}
        - {position: 116000, velocity: 79.5}
        - {position: 114000, velocity: 80}
  - name: p6
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 112500, velocity: 80}
      followers:
        - {position: 110500, velocity: 80.5}
        - {position: 108500, velocity: 79.5}
        - {position: 106500, velocity: 80}
  - name: p7
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 105000, velocity: 80}
      followers:
        - {position: 103000, velocity: 80.5}
        - {position: 101000, velocity: 79.5}
        - {position: 99000, velocity: 80}
  - name: p8
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 97500, velocity: 80}
      followers:
        - {position: 95500, velocity: 80.5}
        - {position: 93500, velocity: 79.5}
        - {position: 91500, velocity: 80}
  - name: p9
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 90000, velocity: 80}
      followers:
        - {position: 88000, velocity: 80.5}
        - {position: 86000, velocity: 79.5}
        - {position: 84000, velocity: 80}
  - name: p10
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 82500, velocity: 80}
      followers:
        - {position: 80500, velocity: 80.5}
        - {position: 78500, velocity: 79.5}
        - {position: 76500, velocity: 80}
  - name: p11
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 75000, velocity: 80}
      followers:
        - {position: 73000, velocity: 80.5}
        - {position: 71000, velocity: 79.5}
        - {position: 69000, velocity: 80}
  - name: p12
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 67500, velocity: 80}
      followers:
        - {position: 65500, velocity: 80.5}
        - {position: 63500, velocity: 79.5}
        - {position: 61500, velocity: 80}
  - name: p13
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 60000, velocity: 80}
      followers:
        - {position: 58000, velocity: 80.5}
        - {position: 56000, velocity: 79.5}
        - {position: 54000, velocity: 80}
  - name: p14
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 52500, velocity: 80}
      followers:
        - {position: 50500, velocity: 80.5}
        - {position: 48500, velocity: 79.5}
        - {position: 46500, velocity: 80}
  - name: p15
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 45000, velocity: 80}
      followers:
        - {position: 43000, velocity: 80.5}
        - {position: 41000, velocity: 79.5}
        - {position: 39000, velocity: 80}
  - name: p16
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 37500, velocity: 80}
      followers:
        - {position: 35500, velocity: 80.5}
        - {position: 33500, velocity: 79.5}
        - {position: 31500, velocity: 80}
  - name: p17
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 30000, velocity: 80}
      followers:
        - {position: 28000, velocity: 80.5}
        - {position: 26000, velocity: 79.5}
        - {position: 24000, velocity: 80}
  - name: p18
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 22500, velocity: 80}
      followers:
        - {position: 20500, velocity: 80.5}
        - {position: 18500, velocity: 79.5}
        - {position: 16500, velocity: 80}
  - name: p19
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 15000, velocity: 80}
      followers:
        - {position: 13000, velocity: 80.5}
        - {position: 11000, velocity: 79.5}
        - {position: 9000, velocity: 80}
  - name: p20
    topology: chain
    trains:
      spacing: 2000
      leader: {position: 7500, velocity: 80}
      followers:
        - {position: 5500, velocity: 80.5}
        - {position: 3500, velocity: 79.5}
        - {position: 1500, velocity: 80}
