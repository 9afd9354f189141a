"""Reference tire files (../shared/reference/tires) shared by the tire tests."""

import warnings
from pathlib import Path

import pytest

from vdyn.tires import load

REFERENCE = Path(__file__).resolve().parents[3] / "shared" / "reference" / "tires"
if not (REFERENCE / "MagicFormula61_Parameters.tir").is_file():
    raise RuntimeError(f"reference tire files not found in {REFERENCE} (shared/ must lie beside the project)")
ALL_FILES = sorted(path.name for path in REFERENCE.glob("*.tir"))
#: Model_Unstable.tir is deliberately broken (no longitudinal set): it must be flagged, not evaluated.
WELL_FORMED = [name for name in ALL_FILES if name != "Model_Unstable.tir"]


def reference_tire(name, side=None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load(REFERENCE / name, side)


@pytest.fixture(scope="session")
def tires():
    return {name: reference_tire(name) for name in ALL_FILES}
