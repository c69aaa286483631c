#!/usr/bin/env python3
"""A seeded mixed-terrain course for `mloco traverse` (docs/supervisor.md, "Seeded courses").

Writes a world file (docs/world-format.md) running west to east along x: stretches of open ground
between obstacles drawn from the seed: rough patches across the whole width (quadruped ground),
walls across the whole width with one gate (narrow gates only the biped's footprint fits, wide
ones any ground mode fits), and with --rivers N, rivers with a ladder of branches over them and a
low branch on each bank. Prints the start and goal for `mloco traverse` on stderr.

The sizes that decide whether a course can be passed come from the mode models the planner uses
(planner/default_modes.yaml, or --modes FILE): the bank branches hang at the branch mode's grasp
height, and each bank leaves between its branch and the water the half width of the widest ground
mode that changes to or from the branch mode, plus two cells of the planner's default 0.1 m raster
(the water edge is rounded to a cell, and the planner bounds a cell's distance to water
conservatively; docs/planner.md, "Validity"). Without that slack the ground below a bank branch is
too close to the water for the planner at 0.1 m and the course is proved unreachable. A narrow
gate's opening lies between the narrowest ground mode's footprint plus margins and the next one's
(1 cm either way: 0.67-0.69 m with the measured biped and quadruped), measured between the wall
boxes' ends as the physics builds them (half the thickness past each centre line's end).

usage: scripts/course.py SEED [--length L] [--rivers N] [--width W] [--modes FILE] > course.yaml
"""
import argparse
import math
import os
import random
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
CELL = 0.1  # the planner's default resolution [m]
RASTER_SLACK = 2 * CELL


def section(rng, kind, x, width, k, narrow):
    """World entries for one obstacle starting at x; returns (yaml lines, length along x)."""
    half = width / 2
    if kind == "rough":
        length = rng.uniform(1.5, 3.0)
        amp = rng.uniform(0.03, 0.06)
        return [f"  - {{name: rocks{k}, area: {{min: [{x:.2f}, {-half}], max: [{x + length:.2f}, {half}]}}, "
                f"amplitude: {amp:.3f}, cell: 0.1, seed: {rng.randint(1, 10**6)}}}"], length, "rough"
    if kind in ("gate", "narrow_gate"):
        gap = rng.uniform(*narrow) if kind == "narrow_gate" else rng.uniform(0.9, 1.4)
        y = rng.uniform(-half + 1.0, half - 1.0)
        # Wall centre lines: each wall's box runs half its thickness (0.1 m) past its ends.
        lo, hi = y - gap / 2 - 0.05, y + gap / 2 + 0.05
        return [f"  - {{name: gate{k}_south, from: [{x:.2f}, {-half}], to: [{x:.2f}, {lo:.3f}], thickness: 0.1, height: 1.5}}",
                f"  - {{name: gate{k}_north, from: [{x:.2f}, {hi:.3f}], to: [{x:.2f}, {half}], thickness: 0.1, height: 1.5}}"], \
            0.1, "walls"
    raise ValueError(kind)


def half_width(footprint):
    """The half width the planner keeps from water (ModeModel's footprint.halfWidth())."""
    return footprint["width"] / 2 if footprint["shape"] == "box" else footprint["radius"]


def load_modes(modes_file):
    with open(modes_file) as f:
        return yaml.safe_load(f)


def narrow_gate(doc):
    """Opening widths only the narrowest ground mode fits, footprint plus margins (1 cm either way)."""
    needs = sorted(2 * (half_width(m["footprint"]) + m.get("margin", 0.05))
                   for m in doc["modes"] if m["kind"] == "ground")
    if len(needs) < 2 or needs[1] - needs[0] < 0.03:
        sys.exit("narrow gates need two ground modes whose passages differ by 3 cm or more")
    return needs[0] + 0.01, needs[1] - 0.01


def river_geometry(doc, modes_file):
    """(grasp height, ground kept between a bank branch and the water) from the mode models."""
    modes = {m["name"]: m for m in doc["modes"]}
    branch = [m for m in doc["modes"] if m["kind"] == "branch"]
    if not branch:
        sys.exit(f"{modes_file}: no branch mode, so no river can be crossed")
    name = branch[0]["name"]
    lo, hi = branch[0]["grasp_height"]
    hangs = {t["to"] if t["from"] == name else t["from"] for t in doc.get("transitions", [])
             if name in (t["from"], t["to"])}
    ground = [half_width(modes[m]["footprint"]) for m in hangs if modes.get(m, {}).get("kind") == "ground"]
    if not ground:
        sys.exit(f"{modes_file}: no ground mode changes to or from {name}, so no river can be crossed")
    return 0.5 * (lo + hi), max(ground) + RASTER_SLACK


