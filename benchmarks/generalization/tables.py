#!/usr/bin/env python3
"""The generalization suite's tables: one Markdown table per family from RESULTS_DIR/<family>/summary.csv
(as `e2coop bench FILE --out RESULTS_DIR/<family>` writes it), into RESULTS_DIR/tables.md.

usage: tables.py RESULTS_DIR

Per matrix point and planner: turning energy, avoidance energy, E2Coop's saving against the better
(lower-energy) of the baselines FFPSO and PPSO at that point, for each energy separately, collisions,
D_obs violation steps (all, and those in encounters where holding D_obs was feasible), arrivals (the
fraction of runs that reached the goal) and the closest approach to an obstacle. A metric the
summary lacks (avoidance_energy, feasible_obstacle_violations before the build that adds them) is
"n/a". Under each table, one line says where E2Coop loses: a negative saving for either energy, any
collision, more D_obs violation steps in encounters where holding D_obs was feasible than the
baseline that has fewest, or fewer arrivals than the better baseline. Standard library only.
"""
import csv
import os
import re
import sys
from collections import OrderedDict

# The order of run.sh; a family directory not named here comes after, alphabetically.
FAMILIES = ["speed_angle", "overtaking", "formation_radius", "cruise_speed", "swarm_size", "d_obs",
            "obstacle_radius", "several_obstacles", "buildings", "vehicle"]
OURS = "E2Coop"
BASELINES = ["FFPSO", "PPSO"]
STATS = ("mean", "std", "min", "max")


def split_fields(line):
    """CSV fields, keeping a bracketed value ("[{type: box, center: [1, 2]}]") in one field: bench
    writes sweep values as they are, unquoted, and a list value holds commas."""
    fields, cur, depth, quoted = [], [], 0, False
    for ch in line:
        if quoted:
            if ch == '"':
                quoted = False
            else:
                cur.append(ch)
            continue
        if ch == '"':
            quoted = True
        elif ch in "[{":
            depth += 1
            cur.append(ch)
        elif ch in "]}":
            depth -= 1
            cur.append(ch)
        elif ch == "," and depth <= 0:
            fields.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
    fields.append("".join(cur))
    return fields


def read_summary(path):
    with open(path, newline="") as f:
        text = f.read().splitlines()
    header = next(csv.reader([text[0]]))
    rows = []
    for line in text[1:]:
        if not line.strip():
            continue
        fields = next(csv.reader([line]))
        if len(fields) != len(header):
            fields = split_fields(line)
        if len(fields) != len(header):
            raise SystemExit(f"{path}: a row with {len(fields)} fields, the header has {len(header)}")
        rows.append(dict(zip(header, fields)))
    metric_columns = {c for c in header if c.rsplit("_", 1)[-1] in STATS}
    keys = [c for c in header if c not in ("point", "planner", "runs") and c not in metric_columns]
    return header, keys, rows


def number(row, column):
    """The float in row[column], None when the column is absent or empty."""
    if row is None or column not in row or row[column] in ("", "nan", "null"):
        return None
    try:
        return float(row[column])
    except ValueError:
        return None


def fmt(v, digits):
    return "n/a" if v is None else f"{v:.{digits}f}"


def short_value(v):
    """A sweep value as a table cell: a list of maps (whole `obstacles` or `static_obstacles` lists)
    by its entries' count and shapes."""
    v = v.strip()
    if v == "[]":
        return "none"
    if v.startswith("[") and "{" in v:
        depth, entries = 0, 0
        for ch in v:
            if ch in "[{":
                if ch == "{" and depth == 1:
                    entries += 1
                depth += 1
            elif ch in "]}":
                depth -= 1
        types = re.findall(r"type:\s*([A-Za-z_]+)", v)
        if types:
            counts = OrderedDict()
            for t in types:
                counts[t] = counts.get(t, 0) + 1
            return ", ".join(f"{n} {t}" for t, n in counts.items())
        return f"{entries} obstacle{'s' if entries != 1 else ''}"
    return v


def saving(ours, baselines, column):
    """(percent, baseline name) of E2Coop's saving against the lowest baseline value of column."""
    values = [(number(r, column), name) for name, r in baselines.items() if number(r, column) is not None]
    e = number(ours, column)
    if e is None or not values:
        return None, None
    best, name = min(values)
    if best <= 0:
        return None, name
    return 100.0 * (best - e) / best, name


def pct(s, name):
    return "n/a" if s is None else f"{s:+.0f}% ({name})"


