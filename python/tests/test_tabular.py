"""The exact engine from Python against the command line on the same inputs: the same numbers bit for
bit (the same C++ runs), results as numpy views without copies, models from arrays and lists."""

import numpy as np
import pytest

import gdcbf

GRID = "gen:grid:8x8:slip=0.1:hazards=0.1"


def q_of_cli(solution):
    # gdcbf-solution/1: per state, its choices with Q (shortest round-trip decimal, so exact).
    return np.array([c["Q"] for s in solution["states"] for c in s["choices"]])


@pytest.mark.parametrize("psi", gdcbf.psi_names)
def test_solve_matches_the_command_line_bit_for_bit(solution_json, psi):
    cli = solution_json(GRID, "--psi", psi)
    sol = gdcbf.solve(GRID, psi=psi)
    assert np.array_equal(sol.q, q_of_cli(cli))
    assert sol.iterations == cli["iterations"]
    assert sol.error_bound == cli["error_bound"]


def test_expectile_aggregation_matches_the_command_line(solution_json):
    cli = solution_json(GRID, "--aggregate", "expectile", "--tau", "0.7", "--gamma", "0.9")
    sol = gdcbf.solve(GRID, aggregate="expectile", tau=0.7, gamma=0.9)
    assert np.array_equal(sol.q, q_of_cli(cli))


def test_results_are_views_of_the_result_not_copies():
    sol = gdcbf.solve(GRID)
    q = sol.q
    assert not q.flags.owndata and not q.flags.writeable
    assert np.shares_memory(q, sol.q)  # two reads, one buffer
    del sol
    assert np.isfinite(q).all()  # the view keeps its owner alive
    model = gdcbf.load(GRID)
    assert np.shares_memory(model.h, model.h) and not model.successor.flags.owndata


def test_a_model_from_its_own_arrays_solves_to_the_same_numbers():
    model = gdcbf.load(GRID)
    again = gdcbf.Model.from_arrays(
        model.choice_begin, model.transition_begin, model.successor, model.probability,
        h=model.h, cost=model.cost, reward=model.reward, gamma=model.gamma,
        action_names=model.action_names, choice_action=model.choice_action,
    )
    assert np.array_equal(gdcbf.solve(model).q, gdcbf.solve(again).q)


def test_a_model_from_lists():
    # A chain 0 -> 1 -> 2 where 2 is absorbing and costly; state 0 may also stay put.
    model = gdcbf.Model.from_lists([
        [{"successors": [(1, 1.0)], "action": "go"}, {"successors": [(0, 1.0)], "action": "stay"}],
        [{"successors": [(2, 1.0)]}],
        [{"successors": [(2, 1.0)], "cost": 1.0}],
    ], gamma=0.9)
    assert (model.num_states, model.num_choices, model.num_transitions) == (3, 4, 4)
    exact = gdcbf.exact_safe_set(model)
    assert list(exact.safe_state) == [1, 0, 0]
    assert list(exact.safe_choice) == [0, 1, 0, 0]
    assert exact.state_steps[1] == 1 and exact.safe_state[0] and exact.choice_steps[1] == gdcbf.ExactSafeSet.never
    sol = gdcbf.solve(model, psi="smooth")
    assert list(sol.safe) == [False, True, False, False] and sol.certain.all()


def test_a_python_mixing_function_gives_the_builtin_numbers():
    gamma = 0.95
    builtin = gdcbf.solve(GRID, psi="smooth", gamma=gamma)
    mine = gdcbf.solve(GRID, psi=lambda h, v: (1 - gamma) * h + gamma * max(h, v), gamma=gamma, modulus=gamma,
                       psi_name="my smooth")
    assert mine.psi == "my smooth"
    assert np.array_equal(mine.q, builtin.q)
    assert mine.error_bound == pytest.approx(builtin.error_bound, rel=0, abs=0)
    # Without a claimed modulus no verdict is certain.
    assert np.isinf(gdcbf.solve(GRID, psi=lambda h, v: max(h, gamma * v), gamma=gamma, max_iter=50).error_bound)


def test_exact_safe_set_agrees_with_the_fixed_point():
    sol = gdcbf.solve(GRID, psi="smooth")
    exact = gdcbf.exact_safe_set(GRID)
    assert np.array_equal(sol.v <= 0, exact.safe_state == 1)


def test_verify_returns_the_checks_as_dicts(gdcbf_cli):
    checks = gdcbf.verify("gen:corridor:4", psis=["smooth"])
    ids = [c["id"] for c in checks]
    assert "a" in ids and "f1" in ids
    contraction = next(c for c in checks if c["id"] == "a")
    assert contraction["verdict"] == "holds" and contraction["psi"] == "smooth"
    assert {"paper", "statement", "measure", "witness", "condition"} <= set(contraction)


def test_audit_tallies_the_statements():
    result = gdcbf.audit(12, seed=3, threads=1)
    assert result["completed"] == 12 and not result["interrupted"]
    cell = next(c for c in result["cells"] if c["id"] == "a" and c["psi"] == "smooth")
    assert cell["holds"] + cell["fails"] + cell["not_applicable"] + cell["undecided"] == 12


def test_verify_measures_a_python_mixing_function():
    gamma = 0.9
    # The built-in smooth, written in Python: the same verdicts as the built-in's on every statement.
    mine = gdcbf.verify("gen:chute:6:gamma=0.9", psi=lambda h, v: (1 - gamma) * h + gamma * max(h, v), gamma=gamma,
                        modulus=gamma, psi_name="my smooth")
    builtin = {c["id"]: c["verdict"] for c in gdcbf.verify("gen:chute:6:gamma=0.9", psis=["smooth"])}
    assert all(c["psi"] == "my smooth" for c in mine)
    for c in mine:
        if c["id"] in ("h1", "h2", "h3"):
            assert c["verdict"] == "n/a"
        else:
            assert c["verdict"] == builtin[c["id"]], c["id"]
    # Not a contraction: psi = h + 1.5 v fails statement (a).
    bad = gdcbf.verify("gen:chute:6:gamma=0.9", psi=lambda h, v: h + 1.5 * v, gamma=gamma)
    assert next(c for c in bad if c["id"] == "a")["verdict"] == "fails"
