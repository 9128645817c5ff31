"""The eurocheck command: the DESIGN.md contract (outputs, exit status 0/1/2, nothing left behind
on error), init, schema, rules, --version and --help."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from eurocheck.cli import main
from tests.fixtures.cli import run

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "simply-supported-20m.yaml"


#: One xdist worker runs this module's tests (``--dist loadgroup``): its shared runs once.
pytestmark = pytest.mark.xdist_group(__name__)


@pytest.fixture(scope="module")
def quick_case(tmp_path_factory) -> Path:
    """The shipped 20 m example reduced to three trains and a coarse speed range (fast)."""
    folder = tmp_path_factory.mktemp("quick")
    text = EXAMPLE.read_text().replace("trains: [HSLM-A]", "trains: [HSLM-A1, HSLM-A4, HSLM-A9]")
    text = text.replace(
        "speeds: {min: 140 km/h, max: 360 km/h, step: 5 km/h}",
        "speeds: {min: 200 km/h, max: 360 km/h, step: 10 km/h}",
    )
    case = folder / "quick.yaml"
    case.write_text(text)
    return case


@pytest.fixture(scope="module")
def quick_run(quick_case: Path):
    out = quick_case.parent / "out"
    proc = run(str(quick_case), "--out", str(out), "--format", "json,csv", "--quiet")
    return proc, out


def test_run_writes_the_contract_outputs(quick_run):
    proc, out = quick_run
    assert proc.returncode in (0, 1), proc.stderr
    assert sorted(p.name for p in out.iterdir()) == [
        ".eurocheck-output",
        "envelopes.csv",
        "results.json",
    ]
    results = json.loads((out / "results.json").read_text())
    for key in ("eurocheck_version", "case", "modes", "checks", "verdict"):
        assert key in results
    assert results["verdict"] in ("pass", "fail", "incomplete")
    modes = results["modes"]["moving-force"]
    assert modes["frequency_hz"][0] == pytest.approx(5.0, rel=1e-3)
    assert len(modes["shapes"]) == len(modes["frequency_hz"]) == len(modes["modal_mass_kg"])
    assert len(modes["shapes"][0]) == len(modes["x_m"])
    # first mode of a simply supported span: sin(πx/L), scaled to max |φ| = 1
    x = np.asarray(modes["x_m"])
    np.testing.assert_allclose(np.abs(modes["shapes"][0]), np.sin(np.pi * x / 20.0), atol=1e-3)
    for f in results["checks"]:
        for key in (
            "id",
            "standard",
            "clause",
            "title",
            "value",
            "limit",
            "unit",
            "utilisation",
            "status",
            "governing",
        ):
            assert key in f
        assert set(f["governing"]) >= {"model", "train", "speed_kmh", "location_m"}
    header = (out / "envelopes.csv").read_text().splitlines()[0].split(",")
    assert header[:6] == [
        "model",
        "train",
        "speed_kmh",
        "deck_acc_max_ms2",
        "deck_acc_location_m",
        "deck_disp_max_m",
    ]
    for col in ("phi_dyn", "wheel_unloading_max", "contact_loss_max_s", "car_body_acc_max_ms2"):
        assert col in header
    expected_status = 1 if results["verdict"] == "fail" else 0
    assert proc.returncode == expected_status


def test_default_jobs_and_jobs_1_give_the_same_findings(quick_run, quick_case: Path):
    """``--jobs`` defaults to every core; one thread must give the same findings (value,
    governing train, speed and location of each) and the same envelopes.csv bytes."""
    proc, out = quick_run
    assert proc.returncode in (0, 1), proc.stderr
    one = quick_case.parent / "one-job"
    proc1 = run(str(quick_case), "--out", str(one), "--format", "json,csv", "-q", "--jobs", "1")
    assert proc1.returncode == proc.returncode, proc1.stderr
    default = json.loads((out / "results.json").read_text())
    single = json.loads((one / "results.json").read_text())
    assert default["checks"] == single["checks"] and default["verdict"] == single["verdict"]
    assert len(default["checks"]) > 5
    assert (out / "envelopes.csv").read_bytes() == (one / "envelopes.csv").read_bytes()


def test_exit_status_1_when_a_check_fails(tmp_path: Path, quick_case: Path):
    """A very flexible, light deck: deck acceleration far above any limit -> a failed check, exit 1."""
    text = quick_case.read_text().replace("mass: 10 t/m", "mass: 3 t/m").replace("1.6211e10", "3e9")
    case = tmp_path / "soft.yaml"
    case.write_text(text)
    proc = run(str(case), "--out", str(tmp_path / "o"), "--format", "json", "--quiet")
    results = json.loads((tmp_path / "o" / "results.json").read_text())
    assert results["verdict"] == "fail"
    assert any(f["status"] == "fail" for f in results["checks"])
    assert proc.returncode == 1


def test_invalid_input_exit_2_and_nothing_written(tmp_path: Path):
    case = tmp_path / "bad.yaml"
    case.write_text(
        EXAMPLE.read_text()
        .replace("mass: 10 t/m", "mass: 35 GPa")
        .replace("track: ballasted", "track: x")
    )
    proc = run(str(case))
    assert proc.returncode == 2
    assert (
        "bad.yaml:" in proc.stderr
        and "bridge.mass" in proc.stderr
        and "bridge.track" in proc.stderr
    )
    assert "Traceback" not in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


def test_missing_file_exit_2(tmp_path: Path):
    proc = run(str(tmp_path / "nope.yaml"))
    assert proc.returncode == 2
    assert "no such file" in proc.stderr and "Traceback" not in proc.stderr


def test_failed_run_leaves_previous_outputs_and_no_temp(tmp_path: Path, quick_case: Path):
    """A run that cannot complete (unknown train) exits 2 and writes nothing."""
    case = tmp_path / "x.yaml"
    case.write_text(
        quick_case.read_text().replace(
            "trains: [HSLM-A1, HSLM-A4, HSLM-A9]", "trains: [NO-SUCH-TRAIN]"
        )
    )
    proc = run(str(case), "--out", str(tmp_path / "o"))
    assert proc.returncode == 2, proc.stderr
    assert "NO-SUCH-TRAIN" in proc.stderr
    assert (
        "x.yaml:15: analysis.trains[0]: unknown train" in proc.stderr
    )  # located like any input error
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.yaml"]


def test_bad_format_option(tmp_path: Path):
    proc = run(str(EXAMPLE), "--format", "docx", "--out", str(tmp_path / "o"))
    assert proc.returncode == 2 and "docx" in proc.stderr
    assert not (tmp_path / "o").exists()


def test_init_writes_a_valid_commented_case(tmp_path: Path):
    from eurocheck.case import load_case

    r = CliRunner().invoke(main, ["init", str(tmp_path / "b.yaml")])
    assert r.exit_code == 0, r.output
    text = (tmp_path / "b.yaml").read_text()
    assert text.count("#") > 10
    assert load_case(tmp_path / "b.yaml").bridge.spans == [20.0]
    r = CliRunner().invoke(main, ["init", str(tmp_path / "b.yaml")])
    assert r.exit_code == 2


def test_schema_is_json_schema_of_the_case():
    r = CliRunner().invoke(main, ["schema"])
    assert r.exit_code == 0
    schema = json.loads(r.output)
    assert schema["type"] == "object"
    assert set(schema["required"]) == {"name", "bridge", "line"}
    bridge = schema["$defs"]["Bridge"]["properties"]
    assert "e.g. '20 m'" in json.dumps(bridge["spans"])


def test_version_and_help():
    from eurocheck import __version__

    r = CliRunner().invoke(main, ["--version"])
    assert r.exit_code == 0 and __version__ in r.output
    r = CliRunner().invoke(main, ["--help"])
    assert r.exit_code == 0 and "eurocheck bridge.yaml" in r.output and "Example" in r.output
    r = CliRunner().invoke(main, ["run", "--help"])
    assert r.exit_code == 0 and "--jobs" in r.output and "--quiet" in r.output


def test_rules_listing_table_and_json():
    r = CliRunner().invoke(main, ["rules", "--json"])
    assert r.exit_code == 0, r.output
    listing = json.loads(r.output)
    assert len(listing["sha256"]) == 64
    rows = listing["rules"]
    ids = {row["id"] for row in rows}
    assert "en1991-2.hslm-a" in ids and "en1990-a2.frequency-cutoff" in ids
    assert all(row["provenance"] in ("confirmed", "recommended", "user") for row in rows)
    r = CliRunner().invoke(main, ["rules"])
    assert r.exit_code == 0 and "6.4.6.3.1" in r.output


def test_rules_unknown_annex_exit_2():
    r = CliRunner().invoke(main, ["rules", "--annex", "no-such-annex"])
    assert r.exit_code == 2


def test_the_command_runs_blas_on_one_thread_unless_told(monkeypatch):
    """``eurocheck`` sets OPENBLAS/OMP/MKL_NUM_THREADS to 1 where the user has not set them
    (many small banded solves: OpenBLAS's threads made a 4 ms factorisation 0.3 s on a loaded
    machine; the parallelism is --jobs), and leaves a user's setting alone."""
    from eurocheck import cli

    seen = {}
    monkeypatch.setattr(cli, "main", lambda: seen.update({v: os.environ.get(v) for v in
                                                          cli.BLAS_THREADS_ENV}))  # fmt: skip
    monkeypatch.setattr(cli, "_EXIT_WITHOUT_TEARDOWN", False)
    for var in cli.BLAS_THREADS_ENV:
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("MKL_NUM_THREADS", "4")
    cli.entry()
    assert seen == {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "4"}
