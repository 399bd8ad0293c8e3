#!/bin/bash
# Why the banana (models/objects/banana.xml, three capsules 3.6 cm tall lying on the table) gets no grasp
# (issue 36): every approach from 60°, 75° and above of the planner's side pass (azimuths -20, 0, 20; from
# above 0 only; rolls every 45°; spreads 0, π/4, π/2) swept over standoffs 0-14 cm every 5 mm by
# `examples/standoff_scan.rs` (the hand closed kinematically, fingers stopping at the table; force closure;
# IK for the grasp pose, the reach's start and the lift's top), with the banana at the benchmark's place
# and moved NEARER cm towards the robot (its geoms shifted in the fragment, as docs/objects.md says).
# Writes OUT/summary.csv (scripts/banana_reach_summary.py, from the whole scan) and OUT/pinches.csv (the
# scan's rows whose contacts are in force closure; the whole scan, one row per place, approach and standoff,
# is kept in OUT/scan.csv.gz), and OUT/plan_<N>cm_nearer/ (`pi2grasp plan` on the banana at each place
# of PLAN_NEARER, default "0 15": plan.log, and simulated.csv, the rows of its rejections.csv for the
# candidates that reached the simulation and failed there).
# Usage: bash scripts/banana_reach.sh OUT   (NEARER="0 5 10 15 20" by default; about 2 min on 2 cores)
set -euo pipefail
out=${1:?usage: banana_reach.sh OUT}
nearer=${NEARER:-0 5 10 15 20}
mkdir -p "$out"
# The rows of CSV file $1 whose column $2 starts with one of the prefixes $3…, header kept, on stdout.
keep_rows() {
  python3 - "$@" <<'PY'
import csv, sys
path, column, prefixes = sys.argv[1], sys.argv[2], tuple(sys.argv[3:])
rows = csv.reader(open(path))
out = csv.writer(sys.stdout, lineterminator="\n")
header = next(rows)
out.writerow(header)
i = header.index(column)
out.writerows(r for r in rows if r[i].startswith(prefixes))
PY
}
cargo build --release --quiet --example standoff_scan
scan=target/release/examples/standoff_scan
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
first=1
for n in $nearer; do
  obj=$tmp/banana_${n}.xml
  python3 - models/objects/banana.xml "$n" "$obj" <<'PY'
import re, sys
src, nearer, dst = sys.argv[1], float(sys.argv[2]) / 100.0, sys.argv[3]
s = open(src).read()
def shift(m):
    v = [float(x) for x in m.group(1).split()]
    v[0] -= nearer
    v[3] -= nearer
    return 'fromto="%s"' % " ".join(repr(round(x, 6)) for x in v)
s = re.sub(r'fromto="([^"]*)"', shift, s)
s = re.sub(r'<site name="object_centre" pos="([^ ]*) ',
           lambda m: '<site name="object_centre" pos="%r ' % round(float(m.group(1)) - nearer, 6), s)
open(dst, "w").write(s)
PY
  for el in 60 75 90; do
    azs="-20 0 20"; [ "$el" = 90 ] && azs=0
    for az in $azs; do for roll in 0 45 90 135 180 225 270 315; do for sp in 0 0.7854 1.5708; do
      "$scan" "$obj" "$el" "$az" "$roll" "$sp" > "$tmp/rows.csv"
      if [ $first = 1 ]; then
        echo "nearer_cm,elevation_deg,azimuth_deg,roll_deg,spread,$(head -1 "$tmp/rows.csv")" > "$out/scan.csv"
        first=0
      fi
      tail -n +2 "$tmp/rows.csv" | sed "s/^/$n,$el,$az,$roll,$sp,/" >> "$out/scan.csv"
    done; done; done
  done
done
python3 scripts/banana_reach_summary.py "$out/scan.csv" > "$out/summary.csv"
keep_rows "$out/scan.csv" force_closure true > "$out/pinches.csv"
gzip -n -f "$out/scan.csv"
cargo build --release --quiet
for n in ${PLAN_NEARER:-0 15}; do
  d=$out/plan_${n}cm_nearer
  target/release/pi2grasp plan --object "$tmp/banana_${n}.xml" --out "$d" > "$d.log" 2>&1 || true
  mv "$d.log" "$d/plan.log"
  keep_rows "$d/rejections.csv" reason "nominal roll-out" "unstable in the hand" "knife-edge" > "$d/simulated.csv"
  rm "$d/rejections.csv"
done
cat "$out/summary.csv"