def family_table(name, path):
    header, keys, rows = read_summary(path)
    points = OrderedDict()
    for r in rows:
        points.setdefault(r["point"], OrderedDict())[r["planner"]] = r
    has_avoid = "avoidance_energy_mean" in header
    has_feasible = "feasible_obstacle_violations_mean" in header
    out = [f"### {name}", ""]
    cols = [f"`{k}`" for k in keys] + [
        "planner", "runs", "turning E (J)", "avoidance E (J)", "turning saving", "avoidance saving",
        "collisions", "D_obs viol.", "feasible viol.", "arrivals", "min obs (m)"]
    out.append("| " + " | ".join(cols) + " |")
    out.append("|" + "---|" * len(cols))
    losses = {"turning energy": [], "avoidance energy": [], "collides": [],
              "violates D_obs more (feasible steps)": [], "arrives less": []}
    turning_savings, avoid_savings, flight_savings = [], [], []
    stats = {"points": len(points), "collisions": 0.0, "feasible": 0.0, "baseline_feasible": 0.0,
             "arrivals": 1.0, "shortfall": None}
    for point, by_planner in points.items():
        first = next(iter(by_planner.values()))
        cells_point = [short_value(first[k]) for k in keys]
        label = ", ".join(f"{k}={short_value(first[k])}" for k in keys) or f"point {point}"
        ours = by_planner.get(OURS)
        names = [b for b in BASELINES if b in by_planner] or [p for p in by_planner if p != OURS]
        baselines = OrderedDict((b, by_planner[b]) for b in names)
        ts, tname = saving(ours, baselines, "turning_energy_mean")
        fs, _ = saving(ours, baselines, "flight_energy_mean")
        if ours is not None and fs is not None:
            flight_savings.append(fs)
        avs, aname = saving(ours, baselines, "avoidance_energy_mean") if has_avoid else (None, None)
        if ours is not None:
            if ts is not None:
                turning_savings.append(ts)
                if ts < 0:
                    losses["turning energy"].append(f"{label} ({ts:+.0f}% vs {tname})")
            if avs is not None:
                avoid_savings.append(avs)
                if avs < 0:
                    losses["avoidance energy"].append(f"{label} ({avs:+.0f}% vs {aname})")
            c = number(ours, "collisions_mean")
            stats["collisions"] += c or 0.0
            stats["feasible"] += number(ours, "feasible_obstacle_violations_mean") or 0.0
            stats["baseline_feasible"] += min(
                (number(r, "feasible_obstacle_violations_mean") or 0.0) for r in baselines.values()) \
                if baselines else 0.0
            stats["arrivals"] = min(stats["arrivals"], number(ours, "reached_goal_mean") or 0.0)
            sf = number(ours, "infeasible_shortfall_max")
            if sf is not None:
                stats["shortfall"] = max(stats["shortfall"] or 0.0, sf)
            if c is not None and c > 0:
                losses["collides"].append(f"{label} ({c:.2f}/run)")
            # Holding D_obs: more feasible violation steps than the baseline that violates least.
            fv = number(ours, "feasible_obstacle_violations_mean")
            best_fv = min((number(r, "feasible_obstacle_violations_mean") or 0.0)
                          for r in baselines.values()) if baselines else None
            if fv is not None and best_fv is not None and fv > best_fv + 1e-9:
                losses["violates D_obs more (feasible steps)"].append(
                    f"{label} ({fv:.1f} vs {best_fv:.1f})")
            a = number(ours, "reached_goal_mean")
            best_a = max((number(r, "reached_goal_mean") or 0.0) for r in baselines.values()) if baselines else None
            if a is not None and best_a is not None and a < best_a - 1e-9:
                losses["arrives less"].append(f"{label} ({a:.2f} vs {best_a:.2f})")
        order = ([OURS] if OURS in by_planner else []) + [p for p in by_planner if p != OURS]
        for p in order:
            r = by_planner[p]
            is_ours = p == OURS and baselines
            cells = cells_point + [
                p, r.get("runs", ""),
                fmt(number(r, "turning_energy_mean"), 0),
                fmt(number(r, "avoidance_energy_mean"), 0) if has_avoid else "n/a",
                pct(ts, tname) if is_ours else "",
                (pct(avs, aname) if has_avoid else "n/a") if is_ours else "",
                fmt(number(r, "collisions_mean"), 2),
                fmt(number(r, "obstacle_violations_mean"), 1),
                fmt(number(r, "feasible_obstacle_violations_mean"), 1) if has_feasible else "n/a",
                fmt(number(r, "reached_goal_mean"), 2),
                fmt(number(r, "min_obstacle_distance_mean"), 2),
            ]
            out.append("| " + " | ".join(cells) + " |")
    out.append("")

    def mean(xs):
        return f"{sum(xs) / len(xs):+.1f}%" if xs else "n/a"

    out.append(f"E2Coop's mean saving over the {len(points)} points against the better baseline: "
               f"turning energy {mean(turning_savings)}, avoidance energy "
               f"{mean(avoid_savings) if has_avoid else 'n/a (no avoidance_energy column)'}.")
    out.append("")
    parts = [f"{what} at {'; '.join(where)}" for what, where in losses.items() if where]
    out.append("**Where E2Coop loses:** " + (" | ".join(parts) if parts else "nowhere in this family") +
               ("" if has_avoid else " (avoidance energy not measured by this build)") + ".")
    out.append("")
    stats["turning"] = sum(turning_savings) / len(turning_savings) if turning_savings else None
    stats["avoidance"] = sum(avoid_savings) / len(avoid_savings) if avoid_savings else None
    stats["flight"] = sum(flight_savings) / len(flight_savings) if flight_savings else None
    return "\n".join(out), stats


