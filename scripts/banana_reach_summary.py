"""Summarises scripts/banana_reach.sh's scan.csv: per place (cm nearer than the benchmark's), how many
(approach, standoff) poses close in force closure with every finger touching the object, how low their
finger contacts lie (mm above the table), and how many of them the WAM reaches at the grasp pose, at the
grasp and the reach's start, at the grasp and the lift's top, and at all three. CSV on stdout."""
import csv
import sys
from collections import defaultdict

rows = list(csv.DictReader(open(sys.argv[1])))
by_place = defaultdict(list)
for r in rows:
    if r["force_closure"] == "true":
        by_place[int(r["nearer_cm"])].append(r)
places = sorted({int(r["nearer_cm"]) for r in rows})
out = csv.writer(sys.stdout, lineterminator="\n")
out.writerow(["nearer_cm", "poses", "force_closure", "lowest_contact_mm_median", "standoff_cm_min", "standoff_cm_max", "reach_grasp",
              "reach_grasp_start", "reach_grasp_lift", "reach_all", "reach_all_approaches"])
for p in places:
    fc = by_place[p]
    total = sum(1 for r in rows if int(r["nearer_cm"]) == p)
    lows = sorted(float(r["lowest_contact_mm"]) for r in fc)
    median = lows[len(lows) // 2] if lows else float("nan")
    g = [r for r in fc if r["reach_grasp"] == "yes"]
    gs = [r for r in g if r["reach_start"] == "yes"]
    gl = [r for r in g if r["reach_lift"] == "yes"]
    a = [r for r in gs if r["reach_lift"] == "yes"]
    approaches = sorted({"%s/%s/%s/%s@%scm" % (r["azimuth_deg"], r["elevation_deg"], r["roll_deg"], r["spread"],
                                               r["standoff_cm"]) for r in a})
    standoffs = [float(r["standoff_cm"]) for r in fc]
    out.writerow([p, total, len(fc), "%.1f" % median, min(standoffs), max(standoffs), len(g), len(gs), len(gl), len(a), " ".join(approaches)])
