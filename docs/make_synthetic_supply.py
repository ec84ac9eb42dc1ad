"""Write docs/rig/paper-rig-supply-synthetic.csv: a supply pressure *made up*, not measured, for
trying `simulate --supply-trace` without a rig.

The paper's rig (configs/paper-rig.yaml) is fed by a constant-pressure pump whose pressure does
not reach its set value at once (Sec. III.C.2, conclusion 4). This record stands for one: 20 ms
with the pump off (P_A = 0), then a first-order rise to the set 20 MPa with a time constant of
30 ms, P_A = 20 MPa (1 - exp(-(t - 0.02 s)/30 ms)), sampled at 1 kHz for 0.4 s with Gaussian
noise of 0.02 MPa. The load pressure is not recorded: the rotor starts at the throttle's rest
pressure, 0 (it passes nothing before the rotor turns). Run from the repository root:
python docs/make_synthetic_supply.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
SET_PRESSURE = 20.0   # [MPa], configs/paper-rig.yaml
TIME_CONSTANT = 0.03  # [s]
PUMP_START = 0.02     # [s] on the record's clock


def main() -> None:
    time = np.arange(0.0, 0.4005, 1e-3)
    rise = np.where(time < PUMP_START, 0.0, 1.0 - np.exp(-(time - PUMP_START) / TIME_CONSTANT))
    rng = np.random.default_rng(20261224)
    pressure = SET_PRESSURE * rise + rng.normal(0.0, 0.02, time.size)
    lines = ["# SYNTHETIC: made up by docs/make_synthetic_supply.py, not measured on a rig.",
             "# The paper's rig pump: off for 20 ms, then 20 MPa (1 - exp(-t/30 ms)); noise 0.02 MPa.",
             "t [s],P_A [MPa]"]
    lines += [f"{t:.3f},{p:.4f}" for t, p in zip(time, pressure)]
    (REPO / "docs" / "rig" / "paper-rig-supply-synthetic.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
