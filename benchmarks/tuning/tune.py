#!/usr/bin/env python3
"""E2Coop's tuning protocol (benchmarks/tuning/README.md): flies generalization families on TRAINING
seeds only, for one or more E2Coop configurations, and prints per family the mean saving against the
better fair baseline (turning and avoidance energy), the feasible D_obs violation steps, collisions
and arrivals.

usage:
  tune.py BUILD_DIR [--families f1,f2] [--seed S] [--runs R] [--jobs J] [--out DIR]
          [--variant NAME key=value ...]... [--sensitivity key1,key2,...]

  --variant NAME key=value ...  an E2Coop configuration: benchmarks/planners.yaml's E2Coop with
                                these parameters changed (repeatable; "default" is always flown)
  --sensitivity k1,k2           adds the variants k=0.8x and k=1.2x of each parameter's default
                                (integers rounded, clamped to the declared range)

Seeds: --seed must leave the whole run within the TUNING seeds 1..1000 (seed + runs - 1 <= 1000):
the script refuses report seeds. Baseline flights (FFPSO, PPSO) are flown once per family, seed and
runs and kept in OUT/baselines/; every kept flight is stamped with the build it was flown with
(a digest of BUILD/bin/e2coop and BUILD/lib/*.so*) and flown again by another build. Standard
library only; the bench runs are `e2coop bench`.
"""
import argparse
import glob
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
GEN = os.path.join(ROOT, "benchmarks", "generalization")
sys.path.insert(0, GEN)
import tables  # noqa: E402  (read_summary, saving, number)

TUNING_SEEDS = (1, 1000)
TRAINING_FAMILIES = ["speed_angle", "formation_radius", "cruise_speed", "several_obstacles", "buildings"]


def fail(message):
    sys.exit(f"tune.py: {message}")


def declared_parameters(binary):
    """{name: (default, lo, hi, is_int)} of e2coop/E2Coop, from the `e2coop planners` listing
    ("      name = default  [lo, hi]  meaning")."""
    out = subprocess.run([binary, "planners"], capture_output=True, text=True, check=True).stdout
    params, inside = {}, False
    for line in out.splitlines():
        if re.match(r"^  \S", line):
            inside = line.split()[0] == "e2coop/E2Coop"
            continue
        m = re.match(r"^\s+(\w+) = (\S+)\s+\[(\S+), (\S+)\]", line)
        if inside and m:
            name, d, lo, hi = m.groups()
            is_int = all(re.fullmatch(r"-?\d+", x) for x in (d, lo, hi))
            params[name] = (float(d), float(lo), float(hi), is_int)
    if not params:
        fail("`e2coop planners` lists no parameters of e2coop/E2Coop")
    return params


def accepts(binary, base_text, overrides):
    """Whether `e2coop planners --config` takes E2Coop with these parameters."""
    import tempfile
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(config_text(base_text, overrides))
        path = f.name
    try:
        return subprocess.run([binary, "planners", "--config", path], capture_output=True).returncode == 0
    finally:
        os.unlink(path)


def config_text(base_text, overrides):
    """planners.yaml with the E2Coop entry's parameters replaced by `overrides`."""
    lines = base_text.splitlines()
    out, i = [], 0
    while i < len(lines):
        line = lines[i]
        out.append(line)
        if re.match(r"^  E2Coop:\s*$", line):
            i += 1
            while i < len(lines) and lines[i].startswith("    "):
                key = lines[i].strip().split(":", 1)[0]
                if key == "type" or key not in overrides:
                    out.append(lines[i])
                i += 1
            for k, v in overrides.items():
                out.append(f"    {k}: {v}")
            continue
        i += 1
    return "\n".join(out) + "\n"


def bench_file(family, config_path, planners, out_path):
    src = os.path.join(GEN, f"{family}.yaml")
    text = open(src).read()
    text = re.sub(r"^scenario:\s*(\S+)", lambda m: f"scenario: {os.path.join(GEN, m.group(1))}", text,
                  flags=re.M)
    text = re.sub(r"^config:\s*\S+", f"config: {config_path}", text, flags=re.M)
    text = re.sub(r"^planners:.*$", f"planners: [{', '.join(planners)}]", text, flags=re.M)
    with open(out_path, "w") as f:
        f.write(text)


