"""Roll-outs per second through Python (`Policy.evaluate`) against the CLI (`pi2grasp eval`), side by
side: the two in turn, pair by pair, on one worker thread each, the same policy, trials and seeds. A
benchmark, not a test: it prints and writes what it measured, and judges nothing.

    python scripts/python_bench.py [--policy FILE] [--trials N] [--pairs N] [--out CSV]

Each figure is whole roll-outs (reach, close, lift) divided by the wall time of the call: for Python the
`evaluate` call in this process (the scene compiled, the trials run, the arrays made), for the CLI the whole
process (start, scene, trials, eval.csv written). The ratio Python/CLI is taken pair by pair, so that a
drift of the shared machine's speed cancels; the median of the pairs is the figure to quote.
"""

import argparse
import csv
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

import pi2grasp

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default=str(ROOT / "results/fig3/sessions/alpha_45_seed_1/policy_final.json"))
    ap.add_argument("--trials", type=int, default=40)
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--bin", default=os.environ.get("PI2GRASP_BIN", str(ROOT / "target/release/pi2grasp")))
    ap.add_argument("--out", help="CSV of every pair (pair, seed, python_rollouts_per_s, cli_rollouts_per_s, python_over_cli)")
    a = ap.parse_args()
    policy = pi2grasp.Policy.load(a.policy)
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        # One warm-up of each (caches, the page cache of the binary), not counted.
        policy.evaluate(trials=2, seed=0, threads=1)
        subprocess.run([a.bin, "eval", "--policy", a.policy, "--trials", "2", "--seed", "0", "--out", tmp, "--force"],
                       check=True, capture_output=True, env=env)
        for pair in range(a.pairs):
            seed = pair + 1
            t0 = time.perf_counter()
            py_eval = policy.evaluate(trials=a.trials, seed=seed, threads=1)
            t_py = time.perf_counter() - t0
            t0 = time.perf_counter()
            subprocess.run([a.bin, "eval", "--policy", a.policy, "--trials", str(a.trials), "--seed", str(seed),
                            "--out", tmp, "--force"], check=True, capture_output=True, env=env)
            t_cli = time.perf_counter() - t0
            with open(os.path.join(tmp, "eval.csv"), newline="") as f:
                cli_success = [r["success"] == "true" for r in csv.DictReader(f)]
            assert cli_success == [bool(s) for s in py_eval.success], "the two evaluations differ"
            rows.append(dict(pair=pair, seed=seed, python_rollouts_per_s=a.trials / t_py,
                             cli_rollouts_per_s=a.trials / t_cli, python_over_cli=t_cli / t_py))
    print(f"{a.trials} roll-outs per call, one thread, {a.pairs} pairs, policy {a.policy}")
    for key in ["python_rollouts_per_s", "cli_rollouts_per_s", "python_over_cli"]:
        xs = [r[key] for r in rows]
        print(f"{key:>22}: median {statistics.median(xs):.2f}  (min {min(xs):.2f}, max {max(xs):.2f})")
    if a.out:
        with open(a.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
