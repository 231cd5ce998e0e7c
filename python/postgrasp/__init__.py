"""postgrasp: which grasp is best for the motion after it, in-process from Python.

The Rust core (IK for redundant arms, RNEA, CRBA, the paper's TOV, TME and TEM
metrics, multi-objective selection, the rapier simulation) behind NumPy arrays:

    import postgrasp
    scene, task = postgrasp.Scene.paper(), postgrasp.Task.paper(1)
    result = postgrasp.evaluate(scene, task)
    print(result.h_tov, result.best_tov)

Bad input raises :class:`InputError` (a ``ValueError``) with the CLI's
message; Ctrl-C raises ``KeyboardInterrupt`` within about a second and the
next call runs normally. See docs/python.md.
"""
from ._native import (
    Evaluation,
    InputError,
    Scene,
    Task,
    __version__,
    dynamics,
    evaluate,
    pareto,
    robust,
    simulate,
)

__all__ = [
    "Evaluation",
    "InputError",
    "Scene",
    "Task",
    "__version__",
    "dynamics",
    "evaluate",
    "pareto",
    "robust",
    "simulate",
]
