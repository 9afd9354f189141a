"""Pydantic schemas of tire specifications, as written under an axle's ``tire:`` key in a vehicle file.

``{file: x.tir}`` (optionally ``side: left|right``) names a Magic Formula property file, relative to the
vehicle file; ``{model: linear|fiala|brush|dugoff|gim, ...}`` gives an analytical model by its parameters.
All in SI: stiffnesses [N/rad] and [N], lengths [m], friction [-].
"""

from typing import Annotated, Literal

from pydantic import Discriminator, Field, Tag

from vdyn.params.base import Positive, Schema

NonNegative = Annotated[float, Field(ge=0.0)]
Friction = Annotated[float, Field(gt=0.0, le=5.0)]


class RelaxationMixin(Schema):
    """Optional relaxation lengths of analytical models [m] (Magic Formula files carry their own)."""

    relaxation_length_x: Positive | None = None
    relaxation_length_y: Positive | None = None


class MagicFormulaSpec(Schema):
    """A Magic Formula property file; ``side`` mirrors it when mounted opposite to its TYRESIDE."""

    model: Literal["magic_formula"] = "magic_formula"
    file: str
    side: Literal["left", "right"] | None = None


class LinearSpec(RelaxationMixin):
    """Linear tire, optionally saturating at ``mu Fz``."""

    model: Literal["linear"]
    cornering_stiffness: Positive
    slip_stiffness: Positive
    mu: Friction | None = None
    trail: NonNegative = 0.0


class FialaSpec(RelaxationMixin):
    """Fiala tire (Abe's formulation, friction circle)."""

    model: Literal["fiala"]
    cornering_stiffness: Positive
    slip_stiffness: Positive
    mu: Friction
    half_length: Positive = 0.1


class BrushSpec(RelaxationMixin):
    """Isotropic brush model with parabolic pressure."""

    model: Literal["brush"]
    tread_stiffness: Positive
    half_length: Positive
    mu: Friction


class DugoffSpec(RelaxationMixin):
    """Dugoff tire with friction reduction by sliding speed."""

    model: Literal["dugoff"]
    cornering_stiffness: Positive
    slip_stiffness: Positive
    mu: Friction
    friction_reduction: NonNegative = 0.0
    trail: NonNegative = 0.0


class GimSpec(RelaxationMixin):
    """Gim / UA semi-physical tire."""

    model: Literal["gim"]
    cornering_stiffness: Positive
    slip_stiffness: Positive
    mu_x: Friction
    mu_y: Friction
    half_length: Positive
    lateral_stiffness: Positive | None = None


def _tire_kind(value):
    if isinstance(value, dict):
        return value.get("model", "magic_formula" if "file" in value else None)
    return getattr(value, "model", None)


TireSpec = Annotated[
    Annotated[MagicFormulaSpec, Tag("magic_formula")]
    | Annotated[LinearSpec, Tag("linear")]
    | Annotated[FialaSpec, Tag("fiala")]
    | Annotated[BrushSpec, Tag("brush")]
    | Annotated[DugoffSpec, Tag("dugoff")]
    | Annotated[GimSpec, Tag("gim")],
    Discriminator(_tire_kind),
]

SPECS = {
    "linear": LinearSpec,
    "fiala": FialaSpec,
    "brush": BrushSpec,
    "dugoff": DugoffSpec,
    "gim": GimSpec,
}
