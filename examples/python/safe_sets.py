"""Three mixing functions, three safe sets: a gridworld solved with each built-in Psi, each learnt set
{V <= 0} compared with the exact one (graph search), and drawn side by side with matplotlib when
Debian's python3-matplotlib is there (else printed as text).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/safe_sets.py [MAP] [OUT.png]
"""

import os
import sys

import numpy as np

import gdcbf

here = os.path.dirname(os.path.abspath(__file__))
path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "gridworld", "rooms.map")
out = sys.argv[2] if len(sys.argv) > 2 else "rooms-safe-sets.png"

model = gdcbf.load(path)
exact = gdcbf.exact_safe_set(model)
# A gridworld's layout: each state's (column, row).
cells = [(int(x), int(y)) for x, y in model.position]

sets = {}
for psi in ("maximum", "smooth", "additive"):
    sol = gdcbf.solve(model, psi=psi)
    learnt = sol.v <= 0
    sets[psi] = learnt
    wrong_safe = int(np.sum(learnt & (exact.safe_state == 0)))
    wrong_unsafe = int(np.sum(~learnt & (exact.safe_state == 1)))
    print(f"{psi:>8}: {int(learnt.sum())} of {model.num_states} states learnt safe; exact {exact.num_safe_states}; "
          f"learnt safe but doomed {wrong_safe}, exact safe but learnt unsafe {wrong_unsafe}; "
          f"{sol.iterations} sweeps, error bound {sol.error_bound:.1e}")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("(no matplotlib: install Debian's python3-matplotlib for the picture)")
    sys.exit(0)

if not cells:
    print("(the model has no layout: nothing to draw)")
    sys.exit(0)
width = 1 + max(c[0] for c in cells)
height = 1 + max(c[1] for c in cells)
fig, axes = plt.subplots(1, 4, figsize=(16, 4))
panels = [("exact", exact.safe_state == 1)] + list(sets.items())
for ax, (title, safe) in zip(axes, panels):
    image = np.full((height, width), np.nan)
    for (x, y), ok in zip(cells, safe):
        image[y, x] = 1.0 if ok else 0.0
    ax.imshow(image, cmap="RdYlGn", vmin=0, vmax=1)
    ax.set_title(f"{title}: {int(np.sum(safe))} safe")
    ax.set_xticks([])
    ax.set_yticks([])
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"wrote {out}")
