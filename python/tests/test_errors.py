"""Bad input raises gdcbf.InputError (a ValueError) with the command line's one-line message; never a
crash."""

import numpy as np
import pytest

import gdcbf


def test_a_missing_file_names_it(tmp_path, gdcbf_cli):
    missing = tmp_path / "missing.json"
    with pytest.raises(gdcbf.InputError) as e:
        gdcbf.load(str(missing))
    cli = gdcbf_cli("solve", missing, check=False)
    assert cli.returncode == 1
    assert str(e.value) in cli.stderr  # the same line: "gdcbf: <message>"
    assert isinstance(e.value, ValueError)


def test_a_malformed_model_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "gdcbf-mdp/1", "states": [')
    with pytest.raises(gdcbf.InputError, match="bad.json"):
        gdcbf.solve(str(bad))


def test_probabilities_that_do_not_sum_to_one():
    with pytest.raises(gdcbf.InputError, match="sum"):
        gdcbf.Model.from_arrays([0, 1], [0, 2], [0, 0], [0.5, 0.4], cost=[0.0])


def test_arrays_of_the_wrong_shape_or_values():
    with pytest.raises(gdcbf.InputError, match="one-dimensional"):
        gdcbf.Model.from_arrays(np.zeros((2, 2)), [0, 1], [0], [1.0], cost=[0.0])
    with pytest.raises(gdcbf.InputError, match="not an index"):
        gdcbf.Model.from_arrays([0, 1], [0, 1], [-1], [1.0], cost=[0.0])
    with pytest.raises(gdcbf.InputError, match="h or cost"):
        gdcbf.Model.from_arrays([0, 1], [0, 1], [0], [1.0])


def test_unknown_options():
    with pytest.raises(gdcbf.InputError, match="psi"):
        gdcbf.solve("gen:corridor:3", psi="nonsense")
    with pytest.raises(gdcbf.InputError, match="aggregate"):
        gdcbf.solve("gen:corridor:3", aggregate="mean")
    with pytest.raises(gdcbf.InputError):
        gdcbf.solve("gen:nonsense:3")
    with pytest.raises(TypeError):
        gdcbf.solve(42)


def test_a_failing_python_mixing_function_raises_its_own_error():
    def psi(h, v):
        raise RuntimeError("my psi failed")

    with pytest.raises(RuntimeError, match="my psi failed"):
        gdcbf.solve("gen:corridor:3", psi=psi)


def test_solve_options_that_make_no_solve_are_refused():
    # A NaN tolerance is never met: every one of max_iter sweeps would run without a word.
    with pytest.raises(gdcbf.InputError, match=r"^solve: tol: nan is not a number >= 0$"):
        gdcbf.solve("gen:leakage", tol=float("nan"))
    with pytest.raises(gdcbf.InputError, match=r"^solve: tau: 2 is not in \[0, 1\]$"):
        gdcbf.solve("gen:leakage", aggregate="expectile", tau=2.0)
    with pytest.raises(gdcbf.InputError, match=r"^solve: q0\[1\]: nan is not a finite number$"):
        gdcbf.solve("gen:leakage", q0=[0.0, float("nan"), 0.0, 0.0])


def test_a_team_larger_than_a_process_may_start_is_refused():
    # 99 999 threads ended the process with a segmentation fault.
    with pytest.raises(ValueError, match="99999 threads; from 0 .all cores. to 1024"):
        gdcbf.solve("gen:leakage", threads=99999)


def test_stepping_a_task_before_its_first_reset_is_refused():
    task = gdcbf.Task("DoubleIntegrator")
    with pytest.raises(gdcbf.InputError, match=r"^DoubleIntegrator: step: no episode yet: call reset\(seed\) first$"):
        task.step([0.0])
    task.reset(1)
    task.step([0.0])  # an episode now
    with pytest.raises(gdcbf.InputError, match="no episode yet"):
        gdcbf.make_env("DoubleIntegrator").step([0.0])


def test_counts_that_give_nothing_to_do_are_refused(tmp_path):
    with pytest.raises(ValueError, match=r"^collect: episodes is 0; it must be at least 1$"):
        gdcbf.collect("DoubleIntegrator", episodes=0)
    with pytest.raises(ValueError, match=r"^audit: cases is 0; it must be at least 1$"):
        gdcbf.audit(cases=0)
    data = gdcbf.collect("DoubleIntegrator", episodes=2)
    for key in ("steps", "metrics_every", "checkpoint_every"):
        with pytest.raises(ValueError, match=rf"^train: {key} is 0; it must be at least 1$"):
            gdcbf.train(data, out=str(tmp_path / key), **{key: 0})
        assert not (tmp_path / key).exists()  # refused before the run directory is made
