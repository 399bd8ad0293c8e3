#!/usr/bin/env bash
# Sets up (see setup.sh) and runs the pi2grasp binary with the given arguments (default: the main job).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bash "$here/scripts/setup.sh"
if [ $# -eq 0 ]; then set -- learn; fi
exec "$here/target/release/pi2grasp" "$@"
