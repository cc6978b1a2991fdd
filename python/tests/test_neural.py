"""The trainer from Python: a run trained from a DSRL-style dict equals, bit for bit, the same run
trained by the command line on the same data; policy and critics on numpy batches; Ctrl-C-like stops
through the progress callback leave a run that resumes."""

import numpy as np
import pytest

import gdcbf

OPTIONS = dict(hidden=[16, 16], batch_size=32, normalize_observations=True)


@pytest.fixture(scope="module")
def data():
    return gdcbf.collect("DoubleIntegrator", episodes=6, seed=2)


def test_collect_gives_the_dsrl_layout(data):
    n = len(data["rewards"])
    assert data["observations"].shape == (n, 4) and data["actions"].shape == (n, 1)
    assert data["next_observations"].shape == (n, 4)
    for key in ("costs", "terminals", "timeouts"):
        assert data[key].shape == (n,)
    assert data["attributes"]["task"].startswith("DoubleIntegrator")


def test_training_from_a_dict_equals_the_command_line(data, tmp_path, gdcbf_cli):
    run = gdcbf.train(data, str(tmp_path / "py"), method="gdcbf-smooth", steps=300, metrics_every=50, seed=4, **OPTIONS)
    assert run.steps == 300
    gdcbf_cli("train", "--data", tmp_path / "py" / "dataset.h5", "-o", tmp_path / "cli", "--method", "gdcbf-smooth",
              "--steps", 300, "--metrics-every", 50, "--seed", 4, "--hidden", "16,16", "--batch-size", 32, "--normalize",
              "--threads", 1)
    assert (tmp_path / "py" / "metrics.csv").read_bytes() == (tmp_path / "cli" / "metrics.csv").read_bytes()
    cli = gdcbf.load_run(str(tmp_path / "cli"))
    obs = data["observations"][:100]
    act = data["actions"][:100]
    assert np.array_equal(run.q_h(obs, act), cli.q_h(obs, act))
    assert np.array_equal(run.q_r(obs, act), cli.q_r(obs, act))


def test_policy_and_critics_on_batches(data, tmp_path):
    run = gdcbf.train(data, str(tmp_path / "run"), steps=100, **OPTIONS)
    obs = data["observations"][:10]
    actions = run.act(obs, rule="mean")
    assert actions.shape == (10, 1) and np.all(np.abs(actions) <= 1)
    assert run.act(obs[0], rule="mean").shape == (1,)
    assert np.array_equal(run.act(obs, rule="argmin-qh", seed=5), run.act(obs, rule="argmin-qh", seed=5))
    assert run.q_h(obs, actions).shape == (10,)
    with pytest.raises(gdcbf.InputError, match="shape"):
        run.q_h(obs[:, :3], actions)
    with pytest.raises(gdcbf.InputError, match="actions"):
        run.q_h(obs, actions[:5])


def test_progress_stops_the_run_and_it_resumes(data, tmp_path):
    seen = []

    def progress(step, total):
        seen.append(step)
        return step < 150

    out = str(tmp_path / "stopped")
    gdcbf.train(data, out, steps=400, progress=progress, progress_every=0.0, checkpoint_every=1000, **OPTIONS)
    stopped = gdcbf.load_run(out)
    assert 150 <= stopped.steps < 400 and seen[-1] == stopped.steps
    resumed = gdcbf.train(None, out, steps=400, resume=True)
    assert resumed.steps == 400


def test_bad_datasets_and_options(data, tmp_path):
    broken = dict(data)
    del broken["costs"]
    with pytest.raises(gdcbf.InputError, match="costs"):
        gdcbf.train(broken, str(tmp_path / "a"), steps=10)
    nan = {k: (v.copy() if hasattr(v, "copy") else v) for k, v in data.items()}
    nan["rewards"][3] = np.nan
    with pytest.raises(gdcbf.InputError, match="rewards"):
        gdcbf.train(nan, str(tmp_path / "b"), steps=10)
    with pytest.raises(gdcbf.InputError, match="no_such_option"):
        gdcbf.train(data, str(tmp_path / "c"), steps=10, no_such_option=3)
    with pytest.raises(gdcbf.InputError, match="method"):
        gdcbf.train(data, str(tmp_path / "d"), steps=10, method="nonsense")


