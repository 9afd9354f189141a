"""``vdyn tire info | plot | eval``."""

import json

import pytest
from typer.testing import CliRunner

from vdyn.cli import app

from .conftest import REFERENCE

runner = CliRunner()
MF61 = str(REFERENCE / "MagicFormula61_Parameters.tir")


def test_info_reports_stiffness_friction_and_the_check():
    result = runner.invoke(app, ["tire", "info", MF61])
    assert result.exit_code == 0, result.output
    for text in ("Magic Formula 6.1", "cornering stiffness", "slip stiffness", "mu_x", "coefficient check"):
        assert text in result.stdout


def test_info_flags_the_unstable_file():
    result = runner.invoke(app, ["tire", "info", str(REFERENCE / "Model_Unstable.tir")])
    assert result.exit_code == 0
    assert "finding" in result.stdout and "Dx" in result.stdout


def test_eval_json():
    result = runner.invoke(app, ["tire", "eval", MF61, "--fz", "6000", "--alpha", "0,2,4", "--deg", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert len(data["fy"]) == 3 and data["fy"][2] < data["fy"][1] < 0
    assert {"fx", "fy", "mz", "mx", "my", "inputs", "loaded_radius"} <= set(data)
    assert data["inputs"]["alpha"][1] == pytest.approx(0.0349066, rel=1e-5)


def test_eval_table_and_bad_lists():
    assert runner.invoke(app, ["tire", "eval", MF61, "--fz", "6000", "--kappa", "0.1"]).exit_code == 0
    result = runner.invoke(app, ["tire", "eval", MF61, "--fz", "6000,5000", "--kappa", "0,0.1,0.2"])
    assert result.exit_code == 1 and "equal lengths" in result.stderr


@pytest.mark.slow
def test_plot_writes_the_pngs(tmp_path):
    result = runner.invoke(app, ["tire", "plot", MF61, "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    names = {path.name for path in tmp_path.iterdir()}
    assert names == {"fy_alpha.png", "fx_kappa.png", "mz_alpha.png", "combined_envelope.png", "mz_fy.png"}


def test_malformed_file_names_file_and_line(tmp_path):
    path = tmp_path / "broken.tir"
    path.write_text("[MODEL]\nFITTYP = 61\n[LATERAL_COEFFICIENTS]\nPCY1 1.3\n")
    result = runner.invoke(app, ["tire", "info", str(path)])
    assert result.exit_code == 1
    assert f"{path}:4" in result.stderr.replace("\n", "")
    assert "Traceback" not in result.output + result.stderr
