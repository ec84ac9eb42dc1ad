"""hydrocreep: creep (stick-slip) check of hydraulic transformer designs.

Implements the hydro-dynamic model and low-speed stability analysis of
"Hydro-Dynamic Model and Low-Speed Stability Analysis of Hydraulic Transformer",
IEEE Access 9 (2021), doi 10.1109/ACCESS.2021.3073985, with its errata corrected.

The library is usable without the command line; each entry point takes a spec path, a spec,
a mapping as a spec file holds it, or the SI design objects::

    >>> import hydrocreep
    >>> judged = hydrocreep.judge("configs/prototype.yaml")                        # doctest: +SKIP
    >>> rating = hydrocreep.nameplate("configs/prototype.yaml")                    # doctest: +SKIP
    >>> sweep = hydrocreep.sweep("configs/prototype.yaml", {"load_flow": "10..50 L/min"})  # doctest: +SKIP
    >>> run = hydrocreep.simulate("configs/prototype.yaml", point="rated", duration=0.5)  # doctest: +SKIP
    >>> study = hydrocreep.uncertainty("configs/prototype-tolerances.yaml", samples=2_000)  # doctest: +SKIP
    >>> fitted = hydrocreep.fit("configs/prototype.yaml", "docs/rig/prototype-low-flow-synthetic.csv", "J",  # doctest: +SKIP
    ...                         breakaway_time=0.05)
    >>> judged.to_dataframe(), study.to_dataframe(), fitted.to_dataframe()          # doctest: +SKIP
    >>> result = hydrocreep.assess(hydrocreep.Transformer(...), hydrocreep.Fluid(...),  # doctest: +SKIP
    ...                            hydrocreep.OperatingConditions(...))

Importing the package is cheap: the spec layer (pydantic, pint, YAML) loads on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = [
    "ArgumentError",
    "CreepAssessment",
    "Fluid",
    "HydrocreepError",
    "OperatingConditions",
    "SpecError",
    "Transformer",
    "Verdict",
    "__version__",
    "assess",
    "creep_threshold",
    "fit",
    "fit_map",
    "judge",
    "judge_paths",
    "load_spec",
    "log_creep_threshold",
    "nameplate",
    "nameplate_rating",
    "run_simulation",
    "run_sweep",
    "simulate",
    "sweep",
    "uncertainty",
]

_LAZY = {
    "Transformer": "hydrocreep.model.design",
    "Fluid": "hydrocreep.model.design",
    "OperatingConditions": "hydrocreep.model.design",
    "assess": "hydrocreep.api",
    "CreepAssessment": "hydrocreep.model.assessment",
    "Verdict": "hydrocreep.model.assessment",
    "creep_threshold": "hydrocreep.model.creep",
    "log_creep_threshold": "hydrocreep.model.creep",
    "load_spec": "hydrocreep.specfile.loader",
    "SpecError": "hydrocreep.specfile.problems",
    "judge": "hydrocreep.api",
    "judge_paths": "hydrocreep.gate.judge",
    "sweep": "hydrocreep.api",
    "nameplate": "hydrocreep.api",
    "simulate": "hydrocreep.api",
    "uncertainty": "hydrocreep.api",
    "fit": "hydrocreep.api",
    "fit_map": "hydrocreep.api",
    "run_sweep": "hydrocreep.api",
    "nameplate_rating": "hydrocreep.api",
    "run_simulation": "hydrocreep.api",
    "HydrocreepError": "hydrocreep.errors",
    "ArgumentError": "hydrocreep.errors",
}

if TYPE_CHECKING:
    from hydrocreep.api import (
        assess,
        fit,
        fit_map,
        judge,
        nameplate,
        nameplate_rating,
        run_simulation,
        run_sweep,
        simulate,
        sweep,
        uncertainty,
    )
    from hydrocreep.errors import ArgumentError, HydrocreepError
    from hydrocreep.gate.judge import judge_paths
    from hydrocreep.model.assessment import CreepAssessment, Verdict
    from hydrocreep.model.creep import creep_threshold, log_creep_threshold
    from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.specfile.problems import SpecError


def __getattr__(name: str) -> Any:
    import importlib

    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'hydrocreep' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