def build_stamp(binary):
    """A digest of the program and the libraries and plugins next to it: flights kept from another
    build are flown again."""
    build = os.path.dirname(os.path.dirname(binary))
    digest = hashlib.sha256()
    for path in [binary] + sorted(glob.glob(os.path.join(build, "lib", "*.so*"))):
        if os.path.islink(path):
            continue
        digest.update(os.path.basename(path).encode())
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                digest.update(block)
    return digest.hexdigest()


def fly(binary, family, config_path, planners, out_dir, args):
    stamp_path = os.path.join(out_dir, "build.sha256")
    same_build = os.path.exists(stamp_path) and open(stamp_path).read().strip() == args.build_stamp
    if same_build and os.path.exists(os.path.join(out_dir, "summary.csv")):
        return
    if not same_build:
        # Another build's flights, whole or partial: flown again.
        for old in ("summary.csv", "run"):
            path = os.path.join(out_dir, old)
            if os.path.isdir(path):
                shutil.rmtree(path)
            elif os.path.exists(path):
                os.remove(path)
    os.makedirs(out_dir, exist_ok=True)
    with open(stamp_path, "w") as f:  # this build's run, resumable until it is done
        f.write(args.build_stamp + "\n")
    path = os.path.join(out_dir, "bench.yaml")
    bench_file(family, config_path, planners, path)
    cmd = [binary, "bench", path, "--out", os.path.join(out_dir, "run"), "--seed", str(args.seed),
           "--runs", str(args.runs), "--jobs", str(args.jobs)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} failed:\n{r.stderr.strip()}")
    os.replace(os.path.join(out_dir, "run", "summary.csv"), os.path.join(out_dir, "summary.csv"))


def family_score(ours_csv, base_csv):
    _, _, ours = tables.read_summary(ours_csv)
    _, _, base = tables.read_summary(base_csv)
    points = {}
    for r in base:
        points.setdefault(r["point"], {})[r["planner"]] = r
    turn, avoid, feasible, collisions, arrivals = [], [], [], [], []
    for r in ours:
        b = {k: v for k, v in points.get(r["point"], {}).items() if k in tables.BASELINES}
        s, _ = tables.saving(r, b, "turning_energy_mean")
        a, _ = tables.saving(r, b, "avoidance_energy_mean")
        if s is not None:
            turn.append(s)
        if a is not None:
            avoid.append(a)
        feasible.append(tables.number(r, "feasible_obstacle_violations_mean") or 0.0)
        collisions.append(tables.number(r, "collisions_mean") or 0.0)
        arrivals.append(tables.number(r, "reached_goal_mean") or 0.0)
    mean = lambda xs: sum(xs) / len(xs) if xs else float("nan")
    return {"turning": mean(turn), "avoidance": mean(avoid), "feasible": mean(feasible),
            "worst_feasible": max(feasible) if feasible else 0.0, "collisions": sum(collisions),
            "arrivals": min(arrivals) if arrivals else 0.0}


