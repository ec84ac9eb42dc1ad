# A variant of the prototype (prototype.yaml) with a lighter rotor, run at a higher supply
# pressure. It shows the paper's point that a small rotor inertia makes creep likely: the
# natural frequency rises (Eq. 15) while the impulse (T_s - T_c)/J grows, so the creep index
# Z = J omega_n omega_0 / (T_s - T_c) (Eq. 25) falls. It creeps at the paper's two test flows
# and is stable only at 60 L/min; at 8 MPa the supply cannot overcome T_s at all.
name: Light-rotor variant
transformer:
  pistons: 9                      # as prototype.yaml (assumed)
  piston_diameter: 20 mm          # as prototype.yaml (assumed)
  pitch_radius: 35 mm             # as prototype.yaml (assumed)
  swash_inclination: 15 deg       # as prototype.yaml (assumed)
  port_wrap_angles: {A: 120 deg, B: 120 deg, T: 120 deg}   # as prototype.yaml (assumed)
  rotor_inertia: 30 kg*cm^2       # J = 0.003 kg*m^2: assumed, a lightened cylinder block
  fluid_volume: 1 L               # as prototype.yaml (assumed)
  static_friction_torque: 30.1 N*m    # T_s; paper, Sec. III.C.1
  coulomb_friction_torque: 2 N*m      # assumed, as prototype.yaml
  loss_coefficients:              # Pourmovahed et al. (1992), as prototype.yaml
    viscous: 2.35e4
    mechanical: 0.0537
    leakage: 4.26e-9
fluid:
  viscosity: 40 mPa*s             # ISO VG 46 at 40 C
  bulk_modulus: 1.7 GPa           # mineral oil
operating_points:
  - {name: test-26, swash_angle: 30 deg, supply_pressure: 14 MPa, load_flow: 26 L/min}
  - {name: test-40, swash_angle: 30 deg, supply_pressure: 14 MPa, load_flow: 40 L/min}
  - {name: high-flow, swash_angle: 30 deg, supply_pressure: 14 MPa, load_flow: 60 L/min}
  # a V_A P_A / 2 pi = 29.2 N*m < T_s = 30.1 N*m: the rotor never breaks away
  - {name: low-supply, swash_angle: 30 deg, supply_pressure: 8 MPa, load_flow: 26 L/min}
