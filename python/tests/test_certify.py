"""gdcbf.certify from Python: the same verdicts per cell as gdcbf certify --json on the same run, the
per-cell boxes of the plane, and bad options refused with gdcbf.InputError."""

import csv
import json

import numpy as np
import pytest

import gdcbf


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    # About a second of training: enough for the network to claim part of the plane (125 of 357 cells).
    data = gdcbf.collect("DoubleIntegrator", episodes=40, seed=3)
    out = tmp_path_factory.mktemp("certify") / "run"
    return gdcbf.train(data, str(out), method="gdcbf-smooth", steps=20000, seed=5, hidden=[16, 16], batch_size=64,
                       normalize_observations=True, safety_signal="constraint", progress=False)


def test_certify_equals_the_command_line(run, tmp_path, gdcbf_cli):
    ours = gdcbf.certify(run, cells=(21, 17), horizon=2, threads=2, progress=False)
    gdcbf_cli("certify", run.run_dir, "--cells", "21x17", "--horizon", 2, "--threads", 1, "--json", tmp_path / "c.json",
              "--no-plot")
    with open(tmp_path / "c.csv") as f:
        rows = list(csv.DictReader(f))
    assert ours["axes"] == ["p", "v"] and ours["task"].startswith("DoubleIntegrator")
    assert len(rows) == 21 * 17 == len(ours["learnt"]) == ours["lo"].shape[0]
    for flag in ("learnt", "certified", "exact", "doomed", "claimed"):
        assert np.array_equal(ours[flag], np.array([int(r[flag]) for r in rows], dtype=bool)), flag
    for i, axis in enumerate(ours["axes"]):
        assert np.allclose(ours["lo"][:, i], [float(r[axis + "_lo"]) for r in rows], rtol=1e-12, atol=0)
        assert np.allclose(ours["hi"][:, i], [float(r[axis + "_hi"]) for r in rows], rtol=1e-12, atol=0)
    summary = json.loads((tmp_path / "c.json").read_text())
    assert ours["exact"].sum() > 0 and ours["learnt"].sum() > 0
    assert ours["certified_outside_exact"] == 0
    assert summary["format"] == "gdcbf-certify/1"


def test_certify_refuses_bad_options(run):
    with pytest.raises(gdcbf.InputError, match="expected tracked or any"):
        gdcbf.certify(run, phase="sometimes")
    with pytest.raises(gdcbf.InputError, match="expected linear or interval"):
        gdcbf.certify(run.run_dir, bounds="exact")
    with pytest.raises(gdcbf.InputError, match="at least 2 cells"):
        gdcbf.certify(run, cells=(1, 10))


def test_subdivided_certificate_equals_the_command_line(run, tmp_path, gdcbf_cli):
    # The shares of each cell's area certified after subdividing the open cells, from both front ends.
    ours = gdcbf.certify(run, cells=(21, 17), subdivide=2, threads=2, progress=False)
    plain = gdcbf.certify(run, cells=(21, 17), threads=2, progress=False)
    gdcbf_cli("certify", run.run_dir, "--cells", "21x17", "--subdivide", 2, "--threads", 1, "--json", tmp_path / "s.json",
              "--no-plot")
    with open(tmp_path / "s.csv") as f:
        rows = list(csv.DictReader(f))
    assert np.array_equal(ours["certified_share"], np.array([float(r["certified_share"]) for r in rows]))
    assert np.array_equal(plain["certified_share"], plain["certified"].astype(float))
    assert np.all((ours["certified_share"] >= 0) & (ours["certified_share"] <= 1))
    assert np.all(ours["certified"] >= plain["certified"])  # nothing certified before is lost
    assert ours["certified_of_learnt"] >= plain["certified_of_learnt"]
    summary = json.loads((tmp_path / "s.json").read_text())
    assert summary["subdivide"] == 2 and [level["level"] for level in summary["subdivision"]] == [1, 2]
    assert summary["share"]["certified_of_learnt"] == pytest.approx(ours["certified_of_learnt"], rel=1e-12)
