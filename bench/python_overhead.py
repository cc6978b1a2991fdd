"""What the Python boundary costs, measured in one run against references in the same process:

- per call: gdcbf.solve on a 2-state corridor (a model and a gen: spec), against a call that does no
  work (reading gdcbf.Model.num_states);
- copy-free results: reading sol.q of the 1e6-state grid (a view) against copying it (np.array) and
  against a numpy pass over it (sum), the memory-bound reference;
- a Python mixing function against the built-in one on the same model and sweeps.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_overhead.py
"""

import time

import numpy as np

import gdcbf


def best_of(f, repeats=5, number=1):
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(number):
            f()
        best = min(best, (time.perf_counter() - start) / number)
    return best


tiny = gdcbf.load("gen:corridor:2")
noop = best_of(lambda: tiny.num_states, number=20000)
solve_tiny = best_of(lambda: gdcbf.solve(tiny, threads=1), number=2000)
solve_spec = best_of(lambda: gdcbf.solve("gen:corridor:2", threads=1), number=2000)
print(f"per call: solve(tiny model) {solve_tiny * 1e6:.1f} us, solve('gen:corridor:2') {solve_spec * 1e6:.1f} us, "
      f"an attribute read {noop * 1e6:.2f} us")

big = gdcbf.load("gen:grid:1000x1000:slip=0.1:hazards=0.05")
start = time.perf_counter()
sol = gdcbf.solve(big, psi="smooth", threads=1, max_iter=20)
solve_big = time.perf_counter() - start
view = best_of(lambda: sol.q, number=1000)
copy = best_of(lambda: np.array(sol.q), repeats=5)
summed = best_of(lambda: sol.q.sum(), repeats=5)
print(f"1e6-state grid ({big.num_choices} choices): 20 sweeps {solve_big:.2f} s; sol.q view {view * 1e6:.2f} us, "
      f"np.array(sol.q) copy {copy * 1e3:.2f} ms, sol.q.sum() {summed * 1e3:.2f} ms "
      f"(view / sum {view / summed:.1e}, copy / sum {copy / summed:.2f})")

grid = gdcbf.load("gen:grid:100x100:slip=0.1:hazards=0.1")
gamma = 0.99
sweeps = 50  # a fixed number of sweeps, so that both do the same work
# Maximum converges slowly (its fixed point is approached, not reached), so both really do `sweeps`.
assert gdcbf.solve(grid, psi="maximum", gamma=gamma, max_iter=sweeps, tol=0).iterations == sweeps
builtin = best_of(lambda: gdcbf.solve(grid, psi="maximum", gamma=gamma, threads=1, max_iter=sweeps, tol=0), repeats=5)
user = best_of(lambda: gdcbf.solve(grid, psi=lambda h, v: max(h, gamma * v), gamma=gamma, modulus=gamma,
                                   max_iter=sweeps, tol=0), repeats=2)
print(f"100x100 grid ({grid.num_choices} choices), {sweeps} sweeps: built-in maximum {builtin * 1e3:.1f} ms, Python maximum "
      f"{user * 1e3:.0f} ms ({user / builtin:.0f}x; {user / sweeps / grid.num_choices * 1e9:.0f} ns per choice and sweep)")
