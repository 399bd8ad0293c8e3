#!/bin/bash
# Remedies against learning that goes backwards on the objects that fall short of 0.85 (issue 36), side by
# side on the committed benchmark's sessions: for each object and seeds 1-3, the session's configuration with
# one change, learned again and checked on 100 fresh positions (`learn --fresh 100`, the session's own
# stream, the same positions for every arm of a session; paired McNemar per session). Every arm starts from
# the session's configuration without a success rule; `none` learns it as it is (the benchmark before issue
# 36's success rule), half (`[noise]` x 0.5), k40 (K = 40), and the success rule on exploration
# (`[optimizer.success_rule]`, src/optim/config.rs) with target / lower bound 0.5 / 0.25 (sr), 0.5 / 0.5
# (srlb5) and 0.3 / 0.25 (srt3). Writes OUT/<object>_s<seed>_<arm>/ and OUT/remedies.csv (one row per
# session and arm, read from the logs).
# Usage: bash scripts/objects_remedies.sh OUT [ARM...]   (default arms: none sr srlb5 srt3; about 1 min per
# session on 2 cores; OBJECTS="cone-frustum lying-can thin-bottle" and SEEDS="1 2 3" by default; the
# replication in results/records/objects-success-rule/ ran SEEDS="4 5 6" with the arms none and sr)
set -euo pipefail
out=${1:?usage: objects_remedies.sh OUT [ARM...]}
shift
arms=${*:-none sr srlb5 srt3}
objects=${OBJECTS:-cone-frustum lying-can thin-bottle}
seeds=${SEEDS:-1 2 3}
P=${P:-target/release/pi2grasp}
mkdir -p "$out"
rule() { printf '\n[optimizer.success_rule]\ntarget = %s\ndamping = 1.0\nlower_bound = %s\nsuccess_cost = 0.5\n' "$1" "$2"; }
for arm in $arms; do for o in $objects; do for s in $seeds; do
  # A seed beyond the committed ones (1-3) takes seed 1's configuration with its own seed.
  src=results/objects/sessions/${o}_seed_$s
  [ -d "$src" ] || src=results/objects/sessions/${o}_seed_1
  d=$out/${o}_s${s}_$arm
  # The session's configuration without any success rule: the arms add theirs.
  base=$(python3 - "$src/config.resolved.toml" "$s" <<'PY'
import re, sys
t = open(sys.argv[1]).read()
t = re.sub(r"^seed = \d+$", f"seed = {sys.argv[2]}", t, flags=re.M)
print(re.sub(r"\n\[optimizer\.success_rule\]\n(?:[^\[\n][^\n]*\n?)*", "\n", t), end="")
PY
)
  case $arm in
    none) printf '%s\n' "$base" > "$d.toml" ;;
    half) printf '%s\n' "$base" | python3 -c '
import re, sys
t = sys.stdin.read()
i = t.index("[noise]"); j = t.index("\n[", i + 1)
half = lambda m: f"{m.group(1)} = {float(m.group(2)) / 2!r}"
sec = re.sub(r"^(position|orientation|hand|goal) = ([0-9.e-]+)$", half, t[i:j], flags=re.M)
print(t[:i] + sec + t[j:], end="")' > "$d.toml" ;;
    k40) printf '%s\n' "$base" | sed 's/^rollouts = 20$/rollouts = 40/' > "$d.toml" ;;
    sr) { printf '%s\n' "$base"; rule 0.5 0.25; } > "$d.toml" ;;
    srlb5) { printf '%s\n' "$base"; rule 0.5 0.5; } > "$d.toml" ;;
    srt3) { printf '%s\n' "$base"; rule 0.3 0.25; } > "$d.toml" ;;
    *) echo "unknown arm $arm" >&2; exit 2 ;;
  esac
  rm -rf "$d"
  "$P" learn --config "$d.toml" --out "$d" --fresh 100 > "$d.log" 2>&1
done; done; done
python3 - "$out" <<'PY'
import csv, glob, re, sys
out = sys.argv[1]
rows = []
for f in sorted(glob.glob(f"{out}/*_s[0-9]_*.log")):
    o, s, arm = re.match(r".*/(.+)_s(\d)_(\w+)\.log$", f).groups()
    m = re.search(r"pick-up ([\d.]+) -> ([\d.]+), 3 mm ([\d.]+) -> ([\d.]+).*?(\d+) only initial / (\d+) only final, McNemar p ([\d.]+)", open(f).read())
    if m:
        rows.append([o, arm, s, *m.groups()])
with open(f"{out}/remedies.csv", "w", newline="") as fh:
    w = csv.writer(fh)
    w.writerow(["object", "arm", "seed", "pickup_initial", "pickup_final", "planned_initial", "planned_final",
                "only_initial", "only_final", "mcnemar_p"])
    w.writerows(rows)
print(f"{len(rows)} sessions -> {out}/remedies.csv")
PY
python3 scripts/objects_remedies_pool.py "$out/remedies.csv" > "$out/pooled.csv"
