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
    leakage: 4.26e-9              # C_s
fluid:
  viscosity: 0.04 Pa*s            # ISO VG 46 at 40 C: 46 cSt x 870 kg/m^3
  bulk_modulus: 1.7 GPa           # mineral oil, 1.4-1.8 GPa
operating_points:
  - {name: p0, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p1, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p2, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p3, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p4, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p5, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p6, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p7, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p8, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p9, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p10, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p11, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p12, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p13, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p14, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p15, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p16, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p17, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p18, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p19, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p20, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p21, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p22, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p23, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p24, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p25, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p26, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p27, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p28, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p29, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p30, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p31, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p32, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p33, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p34, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p35, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p36, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p37, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p38, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p39, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
  - {name: p40, swash_angle: 30 deg, supply_pressure: 10, load_flow: 26 L/min}
