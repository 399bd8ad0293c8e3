#!/usr/bin/env bash
# Installs what pi2grasp needs on Debian 12 when it is missing, then builds the release binary (not with
# --no-build: scripts/test.sh lets `cargo test --release` build it, with the features its dev-dependencies
# add, instead of building every dependency twice).
# Debian packages: libmujoco-dev (MuJoCo 2.2.2, linked by build.rs), libclang1-14 and libclang-common-14-dev
# (the qhull crate's build), libosmesa6-dev (Mesa's off-screen OpenGL, linked for `pi2grasp render`),
# libmujoco-samples (mujoco-simulate, mujoco-testspeed; optional); python3-venv where python3 has no venv.
set -euo pipefail
cd "$(dirname "$0")/.."
need=()
for pkg in libmujoco-dev libosmesa6-dev libclang1-14 libclang-common-14-dev libmujoco-samples; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
done
# Python's venv, for the Python package (docs/python.md): Debian's own python3 has it in python3-venv.
if ! command -v python3 >/dev/null || ! python3 -c "import ensurepip, venv" 2>/dev/null; then
  need+=(python3 python3-venv)
fi
if [ ${#need[@]} -gt 0 ]; then
  echo "pi2grasp setup: installing ${need[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
fi
command -v cargo >/dev/null || { echo "pi2grasp setup: cargo not found; install Rust (rustup) first" >&2; exit 1; }
[ "${1:-}" = "--no-build" ] || cargo build --release --quiet
