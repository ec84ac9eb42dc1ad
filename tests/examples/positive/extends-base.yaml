# A variant that inherits the machine and changes only the operating points.
extends: base/machine.yaml
name: Flywheel design at higher supply pressure
operating_points:
  - {name: high-supply, swash_angle: 45 deg, supply_pressure: 21 MPa, load_flow: 50 L/min}
