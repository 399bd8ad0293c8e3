#!/usr/bin/env bash
# Sets up (see setup.sh) and runs the full test suite: format, lints, then every test against the real
# MuJoCo simulation: the fast tier (what plain `cargo test --release` runs), the slow tier (the tests marked
# #[ignore = "slow: ..."]: end-to-end runs, regression checks, whole-object planning), the doctests, and each
# benchmark once as a test. One `cargo test` process, so that the tests share what they cache (the planned
# objects, the one `reproduce all --quick`). Per-test times: cargo-nextest (docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --no-build # the packages; the build is cargo test's
cargo fmt --all -- --check
cargo clippy --release --all-targets --quiet -- -D warnings # release: its build scripts (and their outputs) are the tests'
cargo test --release -- --include-ignored # unit, integration and doctests, both tiers
cargo test --release --benches            # each benchmark once (criterion's test mode)
example=$(mktemp -d)                      # the library from code: plan, learn, evaluate (examples/library.rs)
cargo run --release --quiet --example library -- "$example"
rm -rf "$example"
