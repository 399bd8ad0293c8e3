#!/bin/bash
# Remedies against learning that goes backwards on the objects grasped from above (issue 36), side by side
# on the committed benchmark's sessions: for each of the cone frustum and the lying can, seeds 1-3, the same
# configuration with half the exploration noise (`[noise]` x 0.5) and with twice the roll-outs per update
# (K = 40), each checked on 100 fresh positions (`learn --fresh 100`, its own stream, paired McNemar); the
# default arm's check on the same stream is a resume of a copy of the benchmark's session.
# Usage: bash scripts/objects_remedies.sh OUT   (about 40 min on 2 cores, the default arm re-learned where checkpoints are not kept; writes OUT/<object>_s<seed>_<arm>/)
set -euo pipefail
out=${1:?usage: objects_remedies.sh OUT}
P=${P:-target/release/pi2grasp}
mkdir -p "$out"
for o in cone-frustum lying-can; do for s in 1 2 3; do
  src=results/objects/sessions/${o}_seed_$s
  python3 - "$src/config.resolved.toml" "$out/${o}_s${s}_half.toml" <<'PY'
import re, sys
t = open(sys.argv[1]).read()
i = t.index('[noise]'); j = t.index('\n[', i + 1)
half = lambda m: f"{m.group(1)} = {float(m.group(2)) / 2!r}"
sec = re.sub(r'^(position|orientation|hand|goal) = ([0-9.e-]+)$', half, t[i:j], flags=re.M)
open(sys.argv[2], 'w').write(t[:i] + sec + t[j:])
PY
  sed 's/^rollouts = 20$/rollouts = 40/' "$src/config.resolved.toml" > "$out/${o}_s${s}_k40.toml"
  for arm in half k40; do
    "$P" learn --config "$out/${o}_s${s}_$arm.toml" --out "$out/${o}_s${s}_$arm" --fresh 100 \
      > "$out/${o}_s${s}_$arm.log" 2>&1
  done
  rm -rf "$out/${o}_s${s}_default" && cp -a "$src" "$out/${o}_s${s}_default"
  "$P" learn --resume "$out/${o}_s${s}_default" > "$out/${o}_s${s}_default.log" 2>&1
done; done
grep -H "fresh positions" "$out"/*.log
