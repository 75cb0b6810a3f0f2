# S2 flown with a wing that stalls: the paper's coefficients blended into a flat plate
# past alpha0 (Beard & McLain 2012, eq. 4.10; docs/models.md). S2 itself reaches
# alpha = 25 deg in the first second, where the low-speed, high-alpha climb starts: the
# paper's linear lift slope keeps growing there, a real wing does not.
base: S2
description: "S2 with the stall model: paper coefficients blended into a flat plate past 12 deg."
aero:
  model: stall                   # paper (II.1)-(II.2) | stall
  alpha0: 12.0                   # [deg] stall angle: about where a thin 5 % airfoil such as the
                                 #       S5010 stalls at this Reynolds number (~1e5)
  M: 50.0                        # [1/rad] steepness of the blend: Beard & McLain's value; the
                                 #       blend goes from 10 % to 90 % over 2 ln(9)/M = 5 deg
  x_cp: 0.25                     # [-] flat plate's centre of pressure behind the quarter chord,
                                 #     fraction of c-bar: at mid-chord, where a flat plate's
                                 #     normal force acts at high alpha
