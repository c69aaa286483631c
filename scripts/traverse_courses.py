#!/usr/bin/env python3
"""Traverse seeded courses (scripts/course.py) and tabulate the outcome (docs/supervisor.md).

usage: scripts/traverse_courses.py [N] [FIRST_SEED] [--rivers R] [--jobs P] [--mloco build/bin/mloco]
Prints one row per course (seed, length, planned modes, reached, executed / planned time, falls,
replans, the reason when not reached) and the share reached; writes the worlds and the JSON
reports to /tmp/mloco_courses/.
"""
import argparse
import json
import os
import subprocess
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))


def run(a, seed):
    d = a.dir
    os.makedirs(d, exist_ok=True)
    world = f"{d}/course_{seed}.yaml"
    gen = subprocess.run(["python3", f"{HERE}/course.py", str(seed), "--rivers", str(a.rivers)],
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
    return seed, r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", nargs="?", type=int, default=10)
    ap.add_argument("first", nargs="?", type=int, default=1)
    ap.add_argument("--rivers", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--mloco", default="build/bin/mloco")
    ap.add_argument("--dir", default="/tmp/mloco_courses", help="where the courses and their reports go")
    a = ap.parse_args()
    with ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda s: run(a, s), range(a.first, a.first + a.n)))
    print(f"{'seed':>4} {'length':>6}  {'modes':<28} {'reached':<7} {'exec/plan':>9} {'falls':>5} {'replans':>7}  message")
    for seed, r in rows:
        modes = "-".join(dict.fromkeys(s["mode"] for s in r.get("segments", []))) or "?"
        ratio = r["executed_time"] / r["planned_time"] if r.get("planned_time") else float("nan")
        print(f"{seed:>4} {r['length']:>6.1f}  {modes:<28} {str(r.get('reached')):<7} {ratio:>9.2f} "
              f"{r.get('falls', 0):>5} {r.get('replans', 0):>7}  {r.get('message', '')}")
    reached = sum(1 for _, r in rows if r.get("reached"))
    print(f"reached {reached}/{len(rows)}")


if __name__ == "__main__":
    main()
