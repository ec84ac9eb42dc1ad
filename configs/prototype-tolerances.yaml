# The prototype (prototype.yaml) as it will be built: its oil given by the datasheet's two
# viscosities instead of one value, and the scatter of the coefficients that decide creep. The
# tolerances are assumptions of the kind a designer would make before a rig has measured the
# units: leakage clearances and viscous losses are known to a factor, the breakaway torque to a
# few N*m, the inertia to a few per cent; the oil runs at 40 degC give or take 5 K.
# `hydrocreep uncertainty configs/prototype-tolerances.yaml --sensitivity` says which matters.
extends: prototype.yaml
name: BIT prototype, with tolerances
fluid:
  viscosity: null                 # replaced by the oil's viscosity-temperature line
  kinematic_viscosity: {40 degC: 46 mm^2/s, 100 degC: 6.8 mm^2/s}   # ISO VG 46 mineral oil datasheet
  density: 870 kg/m^3
operating_points:
  - {name: low-flow, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: 26 L/min, temperature: 40 degC}
  - {name: rated,    swash_angle: 30 deg, supply_pressure: 100 bar, load_flow: 40 L/min, temperature: 40 degC}
rating:                           # the rest of the rating as prototype.yaml
  temperature: [20 degC, 60 degC] # the plate holds from a cool to a hot oil
gate:
  min_margin: 1.1
  max_creep_probability: 0.05     # at most 5 % of the units built may creep at any point
tolerances:
  transformer.rotor_inertia: {distribution: normal, sigma: 5 %}
  transformer.static_friction_torque: {distribution: uniform, half_width: 3 N*m}
  transformer.coulomb_friction_torque: {distribution: uniform, half_width: 1 N*m}
  transformer.loss_coefficients.leakage: {distribution: lognormal, factor: 2}
  transformer.loss_coefficients.viscous: {distribution: lognormal, factor: 1.5}
  transformer.loss_coefficients.mechanical: {distribution: normal, sigma: 10 %}
  fluid.bulk_modulus: {distribution: uniform, half_width: 15 %}
  temperature: {distribution: normal, sigma: 5 K}
