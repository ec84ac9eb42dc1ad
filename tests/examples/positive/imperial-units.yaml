# The overdamped design in US customary units.
name: Flywheel design in inches and psi
transformer:
  pistons: 9
  piston_diameter: 0.7874 in
  pitch_radius: 1.378 in
  swash_inclination: 15 deg
  port_wrap_angles: {A: 120 deg, B: 120 deg, T: 120 deg}
  rotor_inertia: 683.5 lb*in^2
  fluid_volume: 61.02 in^3
  static_friction_torque: 22.2 ft*lbf
  loss_coefficients: {viscous: 2.35e4, mechanical: 0.0537, leakage: 3e-7}
fluid:
  viscosity: 40 cP
  bulk_modulus: 246500 psi
# supply raised from 10 MPa: there the pistons facing port A cannot break the rotor away at a third
# of its angles (rule cannot-start)
operating_points:
  - {name: low-flow, swash_angle: 30 deg, supply_pressure: 3626 psi, load_flow: 2.64 gpm}
  - {name: test-26, swash_angle: 30 deg, supply_pressure: 3626 psi, load_flow: 6.87 gpm}
