#!/usr/bin/env python3
# The campaign report's table for seed ranges of a campaign's cases.csv (E2Coop's rows): seeds
# 1..1000, 1001..10000 and all, then the holdable D_obs cases, the missed goals, the collisions and
# the closest approach to an obstacle (docs/safety.md, "10,000 cases"). A cases.csv with the joint
# criterion's column (since 2026-12-21) gets a column for it too.
#
#   /usr/bin/python3 benchmarks/campaign_split.py DIR/cases.csv
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["planner"] == "E2Coop"]
JOINT = "jointly_feasible_obstacle_violations"
has_joint = bool(rows) and JOINT in rows[0]
def table(sel, label):
    n = len(sel)
    av = [r for r in sel if r["avoidable"] == "1"]
    coll = [r for r in sel if int(r["collisions"]) > 0]
    coll_av = [r for r in coll if r["avoidable"] == "1"]
    dobs = [r for r in sel if int(r["obstacle_violations"]) > 0]
    dobs_f = [r for r in sel if int(r["feasible_obstacle_violations"]) > 0]
    dv2v = [r for r in sel if int(r["uav_violations"]) > 0]
    goal = [r for r in sel if r["reached_goal"] == "1"]
    nf = [r for r in sel if r["non_finite"] == "1"]
    nc = [r for r in sel if r["completed"] != "1"]
    h = lambda k: sum(1 for r in sel if int(r[k]) > 0)
    joint = f" {h(JOINT)} |" if has_joint else ""
    print(f"| {label} | {n} | {len(av)} | {len(coll)} | {len(coll_av)} | {h('hit_obstacle_episodes')} / {h('hit_uav_episodes')} / {h('hit_static_episodes')} | {len(dobs)} | {len(dobs_f)} |{joint} {len(dv2v)} | {len(goal)} | {len(nf)} | {len(nc)} |")
    return dobs_f, [r for r in sel if r["reached_goal"] != "1"], coll
print("| seeds | scenarios | avoidable | collisions (cases) | collisions, avoidable | hit obstacle / member / building (cases) | D_obs violated (cases) | D_obs violated where holdable (cases) |"
      + (" where jointly holdable (cases) |" if has_joint else "")
      + " D_v2v violated (cases) | goal reached | NaN/inf | not completed |")
print("|---|---|---|---|---|---|---|---|" + ("---|" if has_joint else "") + "---|---|---|---|")
for lo, hi, label in [(1, 1000, "1..1000"), (1001, 10000, "1001..10000"), (1, 10000, "1..10000")]:
    sel = [r for r in rows if lo <= int(r["seed"]) <= hi]
    f, missed, coll = table(sel, label)
    if label == "1..10000":
        print()
        print("holdable D_obs cases:", " ".join(f"{r['seed']}({r['feasible_obstacle_violations']})" for r in f))
        print("missed goals:", " ".join(r["seed"] for r in missed))
        print("collisions:", " ".join(f"{r['seed']}({r['collisions']})" for r in coll))
        md = min(rows, key=lambda r: float(r["min_obstacle_distance"]))
        print("closest obstacle approach:", md["seed"], md["min_obstacle_distance"])
