"""gdcbf: persistent-safety-set guided offline safe reinforcement learning.

The exact engine (models, the safety operator's fixed point, the exact safe set, the theorem checks),
the offline trainer and the built-in continuous tasks, from numpy; the work is done by the C++ core.

    >>> import gdcbf
    >>> sol = gdcbf.solve("gen:grid:8x8:slip=0.1:hazards=0.1", psi="smooth")
    >>> exact = gdcbf.exact_safe_set("gen:grid:8x8:slip=0.1:hazards=0.1")
    >>> bool(((sol.v <= 0) == (exact.safe_state == 1)).all())
    True

Bad input (a malformed file, probabilities that do not sum to 1, an unknown option) raises
gdcbf.InputError, a ValueError, with the same one-line message as the command line.
"""

from ._gdcbf import (  # noqa: F401
    ExactSafeSet,
    InputError,
    Model,
    Run,
    Solution,
    Task,
    audit,
    certify,
    collect,
    exact_safe_set,
    load,
    load_run,
    psi_names,
    read_dataset,
    solve,
    task_names,
    train,
    verify,
    write_dataset,
)
from .envs import Box, Env, make_env, register_gymnasium  # noqa: F401

__all__ = [
    "Box", "Env", "ExactSafeSet", "InputError", "Model", "Run", "Solution", "Task", "audit", "certify", "collect",
    "exact_safe_set", "load", "load_run", "make_env", "psi_names", "read_dataset", "register_gymnasium", "solve",
    "task_names", "train", "verify", "write_dataset",
]
