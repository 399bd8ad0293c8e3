"""The Python package against the real library and the real CLI: a short session, its resume, an
evaluation equal to `pi2grasp eval` trial by trial, the planner, a filmstrip, bad input as exceptions, and
the interpreter released while the simulation runs.

The CLI is `$PI2GRASP_BIN`, else `target/release/pi2grasp` of this repository (scripts/test.sh builds it).
"""

import csv
import math
import os
import pathlib
import subprocess
import threading
import time

import numpy as np
import pytest

import pi2grasp

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli():
    path = pathlib.Path(os.environ.get("PI2GRASP_BIN", ROOT / "target" / "release" / "pi2grasp"))
    assert path.is_file(), f"the pi2grasp binary {path} is missing: cargo build --release (or set PI2GRASP_BIN)"
    return str(path)


SHORT = dict(updates=2, rollouts=4, eval_positions=4, seed=3)


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    """A short session on the paper's cylinder: two updates of four roll-outs."""
    out = tmp_path_factory.mktemp("session") / "s"
    rows = []
    summary = pi2grasp.Session(pi2grasp.LearnConfig(**SHORT), threads=2).run(out, observer=rows.append)
    return summary, rows


def test_session_writes_the_learn_files_and_calls_the_observer(session):
    summary, rows = session
    assert [r["update"] for r in rows] == [0, 1, 2]
    assert summary.stop == "max_updates"
    with open(summary.dir / "learning_curve.csv", newline="") as f:
        curve = list(csv.DictReader(f))
    assert [int(r["update"]) for r in curve] == [0, 1, 2]
    assert [float(r["success_rate"]) for r in curve] == [r["success_rate"] for r in summary.curve]
    assert [r["rollouts"] for r in rows] == [0, 4, 8]
    for name in ["config.resolved.toml", "policy_initial.json", "policy_final.json", "checkpoint.json"]:
        assert (summary.dir / name).is_file(), name
    assert summary.policy("final").object == "cylinder"


def test_session_is_the_same_on_one_thread_and_resumes_to_the_bit(session, tmp_path):
    summary, _ = session
    expected = (summary.dir / "policy_final.json").read_bytes()
    one = pi2grasp.Session(pi2grasp.LearnConfig(**SHORT), threads=1).run(tmp_path / "one")
    assert (one.dir / "policy_final.json").read_bytes() == expected

    def stop_after_first(row):
        if row["update"] == 1:
            raise KeyboardInterrupt("stop here")

    out = tmp_path / "stopped"
    with pytest.raises(KeyboardInterrupt):
        pi2grasp.Session(pi2grasp.LearnConfig(**SHORT), threads=2).run(out, observer=stop_after_first)
    assert not (out / "policy_final.json").exists() or (out / "policy_final.json").read_bytes() != expected
    resumed = pi2grasp.resume(out, threads=2)
    assert resumed.stop == "max_updates"
    assert (out / "policy_final.json").read_bytes() == expected


