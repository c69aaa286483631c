#!/usr/bin/env python3
"""Traverse seeded courses (scripts/course.py) and tabulate the outcome (docs/supervisor.md).

usage: scripts/traverse_courses.py [N] [FIRST_SEED] [--rivers R] [--jobs P] [--mloco build/bin/mloco]
                                   [--dir DIR] [--course-modes FILE]
Prints one row per course (seed, length, planned modes, reached, executed / planned time, falls,
replans, the reason when not reached, and per gate the mode that took it) and the share reached;
writes the worlds and the JSON reports to /tmp/mloco_courses/ (--dir). --course-modes builds the
courses for another modes file (scripts/course.py --modes; e.g. an older one, to traverse the same
courses again), while the traverse plans with the embedded modes.
"""
import argparse
import json
import os
import subprocess

import yaml
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))


def run(a, seed):
    d = a.dir
    os.makedirs(d, exist_ok=True)
    world = f"{d}/course_{seed}.yaml"
    extra = ["--modes", a.course_modes] if a.course_modes else []
    gen = subprocess.run(["python3", f"{HERE}/course.py", str(seed), "--rivers", str(a.rivers), *extra],
                         capture_output=True, text=True, check=True)
    with open(world, "w") as f:
        f.write(gen.stdout)
    args = gen.stderr.split()
    out = subprocess.run([a.mloco, "traverse", "--world", world, *args, "--seed", str(seed), "--json"],
                         capture_output=True, text=True)
    with open(f"{d}/course_{seed}.json", "w") as f:
        f.write(out.stdout)
    try:
        r = json.loads(out.stdout)
    except json.JSONDecodeError:
        r = {"reached": False, "message": out.stderr.strip()[-200:]}
    r["exit"] = out.returncode
    r["length"] = float(args[-1].split(",")[0])
    r["gates"] = gate_modes(world, r)
    return seed, r


def gate_modes(world, report):
    """Per wall line of the course (x, opening [m]): the mode of the first plan's segment that crosses it."""
    walls = {}
    with open(world) as f:
        doc = yaml.safe_load(f)
    for w in doc.get("walls", []):
        x = w["from"][0]
        walls.setdefault(x, []).append(w)
    out = []
    segments = report.get("route", {}).get("segments", [])
    for x, pair in sorted(walls.items()):
        ends = sorted(e for w in pair for e in (w["from"][1], w["to"][1]))
        opening = ends[2] - ends[1] - 0.1 if len(ends) == 4 else float("nan")
        mode = "-"
        for seg in segments:
            pts = seg.get("waypoints", [])
            if any((p[0] - x) * (q[0] - x) <= 0 for p, q in zip(pts, pts[1:])):
                mode = seg["mode"]
        out.append((x, opening, mode))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", nargs="?", type=int, default=10)
    ap.add_argument("first", nargs="?", type=int, default=1)
    ap.add_argument("--rivers", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--mloco", default="build/bin/mloco")
    ap.add_argument("--dir", default="/tmp/mloco_courses", help="where the courses and their reports go")
    ap.add_argument("--course-modes", default="", help="modes file the courses are built for (course.py --modes)")
    a = ap.parse_args()
    with ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda s: run(a, s), range(a.first, a.first + a.n)))
    print(f"{'seed':>4} {'length':>6}  {'modes':<28} {'reached':<7} {'exec/plan':>9} {'falls':>5} {'replans':>7}  message")
    for seed, r in rows:
        modes = "-".join(dict.fromkeys(s["mode"] for s in r.get("segments", []))) or "?"
        ratio = r["executed_time"] / r["planned_time"] if r.get("planned_time") else float("nan")
        print(f"{seed:>4} {r['length']:>6.1f}  {modes:<28} {str(r.get('reached')):<7} {ratio:>9.2f} "
              f"{r.get('falls', 0):>5} {r.get('replans', 0):>7}  {r.get('message', '')}")
        gates = ", ".join(f"x {x:.2f} {w:.2f} m {m}" for x, w, m in r["gates"] if w < 0.8)
        if gates:
            print(f"{'':>13}narrow gates: {gates}")
    reached = sum(1 for _, r in rows if r.get("reached"))
    print(f"reached {reached}/{len(rows)}")


if __name__ == "__main__":
    main()
