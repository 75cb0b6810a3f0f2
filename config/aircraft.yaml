# Single-wing quadrotor tail-sitter (SWQA) of Aguillon et al., ECC 2021, section II.
# Units as printed in the paper; the per-degree aerodynamic slopes are converted to
# per-radian in exactly one place (swqa_core.params.AeroCoefficients.from_paper_units).
mass: 1.6            # [kg]
inertia_x: 0.058     # [kg m^2] about O_B X_B
inertia_y: 0.048     # [kg m^2] about O_B Y_B (pitch axis: the only one used here)
inertia_z: 0.052     # [kg m^2] about O_B Z_B
gravity: 9.81        # [m/s^2]
air_density: 1.2     # [kg/m^3]
span: 1.35           # [m] b
aspect_ratio: 6.0    # [-] AR, reference area S = b^2 / AR
mean_chord: 0.165    # [m] c-bar
cg_location: 0.1     # [-] h, fraction of c-bar
aero_center: 0.25    # [-] h0, fraction of c-bar
aero:                # S5010 airfoil, at the quarter chord
  CL0: 0.1875        # [-]
  CL1: 0.0660        # [1/deg]
  CD0: 0.0212        # [-]
  CD1: 0.0014        # [1/deg]
  CD2: 0.0004        # [1/deg^2]
  CM0: -0.0134       # [-]
  CM1: 0.0092        # [1/deg]