def read_eval(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def same_trials(evaluation, rows):
    assert len(evaluation) == len(rows)
    for i, r in enumerate(rows):
        assert evaluation.positions[i, 0] == float(r["object_x"]), i
        assert evaluation.positions[i, 1] == float(r["object_y"]), i
        assert bool(evaluation.success[i]) == (r["success"] == "true"), i
        assert bool(evaluation.pickup[i]) == (r["lift"] == "true"), i
        error = float(r["relative_error_mm"]) if r["relative_error_mm"] not in ("", "NaN") else math.nan
        assert evaluation.error_mm[i] == error or (math.isnan(error) and math.isnan(evaluation.error_mm[i])), i
        assert evaluation.faults[i] == r["fault"], i
        assert evaluation.yaw_deg[i] == float(r["object_yaw_deg"]), i


def test_evaluate_equals_the_cli_eval_trial_by_trial(session, tmp_path):
    summary, _ = session
    policy_path = summary.dir / "policy_final.json"
    subprocess.run(
        [cli(), "eval", "--policy", str(policy_path), "--trials", "12", "--seed", "5", "--out", str(tmp_path / "a")],
        check=True,
        capture_output=True,
    )
    policy = pi2grasp.Policy.load(policy_path)
    evaluation = policy.evaluate(trials=12, seed=5, threads=2)
    same_trials(evaluation, read_eval(tmp_path / "a" / "eval.csv"))
    assert evaluation.positions.shape == (12, 2) and evaluation.success.dtype == np.bool_
    # Another distribution, given as the session's configuration (eval --uncertainty FILE).
    subprocess.run(
        [cli(), "eval", "--policy", str(policy_path), "--trials", "6", "--seed", "2",
         "--uncertainty", str(summary.dir / "config.resolved.toml"), "--out", str(tmp_path / "b")],
        check=True,
        capture_output=True,
    )
    config = pi2grasp.LearnConfig.from_toml(summary.dir / "config.resolved.toml")
    same_trials(policy.evaluate(6, 2, uncertainty=config, threads=1), read_eval(tmp_path / "b" / "eval.csv"))
    # The same draws whatever the thread count; another seed, other draws.
    one = policy.evaluate(trials=12, seed=5, threads=1)
    assert np.array_equal(one.positions, evaluation.positions)
    assert np.array_equal(one.error_mm, evaluation.error_mm)
    assert not np.array_equal(policy.evaluate(trials=12, seed=6).positions, evaluation.positions)


def test_evaluate_takes_an_uncertainty_table(session):
    summary, _ = session
    square = {"kind": "uniform", "alpha_deg": 0.0, "half_major_cm": 2.0, "half_minor_cm": 1.0}
    evaluation = summary.policy("initial").evaluate(trials=8, seed=4, uncertainty=square, threads=2)
    assert np.all(np.abs(evaluation.offsets[:, 0]) <= 0.02) and np.all(np.abs(evaluation.offsets[:, 1]) <= 0.01)
    assert np.ptp(evaluation.offsets[:, 0]) > 0.005  # drawn, not all at the nominal place
    assert 0.0 <= evaluation.pickup_rate <= 1.0 and evaluation.success_rate == evaluation.success.mean()


def test_plan_returns_ranked_grasps_a_session_can_learn_from(tmp_path):
    grasps = pi2grasp.plan("cylinder", validate=False, top=3)
    assert 1 <= len(grasps) <= 3
    assert [g.rank for g in grasps] == list(range(1, len(grasps) + 1))
    eps = [g.epsilon for g in grasps]
    assert eps == sorted(eps, reverse=True) and eps[0] > 0
    assert grasps[0].robustness is None  # not validated
    assert set(grasps[0].approach) >= {"azimuth_deg", "elevation_deg", "roll_deg", "spread", "backoff"}
    path = tmp_path / "grasps.json"
    pi2grasp.save_grasps(path, grasps)
    config = pi2grasp.LearnConfig(grasp=path, grasp_rank=2 if len(grasps) > 1 else 1)
    assert config.object == "cylinder"


def test_render_draws_a_filmstrip(session, tmp_path):
    summary, _ = session
    rows = summary.policy("final").render(tmp_path / "film.png", trials=2, seed=1, frames=2, width=160, height=120)
    assert len(rows) == 2 and {"dx", "dy", "success", "pickup", "error_mm", "fault"} <= set(rows[0])
    assert (tmp_path / "film.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(pi2grasp.ConfigError, match="camera nope: .*has no such camera"):
        summary.policy("final").render(tmp_path / "x.png", camera="nope")


def test_bad_input_raises_a_clear_exception(session, tmp_path):
    summary, _ = session
    with pytest.raises(pi2grasp.ConfigError, match="unknown field `updatez`"):
        pi2grasp.LearnConfig(updatez=3)
    with pytest.raises(pi2grasp.ConfigError, match="expected usize"):
        pi2grasp.LearnConfig(updates=-1)
    with pytest.raises(pi2grasp.ConfigError, match="rollouts"):
        pi2grasp.LearnConfig(rollouts=1)
    with pytest.raises(pi2grasp.ConfigError, match="unknown object 'glass'"):
        pi2grasp.LearnConfig(object="glass")
    with pytest.raises(pi2grasp.Error, match="no-such.json"):
        pi2grasp.Policy.load(tmp_path / "no-such.json")
    with pytest.raises(pi2grasp.ConfigError, match="trials = 0"):
        summary.policy("final").evaluate(trials=0)
    with pytest.raises(pi2grasp.ConfigError, match="uncertainty"):
        summary.policy("final").evaluate(uncertainty={"kind": "gaussian", "alpha_deg": 0}, trials=2)
    with pytest.raises(pi2grasp.ConfigError, match="rank_by"):
        pi2grasp.plan("cylinder", rank_by="best")
    with pytest.raises(pi2grasp.Error, match="holds no session"):
        (tmp_path / "empty").mkdir()
        pi2grasp.resume(tmp_path / "empty")
    with pytest.raises(pi2grasp.Error, match="already holds"):
        pi2grasp.Session(pi2grasp.LearnConfig(**SHORT)).run(summary.dir)
    assert issubclass(pi2grasp.ConfigError, pi2grasp.Error)


def test_the_interpreter_runs_while_the_simulation_does(session):
    summary, _ = session
    policy = summary.policy("final")
    worker = threading.Thread(target=policy.evaluate, kwargs=dict(trials=24, seed=1, threads=1))
    ticks = 0
    worker.start()
    while worker.is_alive():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    # Held through the roll-outs, the interpreter would wake this loop about once; released, every
    # millisecond or so of the seconds they take.
    assert ticks >= 20, ticks


def test_the_example_of_docs_python_md_runs(tmp_path, monkeypatch):
    text = (ROOT / "docs" / "python.md").read_text()
    example = text.split("## Learn, evaluate, plot", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(tmp_path)
    exec(compile(example, "docs/python.md", "exec"), {})
    assert (tmp_path / "learn-py" / "learning_curve.csv").is_file()
    assert (tmp_path / "learn-py" / "filmstrip.png").is_file()
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert (tmp_path / "learn-py" / "fresh.csv").is_file()
    else:
        assert (tmp_path / "learn-py" / "curve.png").is_file()
