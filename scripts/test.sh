#!/usr/bin/env bash
# Sets up (see setup.sh) and runs the whole test suite: format, lints, and every test against the real
# MuJoCo simulation.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo fmt --all -- --check
cargo clippy --all-targets --quiet -- -D warnings
cargo test --release --all-targets
