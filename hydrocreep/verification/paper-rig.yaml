# The test rig of the paper (IEEE Access 9, 2021, doi 10.1109/ACCESS.2021.3073985, Sec. III.B-C):
# the swash-plate-rotating transformer fed by a constant-pressure pump at port A, a throttle valve
# of constant opening as the load at port B, port T to tank. The paper's observations: the rig,
# its AMESim model and the theory start and run without creep at Q_B = 26 and 40 L/min
# (Sec. III.C.2, Fig. 5), with the breakaway torque T_s = 30.1 N*m measured on it (Sec. III.C.1).
# Its Table 1 did not survive in our copy: every value not marked "paper" is assumed and says
# why. How the assumed values were found with hydrocreep itself: docs/paper-rig.md.
name: BIT swash-plate-rotating transformer on the paper's test rig
description: >
  The paper's rig (Sec. III.B): constant-pressure supply, a throttle valve of constant opening as
  the load, judged at the two runs of Sec. III.C.2 (26 and 40 L/min).
transformer:
  pistons: 9                      # assumed: a common count for axial piston units (as prototype.yaml)
  piston_diameter: 20 mm          # assumed (as prototype.yaml)
  pitch_radius: 35 mm             # R in Eq. 1; assumed (as prototype.yaml)
  swash_inclination: 15 deg       # gamma; assumed, a typical maximum for swash plates (as prototype.yaml)
  port_wrap_angles: {A: 120 deg, B: 120 deg, T: 120 deg}   # assumed: three equal ports, no lands
  rotor_inertia: 0.01 kg*m^2      # J; assumed (as prototype.yaml)
  fluid_volume: 1 L               # V0, transformer and line to the throttle; assumed (as prototype.yaml)
  static_friction_torque: 30.1 N*m    # T_s; paper, Sec. III.C.1 (breakaway torque measured on this rig)
  # coulomb_friction_torque omitted: assumed Eq. 4 at breakaway (the paper's Coulomb model, Sec. II.C)
  loss_coefficients:
    # Wilson-type coefficients of an oil axial-piston unit, Pourmovahed et al. (1992)
    viscous: 2.35e4               # C_d
    mechanical: 0.0537            # C_f
    leakage: 4.26e-9              # C_s
fluid:
  viscosity: 40 mPa*s             # ISO VG 46 at 40 C: 46 cSt x 870 kg/m^3 (assumed oil)
  bulk_modulus: 1.7 GPa           # mineral oil, 1.4-1.8 GPa (assumed oil)
load:
  # paper, Sec. III.B: a throttle valve of constant opening is the load. Its size is assumed:
  # chosen so that the 26 L/min run passes 26 L/min, at the load pressure the transformer holds
  # there (13.05 MPa, found by judge: docs/paper-rig.md)
  type: throttle
  rated_flow: 26 L/min
  rated_pressure: 13.05 MPa
operating_points:
  # The two runs of Sec. III.C.2 (26 and 40 L/min, paper), one throttle opening, one supply
  # pressure (the constant-pressure pump, Sec. III.B). The supply pressure is assumed: chosen so
  # that the pistons facing port A break the rotor away at every rotor angle (the least torque,
  # 63 N*m at 45 deg, is twice T_s) and T_s takes 29 % of port A's mean torque (103 N*m), the
  # 70-80 % starting efficiency of axial-piston motors. The swash angles are assumed: 45 deg for
  # the first run, and the angle at which the same throttle passes 40 L/min for the second.
  - {name: run-26, swash_angle: 45 deg, supply_pressure: 20 MPa}     # passes 26.00 L/min
  - {name: run-40, swash_angle: 85.1 deg, supply_pressure: 20 MPa}   # passes 40.00 L/min
gate:
  min_margin: 1.1                 # as prototype.yaml: the margin k* at least 1.1 at every point
