#!/usr/bin/env python3
# Wall clock of `mloco plan ... --time-budget B` against B (docs/planner.md): external (process start
# to exit) and the command's own (JSON planning_time, from after argument parsing).
# Usage: scripts/planner/time_budget.py MLOCO
import json, os, statistics, subprocess, sys, time
mloco = sys.argv[1]
HERE = os.path.dirname(os.path.abspath(__file__)) + "/"
M = "/work/shared/benchmarks/movingai/"
cases = {
    "w150 world (2.25 M cells)": ["--world", HERE + "w150.yaml", "--from", "1,1", "--to", "140,140"],
    "random512 default modes": ["--map", M + "random512-10-0.map", "--from", "10.5,20.5", "--to", "500.5,480.5"],
    "maze512 walker": ["--map", M + "maze512-1-0.map", "--modes", HERE + "walker_modes.yaml", "--from", "497.5,422.5", "--to", "467.5,467.5"]  # the .scen file's last scenario (optimum 4787),
}
for name, args in cases.items():
    for budget in (0.02, 0.05, 0.1):
        ext, own, status = [], [], set()
        for _ in range(5):
            t = time.monotonic()
            p = subprocess.run([mloco, "plan", *args, "--time-budget", str(budget), "--json"], capture_output=True, text=True)
            ext.append(time.monotonic() - t)
            try:
                j = json.loads(p.stdout); own.append(j.get("planning_time", float("nan"))); status.add(j["status"])
            except Exception:
                status.add("rc%d:%s" % (p.returncode, p.stderr[:60]))
        own_text = (f"own over budget median {1e3*(statistics.median(own)-budget):6.1f} ms max {1e3*(max(own)-budget):6.1f} ms"
                    if own else "no JSON answer")
        print(f"{name:28s} budget {budget:5.3f}: external over budget median {1e3*(statistics.median(ext)-budget):6.1f} ms max {1e3*(max(ext)-budget):6.1f} ms;"
              f" {own_text}; {sorted(status)}")
print("load", os.getloadavg())
