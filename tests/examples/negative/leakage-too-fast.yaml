# The swash-plate-rotating hydraulic transformer of Beijing Institute of Technology, as far as
# the paper (IEEE Access 9, 2021, doi 10.1109/ACCESS.2021.3073985) gives it. Its Table 1 did not
# survive in our copy, so every value not marked "paper" is an assumption and says so.
name: BIT swash-plate-rotating prototype
description: >
  Prototype of the paper's Sec. III, judged at its two experimental load flows (26 and 40 L/min).
transformer:
  pistons: 9                      # assumed: a common count for axial piston units
  piston_diameter: 20 mm          # assumed
  pitch_radius: 35 mm             # R in Eq. 1; assumed
  swash_inclination: 15 deg       # gamma; assumed, a typical maximum for swash plates
  port_wrap_angles: {A: 120 deg, B: 120 deg, T: 120 deg}   # assumed: three equal ports, no lands
  rotor_inertia: 0.01 kg*m^2      # J; assumed
  fluid_volume: 1 L               # V0, transformer and pipe to the load; assumed
  static_friction_torque: 30.1 N*m    # T_s; paper, Sec. III.C.1 (measured breakaway torque)
  coulomb_friction_torque: 2 N*m      # T_c; assumed (the paper treats T_s - T_c as a constant)
  loss_coefficients:
    # Wilson-type coefficients of an oil axial-piston unit, Pourmovahed et al. (1992)
    viscous: 2.35e4               # C_d
    mechanical: 0.0537            # C_f
    leakage: 1e-4                 # C_s, a typo: 1e-9 meant
fluid:
  viscosity: 0.04 Pa*s            # ISO VG 46 at 40 C: 46 cSt x 870 kg/m^3
  bulk_modulus: 1.7 GPa           # mineral oil, 1.4-1.8 GPa
operating_points:
  # The paper's experiments: Q_B = 26 and 40 L/min (Sec. III.C.2); swash angle and supply
  # pressure assumed.
  - {name: low-flow, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: 26 L/min}
  - {name: rated,    swash_angle: 30 deg, supply_pressure: 100 bar, load_flow: 40 L/min}
gate:
  min_margin: 1.1                 # the margin k* at least 1.1 at every point
rating:                           # the range the nameplate covers (hydrocreep nameplate); assumed
  supply_pressure: [8 MPa, 21 MPa]
  swash_angle: [10 deg, 80 deg]
