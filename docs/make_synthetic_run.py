"""Write docs/rig/prototype-low-flow-synthetic.csv: a start-up *simulated*, not measured, for
trying `simulate --compare` and `fit` without a rig.

The prototype of configs/prototype.yaml at its low-flow point, with a static friction of
28 N*m and a rotor inertia of 0.011 kg*m^2 (the spec says 30.1 and 0.01), sampled at 1 kHz for
0.5 s, with Gaussian noise of 3 rpm on the speed and 0.02 MPa on the load pressure, and 0.05 s
of the resting rotor recorded before the breakaway. The load is the spec's, a constant flow, so
the cavity model (docs/derivations.md, section 11) holds the load pressure at 0 until the void it
draws has refilled. Run from the repository root:
python docs/make_synthetic_run.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
from hydrocreep.model.parameters import SWEEPABLE, with_values
from hydrocreep.specfile.loader import load_spec

REPO = Path(__file__).resolve().parent.parent
TRUTH = {"transformer.static_friction_torque": 28.0, "transformer.rotor_inertia": 0.011}


def main() -> None:
    spec = load_spec(REPO / "configs" / "prototype.yaml").spec
    transformer, fluid, conditions = with_values(spec.point_inputs(0), [(SWEEPABLE[k], v) for k, v in TRUTH.items()])
    system = SlideSystem.from_design(transformer, fluid, conditions)
    after = np.arange(0.0, 0.5, 1e-3)
    speed, pressure, _ = simulate_stick_slip(system, 0.5, spec.load.cavitation_model).trace(after)
    rng = np.random.default_rng(20261214)
    before = np.arange(-0.05, 0.0, 1e-3)
    time = np.concatenate([before, after]) + 0.05          # the recorder's own clock
    rpm = np.concatenate([np.zeros(before.size), speed * 60 / (2 * np.pi)]) + rng.normal(0, 3.0, time.size)
    mpa = np.concatenate([np.full(before.size, system.start_pressure), pressure]) / 1e6 + rng.normal(0, 0.02, time.size)
    lines = ["# SYNTHETIC: simulated by hydrocreep (docs/make_synthetic_run.py), not measured on a rig.",
             "# configs/prototype.yaml, point low-flow, with T_s = 28 N*m and J = 0.011 kg*m^2; noise 3 rpm, 0.02 MPa.",
             f"# The load keeps its flow: the {spec.load.cavitation_model} model of cavitation.",
             "# The rotor breaks away at t = 0.05 s of this record.",
             "t [s];speed [rpm];P_B [MPa]"]
    lines += [f"{t:.3f};{w:.3f};{p:.5f}".replace(".", ",") for t, w, p in zip(time, rpm, mpa)]
    (REPO / "docs" / "rig" / "prototype-low-flow-synthetic.csv").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
