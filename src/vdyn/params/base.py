"""Base of every vdyn parameter schema and the constrained number types they share."""

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

#: Longitudinal positions are limited to this magnitude [m]: larger values are typing errors.
MAX_POSITION = 50.0

Position = Annotated[float, Field(ge=-MAX_POSITION, le=MAX_POSITION)]
Positive = Annotated[float, Field(gt=0.0)]


class Schema(BaseModel):
    """Base of every vdyn parameter schema: no unknown keys, no NaN or infinity, frozen."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)
