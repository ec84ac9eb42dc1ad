# Anchors, aliases and merge keys are allowed (within a size bound).
name: Flywheel design with shared point settings
transformer:
  pistons: 9
  piston_diameter: 20 mm
  pitch_radius: 35 mm
  swash_inclination: 15 deg
  port_wrap_angles: {A: &port 120 deg, B: *port, T: *port}
  rotor_inertia: 0.2 kg*m^2
  fluid_volume: 1 L
  static_friction_torque: 30.1 N*m
  loss_coefficients: {viscous: 2.35e4, mechanical: 0.0537, leakage: 3e-7}
fluid:
  viscosity: 40 mPa*s
  bulk_modulus: 1.7 GPa
# supply raised from 10 MPa: there the pistons facing port A cannot break the rotor away at a third
# of its angles (rule cannot-start)
operating_points:
  - &rated {name: rated, swash_angle: 30 deg, supply_pressure: 25 MPa, load_flow: 26 L/min}
  - {<<: *rated, name: more-flow, load_flow: 40 L/min}
