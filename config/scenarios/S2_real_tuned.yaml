# S2_real with the design swqa-tune chose for P(success) (config/tuning/S2_real.yaml):
# candidate 00101 of 121, 974/1000 training flights to success (10 s flights).
# docs/tuning.md: how it was chosen and how it does on held-out flights
# (its record: docs/tuning/S2_real/).
base: S2_real
description: S2_real with the design tuned by swqa-tune for P(success) (S2_real).
design:
  Q0: [1.07566, 1.25327, 0.507096, 0.488113, 2.25739, 1.55196]
  R: [0.0604808, 1.0]
filter:
  rho_x: 5.94541
  rho_z: 3.2519
  r: 10.7431
path:
  t_N: 5.45329
  partition_exponent: 0.198152
