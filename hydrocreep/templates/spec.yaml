---
# A hydrocreep design spec (format v1). Judge it with:
#   hydrocreep judge THIS_FILE
#
# Every dimensional value needs its unit; any unit of the right dimension
# works (mm, cm, m, in; bar, MPa, psi; L/min, m^3/s, gpm; deg, rad; kg*cm^2;
# mPa*s; cm^3 ...). Dimensionless values (piston count, loss coefficients,
# margins) are plain numbers. The values below are those of the paper's
# prototype; replace them with your design's.

name: My transformer design  # shown in reports
description: ""              # optional free text

transformer:
  pistons: 9                 # N, number of pistons
  piston_diameter: 20 mm     # d
  pitch_radius: 35 mm        # R, radius of the piston pitch circle (Eq. 1)
  swash_inclination: 15 deg  # gamma, swash plate inclination, 0 < gamma < 90
  port_wrap_angles:          # effective wrap angles; together at most 360 deg
    A: 120 deg               #   supply port
    B: 120 deg               #   load port
    T: 120 deg               #   tank port
  rotor_inertia: 0.01 kg*m^2         # J
  fluid_volume: 1 L                  # V0, oil between transformer and load
  static_friction_torque: 30.1 N*m   # T_s, breakaway torque (measured)
  coulomb_friction_torque: 2 N*m     # T_c; optional: omit for Eq. 4
  loss_coefficients:         # dimensionless loss coefficients
    viscous: 2.35e4          #   C_d (Eq. 5)
    mechanical: 0.0537       #   C_f (Eq. 4), 0 <= C_f < 1
    leakage: 4.26e-9         #   C_s (Eq. 8)

fluid:
  viscosity: 40 mPa*s        # mu, dynamic viscosity at operating temperature
  bulk_modulus: 1.7 GPa      # or instead:  compressibility: 5.9e-10 1/Pa
  # Or an oil whose viscosity follows its temperature (ASTM D341); each
  # point then gives its temperature (such as temperature: 40 degC):
  #   kinematic_viscosity: {40 degC: 46 mm^2/s, 100 degC: 6.8 mm^2/s}
  #   density: 870 kg/m^3

operating_points:            # at least one; names must be unique
  # swash_angle: delta, 0 < delta < 180 deg - alpha_T/2
  # supply_pressure: P_A, stepped on at start-up
  # load_flow: Q_B taken by the load (>= 0)
  # tank_pressure: optional P_T, a back (charge) pressure at port T (default
  #   0); the oil cavitates at 0 on the same scale (docs/derivations.md, 23)
  # Both points pass. To see a creeping design, set the first load_flow to
  # 26 L/min: below the lowest stable flow (about 30 L/min here) the rotor
  # stalls and restarts, and judge exits with 1. (At a swash angle of 30 deg
  # the three of its nine pistons facing port A could not break this rotor
  # away at a third of its angles: judge fails that with rule cannot-start.)
  - name: low-flow
    swash_angle: 45 deg
    supply_pressure: 10 MPa
    load_flow: 36 L/min
  - name: rated
    swash_angle: 45 deg
    supply_pressure: 10 MPa
    load_flow: 40 L/min

gate:                        # optional
  # pass only if the margin k* is at least 1.1 at every point (default
  # 1.0): the factor by which the breakaway torque may grow before the
  # exact engine's start-up stops (Z/Z0 in the paper's closed form)
  min_margin: 1.1

# Optional: how the units built scatter about these values; `hydrocreep
# uncertainty` gives the fraction that creeps and which tolerance drives it
# (gate.max_creep_probability gates on it).
# tolerances:
#   transformer.rotor_inertia: {distribution: normal, sigma: 5 %}
#   transformer.static_friction_torque:
#     {distribution: uniform, half_width: 3 N*m}
#   transformer.loss_coefficients.leakage:
#     {distribution: lognormal, factor: 2}
