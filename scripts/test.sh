#!/usr/bin/env bash
# Sets up (see setup.sh) and runs the full test suite: format, lints (clippy, as the crates are built), then
# every test against the real MuJoCo simulation: the fast tier (what plain `cargo test --release` runs), the
# slow tier (the tests marked #[ignore = "slow: ..."]: end-to-end runs, regression checks, whole-object
# planning), the doctests, and each benchmark once as a test, the library example, and the Python package's
# tests (pytest). One `cargo test` process, so that the tests share what they cache (the planned objects, the
# one `reproduce all --quick`). Per-test times: cargo-nextest (docs/testing.md).
# Each step's wall time goes to stderr as "test.sh: <seconds> s <step>", and all of them at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
times=()
step() { # step NAME COMMAND...: runs COMMAND and records its wall time under NAME
  local name=$1 start=$SECONDS
  shift
  "$@"
  times+=("$((SECONDS - start)) s $name")
  echo "test.sh: ${times[-1]}" >&2
}
step setup bash scripts/setup.sh --no-build # the packages; the build is cargo test's
step fmt cargo fmt --all -- --check
# Lints while building: every cargo step below compiles this workspace's crates with clippy's driver (cargo
# clippy's own mechanism: RUSTC_WORKSPACE_WRAPPER, the lints in CLIPPY_ARGS), under `-D warnings`, so each
# target (the library, its unit tests, the binary, the suite, the examples, the benchmarks, the Python
# package) is linted as it is compiled, and nothing is type-checked a second time by a separate `cargo clippy
# --all-targets` (1.5-2 min on 2 cores). The driver compiles as rustc does (the crate's results are the same
# to the bit: docs/testing.md). It builds into target/linted, so that a plain `cargo build` (scripts/pi2grasp.sh,
# setup.sh) and this script do not compile the crate again each for the other. Without clippy's driver, a
# separate lint step.
driver=$(rustup which clippy-driver 2>/dev/null || command -v clippy-driver || true)
if [ -n "$driver" ]; then
  export RUSTC_WORKSPACE_WRAPPER="$driver" CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"
  export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target/linted}"
else
  step clippy cargo clippy --release --all-targets --quiet -- -D warnings # release: its build scripts are the tests'
fi
# qhull-sys's build script writes files into its OUT_DIR that it names for rerun-if-changed, so the second
# cargo invocation after a fresh build runs it again and recompiles everything above it (the benchmarks' step
# then rebuilt this crate: 138 s); built twice here, alone, it is settled before the crate is compiled.
step deps bash -c 'cargo build --release --quiet -p qhull && cargo build --release --quiet -p qhull'
# Unit, integration and doctests, both tiers, on three test threads for two cores: the end-to-end tests wait
# about 2 min for the one shared `reproduce all --quick` (a child process that keeps 1.6 cores busy), and a
# third thread runs other tests meanwhile.
step tests cargo test --release -- --include-ignored --test-threads 3
step benches cargo test --release --benches          # each benchmark once (criterion's test mode)
example=$(mktemp -d)                                 # the library from code: plan, learn, evaluate (examples/library.rs)
step example cargo run --release --quiet --example library -- "$example"
rm -rf "$example"
# The Python package (python/: PyO3, built by maturin) in a virtual environment of its own, and its tests,
# which compare it with the CLI built above (docs/python.md).
venv=target/python-venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
step python-build "$venv/bin/python" -m pip install --quiet --disable-pip-version-check ./python pytest matplotlib
step pytest env PI2GRASP_BIN="${CARGO_TARGET_DIR:-$PWD/target}/release/pi2grasp" "$venv/bin/python" -m pytest -q python/tests
printf 'test.sh: %s\n' "${times[@]}" >&2
