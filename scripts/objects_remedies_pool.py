"""Pools scripts/objects_remedies.sh's remedies.csv per object and arm: mean pick-up over seeds of the
initial and the final policy, the paired trials that only one of them picks up, summed over seeds, and the
exact two-sided McNemar p on those (a binomial test of only_final against only_initial + only_final at 1/2);
then, per arm, the mean final pick-up over the objects and the objects significantly below their start
(p < 0.05, final below initial). Usage: python3 scripts/objects_remedies_pool.py REMEDIES_CSV > pooled.csv"""
import csv
import sys
from collections import defaultdict
from math import comb


def mcnemar(b, c):
    n, k = b + c, min(b, c)
    return 1.0 if n == 0 else min(1.0, 2 * sum(comb(n, i) for i in range(k + 1)) / 2**n)


groups = defaultdict(list)
for r in csv.DictReader(open(sys.argv[1])):
    groups[(r["arm"], r["object"])].append(r)
w = csv.writer(sys.stdout)
w.writerow(["arm", "object", "seeds", "pickup_initial", "pickup_final", "only_initial", "only_final",
            "mcnemar_p", "below_start"])
for (arm, obj), rows in sorted(groups.items()):
    n = len(rows)
    ini = sum(float(r["pickup_initial"]) for r in rows) / n
    fin = sum(float(r["pickup_final"]) for r in rows) / n
    b = sum(int(r["only_initial"]) for r in rows)
    c = sum(int(r["only_final"]) for r in rows)
    p = mcnemar(b, c)
    w.writerow([arm, obj, n, f"{ini:.3f}", f"{fin:.3f}", b, c, f"{p:.4f}", str(p < 0.05 and fin < ini).lower()])
