#!/usr/bin/env python3
"""Learning from misses (docs/brachiation.md, issue 10 item 5).

For a style, draws coefficient vectors uniformly in [0.65, 1.35]^6 from a fixed seed, keeps the
first N whose motion misses the branch (`--no-learn`), then learns from each with the default
Newton learner (affine + Broyden), the paper's learner and the ES baseline, and prints per start
and in sum: caught within the step / trial budget, and the trials (the p* trial included).

usage: scripts/brachiation_misses.py STYLE [N] [SEED] [--mloco build/bin/mloco] [--jobs P]
       [--learners newton,coordinate,paper,es] [--extra=FLAGS] [--save FILE]
"""
import argparse
import json
import random
import statistics
import subprocess
from concurrent.futures import ThreadPoolExecutor

LEARNERS = {
    "newton": ["--exploration", "rotated", "--alpha", "0.2", "--max-steps", "5"],
    "coordinate": ["--exploration", "coordinate", "--alpha", "0.05", "--max-steps", "5"],
    "paper": ["--model", "paper", "--no-broyden", "--max-steps", "5"],
    "es": ["--method", "es", "--max-trials", "60"],
}


def brachiate(mloco, style, r, extra):
    cmd = [mloco, "brachiate", "--style", style, "--coefficients", ",".join(f"{x:.4f}" for x in r), "--json"]
    out = subprocess.run(cmd + extra, capture_output=True, text=True)
    try:
        return json.loads(out.stdout)
    except json.JSONDecodeError:
        return {"error": out.stderr.strip()}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("style")
    ap.add_argument("n", nargs="?", type=int, default=20)
    ap.add_argument("seed", nargs="?", type=int, default=1)
    ap.add_argument("--mloco", default="build/bin/mloco")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--learners", default="newton,coordinate,paper,es")
    ap.add_argument("--extra", default="", help="more brachiate flags for every learner, e.g. '--alpha 0.3'")
    ap.add_argument("--save", default="", help="write the starts and every learner's JSON report to this file")
    a = ap.parse_args()
    extra = a.extra.split()
    learners = {}
    for k in a.learners.split(","):
        args, i = [], 0
        while i < len(LEARNERS[k]):  # a flag given in --extra replaces the learner's (and its value)
            if LEARNERS[k][i] in extra[::2]:
                i += 2
                continue
            args.append(LEARNERS[k][i])
            i += 1
        learners[k] = args + extra
    rng = random.Random(a.seed)
    starts, drawn = [], 0
    with ThreadPoolExecutor(a.jobs) as pool:
        while len(starts) < a.n:
            batch = [[rng.uniform(0.65, 1.35) for _ in range(6)] for _ in range(a.jobs * 2)]
            drawn += len(batch)
            for r, d in zip(batch, pool.map(lambda r: brachiate(a.mloco, a.style, r, ["--no-learn"]), batch)):
                if len(starts) < a.n and not d.get("caught", False) and "error" not in d:
                    starts.append(r)
        print(f"{a.style}: {len(starts)} misses among the first {drawn} draws (seed {a.seed})")
        results = {}
        for name, extra in learners.items():
            results[name] = list(pool.map(lambda r: brachiate(a.mloco, a.style, r, extra), starts))
    if a.save:
        with open(a.save, "w") as f:
            json.dump({"style": a.style, "seed": a.seed, "draws": drawn, "starts": starts, "results": results}, f)
    for i, r in enumerate(starts):
        row = " ".join(f"{x:.3f}" for x in r)
        cells = []
        for name in learners:
            d = results[name][i]
            cells.append(f"{name} {'yes' if d.get('first_gap_learned') else 'no '} {d.get('total_trials', '?'):>3}")
        print(f"{i:2d} [{row}]  " + "  ".join(cells))
    for name in learners:
        ok = [d for d in results[name] if d.get("first_gap_learned")]
        med = statistics.median(d["total_trials"] for d in ok) if ok else float("nan")
        print(f"{name}: caught {len(ok)}/{len(starts)}, median trials of the caught {med}")


if __name__ == "__main__":
    main()
