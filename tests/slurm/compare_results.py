#!/usr/bin/python3
"""Compares two bench or campaign output directories on everything but the wall-clock figures.

    compare_results.py bench DIR_A DIR_B      results.db (experiments and runs) and summary.csv
    compare_results.py campaign DIR_A DIR_B   cases.csv, byte for byte

A bench's timings (OMPL's `time` and `memory`, and the metrics docs/metrics.md marks *timing*)
differ between two equal runs, so they are left out; every other value must be equal, exactly.
Prints what differs and exits 1, or prints what was compared and exits 0.
"""
import csv
import sqlite3
import sys

# Wall-clock, memory and host figures: they differ between equal runs.
TIMING_RUN_COLUMNS = {"id", "experimentid", "plannerid", "time", "memory",
                      "plan_time_mean_us", "plan_time_p99_us", "wall_time_s"}
# OMPL's own: the run's host and time, its RNG's seed (not the flights': they have runs.seed) and
# its set-up report (sampled figures such as samples per second).
HOST_EXPERIMENT_COLUMNS = {"id", "totaltime", "hostname", "cpuinfo", "date", "seed", "setup"}
TIMING_METRICS = {"time", "plan_time_mean_us", "plan_time_p99_us", "wall_time_s"}


def columns(db, table, skip):
    return [r[1] for r in db.execute(f"PRAGMA table_info({table})") if r[1] not in skip]


def experiments(path):
    db = sqlite3.connect(path)
    cols = columns(db, "experiments", HOST_EXPERIMENT_COLUMNS)
    rows = db.execute("SELECT " + ",".join(f'"{c}"' for c in cols) +
                      " FROM experiments ORDER BY name").fetchall()
    return cols, rows


def runs(path):
    db = sqlite3.connect(path)
    cols = columns(db, "runs", TIMING_RUN_COLUMNS)
    rows = db.execute(
        "SELECT e.name, p.name, " + ",".join(f'r."{c}"' for c in cols) +
        " FROM runs r JOIN experiments e ON r.experimentid = e.id"
        " JOIN plannerConfigs p ON r.plannerid = p.id ORDER BY e.name, p.name, r.seed, r.id").fetchall()
    return ["experiment", "planner"] + cols, rows


def summary(path):
    with open(path, newline="") as f:
        table = list(csv.reader(f))
    header = table[0]
    keep = [i for i, name in enumerate(header) if name.rsplit("_", 1)[0] not in TIMING_METRICS]
    return [header[i] for i in keep], [[row[i] for i in keep] for row in table[1:]]


def same(what, a, b):
    (cols_a, rows_a), (cols_b, rows_b) = a, b
    if cols_a != cols_b:
        print(f"{what}: the columns differ:\n  {cols_a}\n  {cols_b}")
        return False
    if len(rows_a) != len(rows_b):
        print(f"{what}: {len(rows_a)} rows against {len(rows_b)}")
        return False
    for i, (ra, rb) in enumerate(zip(rows_a, rows_b)):
        if list(ra) != list(rb):
            diff = [f"{c}: {str(x)[:80]!r} != {str(y)[:80]!r}"
                    for c, x, y in zip(cols_a, ra, rb) if x != y]
            print(f"{what}: row {i} differs: " + "; ".join(diff[:6]))
            return False
    print(f"{what}: {len(rows_a)} rows of {len(cols_a)} columns, equal")
    return True


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("bench", "campaign"):
        sys.exit(__doc__)
    kind, a, b = sys.argv[1:]
    if kind == "bench":
        ok = same("results.db experiments", experiments(f"{a}/results.db"),
                  experiments(f"{b}/results.db"))
        ok &= same("results.db runs", runs(f"{a}/results.db"), runs(f"{b}/results.db"))
        ok &= same("summary.csv", summary(f"{a}/summary.csv"), summary(f"{b}/summary.csv"))
    else:
        with open(f"{a}/cases.csv") as fa, open(f"{b}/cases.csv") as fb:
            ta, tb = fa.read(), fb.read()
        ok = ta == tb and ta.count("\n") > 1
        print(f"cases.csv: {ta.count(chr(10)) - 1} rows, " + ("equal" if ok else "DIFFERENT"))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