def main():
    ap = argparse.ArgumentParser(add_help=True)
    ap.add_argument("build")
    ap.add_argument("--families", default=",".join(TRAINING_FAMILIES))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--runs", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "tuning"))
    ap.add_argument("--variant", nargs="+", action="append", default=[])
    ap.add_argument("--sensitivity", default="")
    args = ap.parse_args()
    if args.seed < TUNING_SEEDS[0] or args.seed + args.runs - 1 > TUNING_SEEDS[1] or args.runs < 1:
        fail(f"--seed {args.seed} --runs {args.runs}: seeds must lie within the tuning seeds "
             f"{TUNING_SEEDS[0]}..{TUNING_SEEDS[1]} (report seeds start at 1001)")
    binary = os.path.join(os.path.abspath(args.build), "bin", "e2coop")
    if not os.access(binary, os.X_OK):
        fail(f"no {binary} (build first)")
    args.build_stamp = build_stamp(binary)
    families = [f for f in args.families.split(",") if f]
    for f in families:
        if not os.path.exists(os.path.join(GEN, f"{f}.yaml")):
            fail(f"--families: no benchmarks/generalization/{f}.yaml")
    declared = declared_parameters(binary)
    variants = [("default", {})]
    for v in args.variant:
        name, pairs = v[0], v[1:]
        overrides = {}
        for p in pairs:
            if "=" not in p:
                fail(f"--variant {name}: '{p}' is not key=value")
            k, val = p.split("=", 1)
            if k not in declared:
                fail(f"--variant {name}: E2Coop has no parameter '{k}'")
            overrides[k] = val
        variants.append((name, overrides))
    base_text = open(os.path.join(ROOT, "benchmarks", "planners.yaml")).read()
    for k in [k for k in args.sensitivity.split(",") if k]:
        if k not in declared:
            fail(f"--sensitivity: E2Coop has no parameter '{k}'")
        d, lo, hi, looks_int = declared[k]
        for factor in (0.8, 1.2):
            v = round(min(max(d * factor, lo), hi), 6)
            # The listing does not say which parameters are integers; one that prints as an integer
            # is tried with the exact value first and rounded only if the planner refuses it.
            if looks_int and v != int(v) and not accepts(binary, base_text, {k: v}):
                v = int(round(v))
            variants.append((f"{k}x{factor}", {k: v}))

    run_id = f"seed{args.seed}-runs{args.runs}"
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    base_config = os.path.join(out, "planners-baselines.yaml")
    with open(base_config, "w") as f:
        f.write(base_text)
    rows = []
    for name, overrides in variants:
        vdir = os.path.join(out, run_id, name)
        os.makedirs(vdir, exist_ok=True)
        config = os.path.join(vdir, "planners.yaml")
        text = config_text(base_text, overrides)
        if os.path.exists(config) and open(config).read() != text:
            fail(f"{vdir} holds another configuration of '{name}'; remove it or rename the variant")
        with open(config, "w") as f:
            f.write(text)
        scores = {}
        for fam in families:
            bdir = os.path.join(out, run_id, "baselines", fam)
            fly(binary, fam, base_config, ["FFPSO", "PPSO"], bdir, args)
            edir = os.path.join(vdir, fam)
            fly(binary, fam, config, ["E2Coop"], edir, args)
            scores[fam] = family_score(os.path.join(edir, "summary.csv"), os.path.join(bdir, "summary.csv"))
        rows.append((name, overrides, scores))

    print(f"Tuning seeds {args.seed}..{args.seed + args.runs - 1}; savings against the better fair "
          f"baseline per point, averaged per family (turning / avoidance %), feasible D_obs violation "
          f"steps (mean / worst point), collisions (sum of means), least arrival rate.\n")
    head = "| variant | " + " | ".join(families) + " | mean turning | mean avoidance | min family turning | min family avoidance | feasible viol. | collisions |"
    print(head)
    print("|" + "---|" * (len(families) + 7))
    for name, overrides, scores in rows:
        cells = [f"{s['turning']:+.1f} / {s['avoidance']:+.1f} ({s['feasible']:.1f}/{s['worst_feasible']:.0f})"
                 for s in scores.values()]
        t = [s["turning"] for s in scores.values()]
        a = [s["avoidance"] for s in scores.values()]
        feas = sum(s["feasible"] for s in scores.values())
        col = sum(s["collisions"] for s in scores.values())
        label = name if not overrides else f"{name} ({', '.join(f'{k}={v}' for k, v in overrides.items())})"
        print(f"| {label} | " + " | ".join(cells) +
              f" | {sum(t) / len(t):+.1f} | {sum(a) / len(a):+.1f} | {min(t):+.1f} | {min(a):+.1f} | {feas:.1f} | {col:.2f} |")


if __name__ == "__main__":
    main()