def river(rng, x, width, k, geometry):
    """A river with a ladder over it and low branches on the banks; (water, branches, ladders, length)."""
    half = width / 2
    height, clear = geometry
    spacing = rng.uniform(0.5, 0.65)
    count = rng.randint(2, 4)
    bank = x + 0.3
    # The far edge is rounded up and the near edge down, so that rounding never narrows a bank.
    water_min = math.ceil((bank + clear) * 100) / 100
    water_max = math.floor((bank + spacing * (count + 1) - clear) * 100) / 100
    if water_max - water_min < 0.2:
        sys.exit(f"a river of {water_max - water_min:.2f} m: the banks ({clear:.2f} m) leave too little water")
    far = bank + spacing * (count + 1)
    water = [f"  - {{name: river{k}, kind: water, area: {{min: [{water_min:.2f}, {-half}], max: [{water_max:.2f}, {half}]}}, depth: 1.0}}"]
    branches = [f"  - {{name: bank{k}, center: [{bank:.3f}, 0, {height:.3f}], direction: [0, 1, 0], length: 1.0, radius: 0.02}}",
                f"  - {{name: far_bank{k}, center: [{far:.3f}, 0, {height:.3f}], direction: [0, 1, 0], length: 1.0, radius: 0.02}}"]
    ladders = [f"  - {{name: bar{k}_, start: [{bank + spacing:.3f}, 0, {height:.3f}], step: [1, 0, 0], count: {count}, "
               f"spacing: {spacing:.3f}, direction: [0, 1, 0], length: 1.0, radius: 0.02}}"]
    return water, branches, ladders, far - x + 0.3


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("seed", type=int)
    ap.add_argument("--length", type=float, default=0.0, help="course length [m]; default drawn in [20, 40]")
    ap.add_argument("--rivers", type=int, default=0, help="rivers with ladders (needs the hang transitions)")
    ap.add_argument("--width", type=float, default=6.0)
    ap.add_argument("--modes", default=f"{HERE}/../planner/default_modes.yaml",
                    help="mode models the course is made for (default: planner/default_modes.yaml)")
    a = ap.parse_args()
    doc = load_modes(a.modes)
    narrow = narrow_gate(doc)
    geometry = river_geometry(doc, a.modes) if a.rivers else None
    rng = random.Random(a.seed)
    length = a.length or rng.uniform(20.0, 40.0)
    kinds = ["rough", "gate", "narrow_gate"]
    out = {"rough": [], "walls": [], "water": [], "branches": [], "ladders": []}
    x, k, rivers_left = 2.0, 0, a.rivers
    while True:
        x += rng.uniform(1.5, 3.5)  # open ground before the next obstacle
        if rivers_left and rng.random() < 0.4 or rivers_left and x > length * 0.7:
            water, branches, ladders, used = river(rng, x, a.width, k, geometry)
            if x + used > length - 2.0:
                break
            out["water"] += water
            out["branches"] += branches
            out["ladders"] += ladders
            rivers_left -= 1
        else:
            lines, used, key = section(rng, rng.choice(kinds), x, a.width, k, narrow)
            if x + used > length - 2.0:
                break
            out[key] += lines
        x += used
        k += 1
    half = a.width / 2
    print(f"# Seeded course (scripts/course.py {a.seed} --length {length:.1f} --rivers {a.rivers}): west to east.")
    print(f"name: course_{a.seed}")
    print(f"bounds: {{min: [-1, {-half}], max: [{length + 1:.2f}, {half}]}}")
    print("gravity: 9.81\ntimestep: 0.001\nground: {enabled: true, height: 0.0, friction: 1.0}")
    for key in ("rough", "walls", "water", "branches", "ladders"):
        if out[key]:
            print(f"{key}:")
            print("\n".join(out[key]))
    print("start: {mode: stand, position: [0, 0], yaw: 0}")
    print(f"--from 0,0 --to {length - 0.5:.2f},0", file=sys.stderr)


if __name__ == "__main__":
    main()
