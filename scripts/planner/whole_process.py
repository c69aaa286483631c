#!/usr/bin/env python3
# Whole-process `mloco plan` on random512-10-0 (docs/planner.md): 20 scenarios spread over the file,
# one process each; wall clock per subprocess.run and the children's CPU (user + sys).
# Usage: scripts/planner/whole_process.py MLOCO [MODES]   (e.g. MODES = scripts/planner/walker_modes.yaml)
import os, resource, statistics, subprocess, sys, time
mloco = sys.argv[1]; extra = ["--modes", sys.argv[2]] if len(sys.argv) > 2 else []
M = "/work/shared/benchmarks/movingai/random512-10-0.map"
rows = [l.split("\t") for l in open(M + ".scen").read().splitlines()[1:]]
picked = [rows[(len(rows) - 1) * (k + 1) // 20] for k in range(20)]
wall, cpu, rcs = [], [], []
for r in picked:
    sx, sy, gx, gy = map(int, r[4:8])
    # movingAiCellCenter: x + 0.5, (height - 1 - y) + 0.5 at 1 m cells
    f = f"{sx + 0.5},{511 - sy + 0.5}"; t = f"{gx + 0.5},{511 - gy + 0.5}"
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN); t0 = time.monotonic()
    p = subprocess.run([mloco, "plan", "--map", M, *extra, "--from", f, "--to", t, "--json"], capture_output=True)
    wall.append(time.monotonic() - t0); c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu.append(c1.ru_utime - c0.ru_utime + c1.ru_stime - c0.ru_stime)
    rcs.append(p.returncode)
q = lambda v, p: sorted(v)[min(len(v) - 1, int(-(-p * len(v) // 1)) - 1)]
print(f"wall median {1e3*statistics.median(wall):.0f} ms p95 {1e3*q(wall,0.95):.0f} ms; CPU median {1e3*statistics.median(cpu):.0f} ms p95 {1e3*q(cpu,0.95):.0f} ms; load {os.getloadavg()[0]:.1f}; exit codes {sorted(set(rcs))} ({rcs.count(0)}/20 found)")