def overview(all_stats):
    """One row per family and the means over the families (issue 13's criteria are on these)."""
    out = ["## Overview", "",
           "Per family: E2Coop's mean saving over its points against the better baseline at each "
           "point (turning energy, avoidance energy, and the whole flight energy the battery pays: "
           "each against the baseline lowest in that energy), the E2Coop collision steps and feasible D_obs violation steps per flight summed "
           "over the points (and, for comparison, the fewest feasible violation steps of a baseline "
           "at each point, summed), the least arrival rate of E2Coop at any point, and the most an "
           "E2Coop member came closer than the feasibility criterion's best manoeuvre in an "
           "encounter where D_obs could not be held (`infeasible_shortfall`, worst run; n/a: a "
           "build without the metric).", "",
           "| family | points | turning saving | avoidance saving | flight energy saving | collisions | "
           "feasible D_obs viol. (E2Coop) | (best baseline) | least arrivals | infeasible shortfall (m) |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    f = lambda v: "n/a" if v is None else f"{v:+.1f}%"
    for name, st in all_stats.items():
        out.append(f"| {name} | {st['points']} | {f(st['turning'])} | {f(st['avoidance'])} | {f(st['flight'])} | "
                   f"{st['collisions']:.2f} | {st['feasible']:.1f} | {st['baseline_feasible']:.1f} | "
                   f"{st['arrivals']:.2f} | {fmt(st['shortfall'], 2)} |")
    ts = [st["turning"] for st in all_stats.values() if st["turning"] is not None]
    avs = [st["avoidance"] for st in all_stats.values() if st["avoidance"] is not None]
    if ts and avs:
        out.append(f"| **all {len(all_stats)} families** | {sum(st['points'] for st in all_stats.values())} | "
                   f"**{sum(ts) / len(ts):+.1f}%** (least {min(ts):+.1f}%) | "
                   f"**{sum(avs) / len(avs):+.1f}%** (least {min(avs):+.1f}%) | "
                   f"{f(sum(st['flight'] for st in all_stats.values() if st['flight'] is not None) / max(1, sum(1 for st in all_stats.values() if st['flight'] is not None)))} | "
                   f"{sum(st['collisions'] for st in all_stats.values()):.2f} | "
                   f"{sum(st['feasible'] for st in all_stats.values()):.1f} | "
                   f"{sum(st['baseline_feasible'] for st in all_stats.values()):.1f} | "
                   f"{min(st['arrivals'] for st in all_stats.values()):.2f} | "
                   f"{fmt(max((st['shortfall'] for st in all_stats.values() if st['shortfall'] is not None), default=None), 2)} |")
    out.append("")
    return "\n".join(out)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__.strip().splitlines()[2])
    root = sys.argv[1]
    found = sorted(d for d in os.listdir(root) if os.path.isfile(os.path.join(root, d, "summary.csv")))
    ordered = [f for f in FAMILIES if f in found] + [f for f in found if f not in FAMILIES]
    if not ordered:
        raise SystemExit(f"{root}: no <family>/summary.csv")
    text = ["# Generalization suite", "",
            "Generated by benchmarks/generalization/tables.py from " + root + "/<family>/summary.csv. "
            "Energies are means over the runs (J); a saving is E2Coop's against the lower-energy of "
            "FFPSO and PPSO at that point, named in brackets (positive: E2Coop spends less); collisions "
            "and D_obs violations are steps per flight (means); arrivals the fraction of runs that "
            "reached the goal; min obs the mean closest approach to an obstacle.", ""]
    tables, all_stats = [], OrderedDict()
    for f in ordered:
        t, st = family_table(f, os.path.join(root, f, "summary.csv"))
        tables.append(t)
        all_stats[f] = st
    text.append(overview(all_stats))
    text.extend(tables)
    path = os.path.join(root, "tables.md")
    tmp = path + ".tmp"
    with open(tmp, "w") as out:
        out.write("\n".join(text))
    os.replace(tmp, path)
    print(f"tables.py: {len(ordered)} families in {path}")


if __name__ == "__main__":
    main()
