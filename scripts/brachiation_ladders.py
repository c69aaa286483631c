#!/usr/bin/env python3
"""Seeded ladders for `mloco brachiate --branches N` (docs/brachiation.md, "The free hand after a catch").

Per seed: the default world's first bar (2.0 m high, the hanging start), then N - 1 bars each
0.5-0.7 m beyond the last one and 2.0 m +- 5 cm high, and a mass scale 0.9-1.1 (Python
random.Random(seed)). Runs `mloco brachiate --style STYLE --world W --branches N --mass-scale M --json`
for each seed and prints per seed the trials of each gap learned, whether one run crossed them all,
and each gap's time from catch to catch in that run (gap 1: from its release; issue 10 item 6 asks
>= 10 branches, each gap <= 2.5 s: `--branches 10`).

usage: scripts/brachiation_ladders.py STYLE FIRST_SEED COUNT [--branches N] [--mloco BIN] [--extra=FLAGS]
"""
import argparse
import json
import os
import random
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def world(rng, branches):
    xs, zs = [0.0], [2.0]
    for _ in range(branches - 1):
        xs.append(xs[-1] + rng.uniform(0.5, 0.7))
        zs.append(2.0 + rng.uniform(-0.05, 0.05))
    lines = ["name: ladder", f"bounds: {{min: [-3, -3], max: [{max(6.0, xs[-1] + 3.0):.1f}, 3]}}", "gravity: 9.81",
             "timestep: 0.001",
             "ground: {enabled: true, height: 0.0, friction: 1.0}", "branches:"]
    for k, (x, z) in enumerate(zip(xs, zs)):
        lines.append(f"  - {{name: bar{k + 1}, center: [{x:.3f}, 0, {z:.3f}], direction: [0, 1, 0], "
                     "length: 1.0, radius: 0.02}")
    lines += ["start: {mode: hang, branch: bar1, hands: [left, right]}", ""]
    return "\n".join(lines), xs, zs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("style")
    ap.add_argument("first", type=int)
    ap.add_argument("count", type=int)
    ap.add_argument("--branches", type=int, default=4)
    ap.add_argument("--mloco", default=os.path.join(HERE, "..", "build", "bin", "mloco"))
    ap.add_argument("--extra", default="")
    a = ap.parse_args()
    crossed, learned_gaps, gaps, trials, slowest = 0, 0, 0, 0, 0.0
    for seed in range(a.first, a.first + a.count):
        rng = random.Random(seed)
        text, xs, zs = world(rng, a.branches)
        mass = rng.uniform(0.9, 1.1)
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write(text)
        cmd = [a.mloco, "brachiate", "--style", a.style, "--world", f.name, "--branches", str(a.branches),
               "--mass-scale", f"{mass:.3f}", "--json"] + a.extra.split()
        out = subprocess.run(cmd, capture_output=True, text=True)
        os.unlink(f.name)
        try:
            d = json.loads(out.stdout)
        except json.JSONDecodeError:
            print(f"seed {seed}: no report ({out.stderr.strip()[:120]})")
            continue
        per = [(g.get("trials"), g.get("learned")) for g in d.get("gaps", [])]
        n_learned = sum(1 for g in d.get("gaps", []) if g.get("learned"))
        gaps += a.branches - 1
        learned_gaps += n_learned
        trials += d.get("total_trials", 0)
        crossed += bool(d.get("caught"))
        spacing = ", ".join(f"{xs[k + 1] - xs[k]:.2f}" for k in range(len(xs) - 1))
        heights = ", ".join(f"{z:+.3f}" for z in [z - 2.0 for z in zs[1:]])
        c2c = [t for t in d.get("continuous_catch_to_catch", []) if t is not None]
        slowest = max([slowest] + c2c)
        print(f"seed {seed}: spacings {spacing}; heights {heights}; mass x{mass:.3f}: "
              f"{'crossed' if d.get('caught') else 'not crossed'} ({d.get('continuous_gaps_crossed', 0)} gaps "
              f"in one run), gaps learned {n_learned} of {a.branches - 1}, trials per gap {[t for t, _ in per]}, "
              f"catch to catch [s] {[round(t, 3) for t in c2c]}, max rate x{d.get('max_speed_ratio', 0):.2f} "
              f"({d.get('max_speed_joint', '')}); {d.get('message', '')[:80]}")
        sys.stdout.flush()
    print(f"{a.style}: crossed {crossed} of {a.count}, gaps learned {learned_gaps} of {gaps}, {trials} trials, "
          f"slowest gap {slowest:.3f} s catch to catch")


if __name__ == "__main__":
    main()