def test_ctrl_c_stops_training_with_a_checkpoint(data, tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    gdcbf.write_dataset(data, str(tmp_path / "data.h5"))
    out = tmp_path / "interrupted"
    script = (f"import gdcbf\n"
              f"gdcbf.train({str(tmp_path / 'data.h5')!r}, {str(out)!r}, steps=10**8, metrics_every=10, "
              f"hidden=[16, 16], batch_size=32, progress_every=0.05)\n")
    child = subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    for _ in range(600):
        if (out / "metrics.csv").exists() and len((out / "metrics.csv").read_text().splitlines()) > 3:
            break
        time.sleep(0.05)
    child.send_signal(signal.SIGINT)
    _, stderr = child.communicate(timeout=120)
    assert child.returncode != 0 and "KeyboardInterrupt" in stderr
    run = gdcbf.load_run(str(out))  # the checkpoint is there and whole
    assert 0 < run.steps < 10**8
    resumed = gdcbf.train(None, str(out), steps=run.steps + 20, resume=True)
    assert resumed.steps == run.steps + 20


def test_a_runs_record_trains_the_same_run_from_python_and_the_command_line(data, tmp_path, gdcbf_cli):
    """gdcbf train --config X and gdcbf.train(..., **X) build their settings with one library call: the
    same record (config.json) gives the same run, its non-default budget and cadence included."""
    import json

    path = tmp_path / "data.h5"
    gdcbf.write_dataset(data, str(path))
    gdcbf_cli("train", "--data", path, "-o", tmp_path / "cli", "--steps", 130, "--metrics-every", 20,
              "--checkpoint-every", 60, "--psi", "additive", "--hidden", "16,16", "--batch-size", 32, "--seed", 3,
              "--qh-interval-lipschitz", 1e-3, "--threads", 1)
    record_path = tmp_path / "cli" / "config.json"
    record = json.loads(record_path.read_text())
    assert record["steps"] == 130 and record["metrics_every"] == 20 and record["checkpoint_every"] == 60
    assert record["qh_interval_lipschitz"] == 1e-3
    assert record["data"] == str(path) and record["data_checksum"].startswith("crc32:")
    runs = {
        "keywords": lambda out: gdcbf.train(str(path), out, progress=False, **record),
        "config path": lambda out: gdcbf.train(None, out, config=str(record_path), progress=False),
        "config dict": lambda out: gdcbf.train(None, out, config=record, progress=False),
    }
    for name, train in runs.items():
        out = tmp_path / name.replace(" ", "-")
        assert train(str(out)).steps == 130, name
        assert (out / "config.json").read_bytes() == record_path.read_bytes(), name
        assert (out / "metrics.csv").read_bytes() == (tmp_path / "cli" / "metrics.csv").read_bytes(), name
    gdcbf_cli("train", "-o", tmp_path / "cli-again", "--config", record_path, "--threads", 1)
    assert (tmp_path / "cli-again" / "metrics.csv").read_bytes() == (tmp_path / "cli" / "metrics.csv").read_bytes()
    # Other data under the record's checksum is refused before anything is written.
    with open(path, "ab") as f:
        f.write(b"x")
    with pytest.raises(gdcbf.InputError, match="not the run's data"):
        gdcbf.train(None, str(tmp_path / "changed"), config=record, progress=False)
    assert not (tmp_path / "changed" / "config.json").exists()


def test_training_prints_its_progress_unless_told_not_to(data, tmp_path, capsys):
    gdcbf.train(data, str(tmp_path / "loud"), steps=40, progress_every=0.0, **OPTIONS)
    assert "train: 40/40 steps" in capsys.readouterr().err
    gdcbf.train(data, str(tmp_path / "quiet"), steps=40, progress=False, **OPTIONS)
    assert capsys.readouterr().err == ""
