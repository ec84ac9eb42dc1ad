"""Write docs/rig/prototype-map-synthetic.csv: a steady-state map *simulated*, not measured, for
trying `hydrocreep fit-map` without a test bench.

The machine is the one docs/make_synthetic_run.py starts: the prototype of configs/prototype.yaml
with its loss coefficients as the spec gives them (C_s = 4.26e-9, C_d = 2.35e4, C_f = 0.0537) and
its oil at 40 degC (0.04 Pa*s); the static friction and the inertia of that run (28 N*m,
0.011 kg*m^2) play no part in a steady state. Each row is the steady state (Eq. 17 for the
speed, Eq. 12 at rest for the load pressure) at a swash angle of 20 to 65 deg, a supply
pressure of 5 to 20 MPa and a load flow of 10 to 60 L/min, as a bench sets them; the readings
then carry Gaussian errors of one standard uncertainty each: 1 % on each pressure and on the
speed, 2 % on each flow (fit-map's default --uncertainty). Port A's flow is its swept flow
(Eq. 1, 7), port T's the rest (Q_A - Q_B: the model has no drain). Run from the repository root:
python docs/make_synthetic_map.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from hydrocreep.model import dynamics, geometry
from hydrocreep.specfile.loader import load_spec

REPO = Path(__file__).resolve().parent.parent
SWASH_ANGLES = (20.0, 35.0, 50.0, 65.0)          # [deg]
SUPPLY_PRESSURES = (5.0, 10.0, 15.0, 20.0)      # [MPa]
LOAD_FLOWS = (10.0, 25.0, 40.0, 60.0)           # [L/min]
RELATIVE_NOISE = {"pressure": 0.01, "speed": 0.01, "flow": 0.02}


def main() -> None:
    spec = load_spec(REPO / "configs" / "prototype.yaml").spec
    t, fluid, _ = spec.point_inputs(0)
    scale = geometry.displacement_scale(t.piston_count, t.piston_diameter, t.pitch_radius, t.swash_inclination)
    rng = np.random.default_rng(20261102)
    lines = ["# SYNTHETIC: simulated by hydrocreep (docs/make_synthetic_map.py), not measured on a bench.",
             "# configs/prototype.yaml with its own loss coefficients, oil at 40 degC (0.04 Pa*s).",
             "# Readings with Gaussian errors of 1 % (pressures, speed) and 2 % (flows), one sigma.",
             "# date: 2026-11-02",
             ("swash_angle [deg],supply_pressure [MPa],load_pressure [MPa],speed [rpm],load_flow [L/min],"
             "supply_flow [L/min],tank_flow [L/min]")]
    for delta in SWASH_ANGLES:
        V_A, V_B, _ = geometry.port_displacements(scale, t.wrap_angle_A, t.wrap_angle_B, t.wrap_angle_T,
                                                  math.radians(delta))
        a, b = float(abs(V_A)), float(abs(V_B))
        for supply in SUPPLY_PRESSURES:
            for flow in LOAD_FLOWS:
                Q_B = flow / 60_000
                omega = float(dynamics.steady_speed(a, b, supply * 1e6, Q_B, fluid.viscosity, t.mechanical_loss,
                                                    t.viscous_loss, t.leakage_coefficient))
                P_B = float(dynamics.steady_load_pressure(a, b, supply * 1e6, omega, fluid.viscosity, t.mechanical_loss,
                                                          t.viscous_loss))
                Q_A = float(dynamics.theoretical_flow(a, omega))
                noise = rng.standard_normal(6)
                p, s, f = (RELATIVE_NOISE[k] for k in ("pressure", "speed", "flow"))
                row = (delta, supply * (1 + p * noise[0]), P_B / 1e6 * (1 + p * noise[1]),
                       omega * 30 / math.pi * (1 + s * noise[2]), flow * (1 + f * noise[3]),
                       Q_A * 60_000 * (1 + f * noise[4]), (Q_A - Q_B) * 60_000 * (1 + f * noise[5]))
                lines.append(f"{row[0]:.1f},{row[1]:.4f},{row[2]:.4f},{row[3]:.2f},{row[4]:.3f},{row[5]:.3f},{row[6]:.3f}")
    (REPO / "docs" / "rig" / "prototype-map-synthetic.csv").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
