"""What every spec model shares: strict frozen models and the common number types."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False, strict=True)]
Finite = Annotated[float, Field(allow_inf_nan=False)]
Fraction = Annotated[float, Field(gt=0, le=1, allow_inf_nan=False, strict=True)]
"""A number in (0, 1]."""
Vec3 = tuple[float, float, float]


class Strict(BaseModel):
    """Unknown keys are errors; validated specs are immutable; every number is finite
    (``.nan``, ``.inf`` refused) unless its field says it takes them
    (``Field(allow_inf_nan=True)``)."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, use_attribute_docstrings=True, allow_inf_nan=False
    )
