# zeta = 0 (no leakage, no viscous friction): the rotor stick-slips for ever; it creeps, margin 0.
name: no damping at all
transformer:
  pistons: 9
  piston_diameter: 20 mm
  pitch_radius: 35 mm
  swash_inclination: 15 deg
  port_wrap_angles: {A: 120 deg, B: 120 deg, T: 120 deg}
  rotor_inertia: 0.01 kg*m^2
  fluid_volume: 1 L
  static_friction_torque: 30.1 N*m
  coulomb_friction_torque: 2 N*m
  loss_coefficients: {viscous: 0, mechanical: 0.0537, leakage: 0}
fluid: {viscosity: 40 mPa*s, bulk_modulus: 1.7 GPa}
operating_points:
  - {name: undamped, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: 26 L/min}
