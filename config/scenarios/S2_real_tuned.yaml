# S2_real with the design swqa-tune chose for P(success) (config/tuning/S2_real.yaml):
# candidate 00106 of 121, 197/200 training flights to success (10 s flights).
# docs/tuning.md: how it was chosen and how it does on held-out flights
# (its record: docs/tuning/S2_real/).
base: S2_real
description: S2_real with the design tuned by swqa-tune for P(success) (S2_real).
design:
  Q0: [1.61617, 2.3721, 0.746992, 0.519725, 1.04633, 0.686307]
  R: [0.0520454, 1.0]
filter:
  rho_x: 7.35338
  rho_z: 3.03349
  r: 8.41001
path:
  t_N: 4.60562
  partition_exponent: 0.19609
