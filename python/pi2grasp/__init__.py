"""pi2grasp from Python: a simulated Barrett WAM with a BarrettHand learns, with PI², reach-and-grasp
motions that succeed although the object's position is uncertain (Stulp, Theodorou, Buchli, Schaal,
*Learning to grasp under uncertainty*, ICRA 2011).

The classes and functions are those of the Rust library (the extension module ``pi2grasp._pi2grasp``):
``LearnConfig`` and ``Session`` (a learning session into a folder, the files ``pi2grasp learn`` writes),
``resume``, ``Policy`` (``Policy.load(path).evaluate(...)`` returns an ``Evaluation`` of numpy arrays, the
trials ``pi2grasp eval`` gives for the same seed), ``plan`` (the grasp planner, ``Grasp``), ``save_grasps``,
and the exceptions ``Error`` and ``ConfigError``. Simulation runs with the interpreter released.
See docs/python.md.
"""

from ._pi2grasp import (
    ConfigError,
    Error,
    Evaluation,
    Grasp,
    LearnConfig,
    Policy,
    Session,
    SessionSummary,
    __version__,
    plan,
    resume,
    save_grasps,
)

__all__ = [
    "ConfigError",
    "Error",
    "Evaluation",
    "Grasp",
    "LearnConfig",
    "Policy",
    "Session",
    "SessionSummary",
    "__version__",
    "plan",
    "resume",
    "save_grasps",
]
