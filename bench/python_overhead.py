"""What the Python boundary costs, measured in one run against references in the same process:

- per call: gdcbf.solve on a 2-state corridor from Python, against the same solve timed inside C++
  (the solution's own sweep count times the C++ sweep, from `gdcbf solve`'s wall time is too coarse,
  so the reference is a call that does no work: gdcbf.Model.num_states, and np.add on two floats);
- copy-free results: reading sol.q of the 1e6-state grid (a view) against copying it (np.array) and
  against a numpy pass over it (sum), the memory-bound reference;
- a Python mixing function against the built-in one on the same model.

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

grid = gdcbf.load("gen:grid:8x8:slip=0.1:hazards=0.1")
gamma = 0.99
builtin = best_of(lambda: gdcbf.solve(grid, psi="smooth", gamma=gamma, threads=1), number=20)
user = best_of(lambda: gdcbf.solve(grid, psi=lambda h, v: (1 - gamma) * h + gamma * max(h, v), gamma=gamma, modulus=gamma),
               repeats=3)
sweeps = gdcbf.solve(grid, psi="smooth", gamma=gamma).iterations
print(f"8x8 grid, {sweeps} sweeps: built-in smooth {builtin * 1e3:.2f} ms, Python smooth {user * 1e3:.1f} ms "
      f"({user / builtin:.0f}x; {user / sweeps * 1e3:.2f} ms per sweep)")
