# A variant of the prototype (prototype.yaml) that cannot creep: a flywheel on the rotor
# (J = 0.2 kg*m^2) and a valve plate with 70 times the prototype's laminar leakage. The leakage
# term of Eq. 16 grows with C_s and, against omega_n of Eq. 15, with sqrt(J), so the damping
# ratio exceeds 1 and the start-up speed rises without a trough (Sec. IV.A): every point is
# stable with an infinite margin. The price is leakage: at a given load flow the rotor turns
# faster, and the leakage alone keeps it turning (negative lowest stable flow). Its points run
# at a swash angle of 45 deg or more: at 30 deg and 100 bar the nine pistons facing port A could
# not break the rotor away at a third of the rotor angles (docs/derivations.md, section 18),
# however well damped the start-up would be.
name: Flywheel, overdamped variant
transformer:
  pistons: 9                      # as prototype.yaml (assumed)
  piston_diameter: 20 mm          # as prototype.yaml (assumed)
  pitch_radius: 35 mm             # as prototype.yaml (assumed)
  swash_inclination: 15 deg       # as prototype.yaml (assumed)
  port_wrap_angles: {A: 120 deg, B: 120 deg, T: 120 deg}   # as prototype.yaml (assumed)
  rotor_inertia: 0.2 kg*m^2       # J; assumed: cylinder block plus a flywheel
  fluid_volume: 1 L               # as prototype.yaml (assumed)
  static_friction_torque: 30.1 N*m    # T_s; paper, Sec. III.C.1
  # coulomb_friction_torque omitted: T_c from Eq. 4 at breakaway
  loss_coefficients:
    viscous: 2.35e4               # C_d; Pourmovahed et al. (1992)
    mechanical: 0.0537            # C_f; Pourmovahed et al. (1992)
    leakage: 3e-7                 # C_s; assumed: 70 x the value of Pourmovahed et al.
fluid:
  viscosity: 40 mPa*s             # ISO VG 46 at 40 C
  compressibility: 5.9e-10 1/Pa   # beta = 1 / (1.7 GPa), written as a compressibility
operating_points:
  - {name: low-flow, swash_angle: 45 deg, supply_pressure: 100 bar, load_flow: 10 L/min}
  - {name: test-26, swash_angle: 45 deg, supply_pressure: 100 bar, load_flow: 26 L/min}
  - {name: high-pressure, swash_angle: 60 deg, supply_pressure: 3000 psi, load_flow: 15.85 gpm}
gate:
  min_margin: 1.5
