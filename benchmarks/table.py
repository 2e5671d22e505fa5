#!/usr/bin/env python3
"""A markdown table from an `e2coop bench` summary.csv: one row per matrix point, one column group
per planner.

usage: table.py SUMMARY.csv [--ratio-to PLANNER] METRIC [METRIC...]   (metric names as in metrics.json)

--ratio-to PLANNER: each planner's value divided by PLANNER's at the same point (e.g.
`--ratio-to E2Coop plan_time_mean_us`: how many times E2Coop's planning time per member and step).
"""
import csv
import sys
from collections import OrderedDict


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    path, metrics, ratio_to = args[0], args[1:], None
    if metrics[0] == "--ratio-to":
        if len(metrics) < 3:
            sys.exit("table.py: --ratio-to needs a planner and at least one metric")
        ratio_to, metrics = metrics[1], metrics[2:]
    with open(path) as f:
        rows = list(csv.DictReader(f))
    fixed = {"point", "planner", "runs"}
    keys = [k for k in rows[0] if k not in fixed and k.rsplit("_", 1)[-1] not in ("mean", "std", "min", "max")]
    planners = list(OrderedDict.fromkeys(r["planner"] for r in rows))
    points = OrderedDict()
    for r in rows:
        points.setdefault(r["point"], {})[r["planner"]] = r
    print("| " + " | ".join(keys + planners) + " |")
    print("|" + "---|" * (len(keys) + len(planners)))
    for point, by_planner in points.items():
        first = next(iter(by_planner.values()))
        cells = [first[k] for k in keys]
        for p in planners:
            r = by_planner.get(p)
            if r is None:
                cells.append("")
                continue
            values = []
            for m in metrics:
                v = r.get(m + "_mean", "")
                if ratio_to is not None:
                    base = by_planner.get(ratio_to, {}).get(m + "_mean", "")
                    values.append(f"{float(v) / float(base):.1f}x" if v and base and float(base) else "-")
                else:
                    values.append(f"{float(v):.1f}" if v else "-")
            cells.append(" / ".join(values))
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
