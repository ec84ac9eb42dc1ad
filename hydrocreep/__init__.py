"""hydrocreep: creep (stick-slip) check of hydraulic transformer designs.

Implements the hydro-dynamic model and low-speed stability analysis of
"Hydro-Dynamic Model and Low-Speed Stability Analysis of Hydraulic Transformer",
IEEE Access 9 (2021), doi 10.1109/ACCESS.2021.3073985, with its errata corrected.

The library is usable without the command line::

    >>> import hydrocreep
    >>> loaded = hydrocreep.load_spec("configs/prototype.yaml")      # doctest: +SKIP
    >>> result = hydrocreep.assess(loaded.spec.transformer_design(),  # doctest: +SKIP
    ...                            loaded.spec.fluid_properties(),
    ...                            loaded.spec.operating_conditions())

Importing the package is cheap: the spec layer (pydantic, pint, YAML) loads on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = [
    "__version__",
    "Transformer",
    "Fluid",
    "OperatingConditions",
    "assess",
    "CreepAssessment",
    "Verdict",
    "creep_threshold",
    "log_creep_threshold",
    "load_spec",
    "SpecError",
    "judge_paths",
]

_LAZY = {
    "Transformer": "hydrocreep.design",
    "Fluid": "hydrocreep.design",
    "OperatingConditions": "hydrocreep.design",
    "assess": "hydrocreep.assessment",
    "CreepAssessment": "hydrocreep.assessment",
    "Verdict": "hydrocreep.assessment",
    "creep_threshold": "hydrocreep.creep",
    "log_creep_threshold": "hydrocreep.creep",
    "load_spec": "hydrocreep.spec.loader",
    "SpecError": "hydrocreep.spec.problems",
    "judge_paths": "hydrocreep.judge",
}

if TYPE_CHECKING:
    from hydrocreep.assessment import CreepAssessment, Verdict, assess
    from hydrocreep.creep import creep_threshold, log_creep_threshold
    from hydrocreep.design import Fluid, OperatingConditions, Transformer
    from hydrocreep.judge import judge_paths
    from hydrocreep.spec.loader import load_spec
    from hydrocreep.spec.problems import SpecError


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'hydrocreep' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
