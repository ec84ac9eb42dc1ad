"""The base of the spec's pydantic models: unknown keys rejected, values frozen, schemas built on
first use."""

from pydantic import BaseModel, ConfigDict

__all__ = ["SpecModel"]


class SpecModel(BaseModel):
    # Schemas are built on first use, once for the whole spec rather than per class at import.
    model_config = ConfigDict(extra="forbid", frozen=True, defer_build=True)
