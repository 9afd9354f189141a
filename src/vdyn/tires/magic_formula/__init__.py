"""Magic Formula tires (MF 5.2 / PAC2002, 6.1, 6.2) from TNO/ADAMS property files."""

from vdyn.tires.magic_formula.kernel import N_OUT, Out, mf_batch, mf_forces, mf_point
from vdyn.tires.magic_formula.model import MagicFormulaTire, MissingCoefficientsWarning, load

__all__ = [
    "N_OUT",
    "MagicFormulaTire",
    "MissingCoefficientsWarning",
    "Out",
    "load",
    "mf_batch",
    "mf_forces",
    "mf_point",
]
