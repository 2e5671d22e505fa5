#!/usr/bin/env python3
"""A markdown table from an `e2coop bench` summary.csv: one row per matrix point, one column group
per planner.

usage: table.py SUMMARY.csv METRIC [METRIC...]     (metric names as in metrics.json)
"""
import csv
import sys
from collections import OrderedDict


def main():
    path, metrics = sys.argv[1], sys.argv[2:]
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
                values.append(f"{float(v):.1f}" if v else "-")
            cells.append(" / ".join(values))
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
