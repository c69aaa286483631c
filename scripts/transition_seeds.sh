#!/usr/bin/env bash
# The 20-seed figures of docs/transitions.md: runs `mloco transition --vary` (mass x0.9-1.1,
# friction x0.6-1.2, start +-5 cm, +-10 deg by the seed) for seeds 1..N and summarises the JSON.
# Usage: scripts/transition_seeds.sh FROM TO [N] [extra mloco transition arguments...]
set -euo pipefail
from=$1 to=$2 n=${3:-20}
shift $(( $# < 3 ? $# : 3 ))
mloco=${MLOCO:-build/bin/mloco}
for seed in $(seq 1 "$n"); do
  "$mloco" transition --from "$from" --to "$to" --vary --seed "$seed" --json "$@" 2>/dev/null || true
done | EXTRA="$*" python3 -c '
import json, os, sys
text = sys.stdin.read()
dec = json.JSONDecoder(); i = 0; runs = []
while i < len(text):
    while i < len(text) and text[i].isspace(): i += 1
    if i >= len(text): break
    obj, i = dec.raw_decode(text, i); runs.append(obj)
ok = [r for r in runs if r["succeeded"]]
if not runs: sys.exit("no run printed its JSON (is the binary there?)")
print("%s -> %s %s: %d/%d succeeded, fell %d" % (runs[0]["from"], runs[0]["to"], os.environ["EXTRA"], len(ok),
      len(runs), sum(r["fell"] for r in runs)))
if ok:
    d = sorted(r["duration"] for r in ok)
    print("duration [s]: mean %.2f, max %.2f" % (sum(d) / len(d), d[-1]))
print("max_torque_ratio: %.3f, max_speed_ratio: %.3f, max_desired_rate_ratio: %.3f" % (max(r["max_torque_ratio"] for r in runs),
      max(r["max_speed_ratio"] for r in runs), max(r["max_desired_rate_ratio"] for r in runs)))
rtf = [r["real_time_factor"] for r in runs]
print("real-time factor: mean %.1f" % (sum(rtf) / len(rtf)))
if "then_ok" in runs[0]:
    print("then %s: %d/%d ok" % (runs[0]["then_mode"], sum(r.get("then_ok", False) for r in runs), len(runs)))
for r in runs:
    if not r["succeeded"] or ("then_ok" in r and not r["then_ok"]):
        print("  seed %d: %s %s" % (r["seed"], r["message"], r.get("then_message", "")))
'
