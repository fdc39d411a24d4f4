# Figures 4 and 5, the comparison case: the same run without the disturbance observer.
# Without it the persistent harmonic gusts (F d up to 4 m/s^2) act on the loop unopposed and
# no gains make the error vanish: measured with the gains of no-attack.yaml (100 s), final
# |position error| 0.25 / 0.18 / 0.50 m (trains 1-3). Theorem 1 assumes the observer (24)-(26).
base: no-attack.yaml
name: no-attack-no-dob
description: Paper section 4, no attack, without disturbance observer (figs. 4-5)
controller:
  disturbance_observer: none
