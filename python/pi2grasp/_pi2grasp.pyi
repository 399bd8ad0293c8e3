"""Type stubs of the extension module (python/src/*.rs); the docstrings are the Rust side's."""

import os
from typing import Any, Callable, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike]
Uncertainty = Union[dict, "LearnConfig"]

class Error(Exception):
    """Anything pi2grasp refuses or that fails (the message is the library's)."""

class ConfigError(Error):
    """A setting refused: an unknown key, a value out of range, a file that is not a configuration."""

class LearnConfig:
    """A learning session's settings (a `pi2grasp learn` configuration), checked when made.

    Keywords are the keys of a configuration file (`config.resolved.toml`): `object`, `grasp`,
    `grasp_rank`, `alpha_deg`, `sigma_major_cm`, `sigma_minor_cm`, `updates`, `rollouts`, `eval_positions`,
    `seed`, `success` ("planned" | "pickup"), `select_draws`, `failure_grade`, `timing`, `dmp`, `noise`,
    `optimizer`, `uncertainty`, ... (nested tables as dicts). On an object other than the paper's cylinder
    the session gets `pi2grasp learn`'s defaults for it (pick-up, `select_draws = 100`, the success rule)
    unless the keywords set them. Every setting reads as an attribute (`config.updates`).
    """

    def __init__(self, **settings: Any) -> None: ...
    @staticmethod
    def from_toml(path: PathLike) -> "LearnConfig":
        """A configuration file, as `pi2grasp learn --config` reads it (no object defaults)."""
    @staticmethod
    def from_toml_string(text: str) -> "LearnConfig": ...
    def replace(self, **settings: Any) -> "LearnConfig":
        """The configuration with some keys changed (None: back to the default), checked again."""
    def to_toml(self) -> str:
        """The configuration as `config.resolved.toml` holds it."""
    def to_dict(self) -> dict: ...
    def __getattr__(self, name: str) -> Any: ...

class SessionSummary:
    """What a finished (or stopped) session left."""

    dir: os.PathLike
    curve: list
    """The learning curve: one dict per row of learning_curve.csv (update 0 = before learning)."""
    stop: str
    """"max_updates", "target" or "stopped"."""
    selected: Optional[str]
    """Which end policy_selected.json holds ("final", "initial"), or None without a selection."""
    def policy(self, which: str = "final") -> "Policy":
        """A policy of the session: "final", "initial" or "selected"."""

class Session:
    """A learning session of a configuration on `threads` worker threads (default: one per core)."""

    config: LearnConfig
    def __init__(self, config: LearnConfig, *, threads: Optional[int] = None) -> None: ...
    def run(
        self,
        out: PathLike,
        *,
        observer: Optional[Callable[[dict], Any]] = None,
        force: bool = False,
    ) -> SessionSummary:
        """Runs the session into the folder `out` (the files `pi2grasp learn` writes), calling
        `observer(row)` after every update. An exception of the observer, or Ctrl-C, stops the session
        after that update and is re-raised; `resume(out)` continues it."""

def resume(
    out: PathLike,
    *,
    observer: Optional[Callable[[dict], Any]] = None,
    threads: Optional[int] = None,
) -> SessionSummary:
    """Continues the session in `out` from its last checkpoint, to the bit (`pi2grasp learn --resume`)."""

class Evaluation:
    """The trials of an evaluation in draw order, one entry per trial."""

    positions: npt.NDArray[np.float64]
    """Object positions on the table, m (world x, y; eval.csv's object_x, object_y), shape (n, 2)."""
    offsets: npt.NDArray[np.float64]
    """The drawn offsets from the nominal position, m, shape (n, 2)."""
    yaw_deg: npt.NDArray[np.float64]
    success: npt.NDArray[np.bool_]
    """The paper's 3 mm criterion."""
    pickup: npt.NDArray[np.bool_]
    """Lifted and held (eval.csv's lift)."""
    error_mm: npt.NDArray[np.float64]
    """Distance from the planned place in the palm after closing, mm (NaN where the roll-out faulted)."""
    faults: list
    success_rate: float
    pickup_rate: float
    def __len__(self) -> int: ...

class Policy:
    """A grasping policy (a session's policy_*.json)."""

    path: Optional[os.PathLike]
    object: str
    grasp: dict
    @staticmethod
    def load(path: PathLike) -> "Policy": ...
    def to_json(self) -> str: ...
    def evaluate(
        self,
        trials: int = 100,
        seed: int = 1,
        *,
        uncertainty: Optional[Uncertainty] = None,
        alpha_deg: Optional[float] = None,
        sigma_major_cm: Optional[float] = None,
        sigma_minor_cm: Optional[float] = None,
        model: Optional[PathLike] = None,
        threads: Optional[int] = None,
    ) -> Evaluation:
        """Rolls the policy out at `trials` positions drawn with `seed` (default: the paper's Gaussian,
        45°, 5 × 0.5 cm); the same seed gives `pi2grasp eval`'s trials, one for one."""
    def render(
        self,
        png: PathLike,
        *,
        offsets: Optional[Sequence[Tuple[float, float]]] = None,
        trials: Optional[int] = None,
        seed: int = 1,
        uncertainty: Optional[Uncertainty] = None,
        camera: str = "grasp_closeup",
        frames: int = 4,
        width: int = 480,
        height: int = 360,
        title: Optional[str] = None,
    ) -> list:
        """Draws a filmstrip (one row per object position, `frames` keyframes each) into `png`; returns
        one dict per row (dx, dy, success, pickup, error_mm, fault)."""

class Grasp:
    """A planned grasp: its definition and how the planner judged it."""

    rank: int
    object: str
    epsilon: float
    volume: float
    contacts: int
    robustness: Optional[float]
    capture_rate: Optional[float]
    capture_trials: Optional[int]
    validation_lift: Optional[bool]
    approach: dict
    definition: dict
    def save(self, path: PathLike) -> None:
        """Writes the grasp definition (JSON) for `LearnConfig(grasp=path)`."""

def plan(
    object: str,
    *,
    top: int = 5,
    rank_by: str = "epsilon",
    validate: bool = True,
    require_lift: bool = False,
    min_robustness: Optional[float] = None,
    fine: bool = False,
    capture_trials: Optional[int] = None,
    uncertainty: Optional[dict] = None,
    threads: Optional[int] = None,
) -> list:
    """Plans grasps for `object` (a shipped object's name or an object MJCF file) as `pi2grasp plan`
    does: a list of `Grasp`, best first."""

def save_grasps(path: PathLike, grasps: Sequence[Grasp]) -> None:
    """Writes `grasps` as the planner's ranked list, for `LearnConfig(grasp=path, grasp_rank=k)`."""
