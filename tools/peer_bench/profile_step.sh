#!/usr/bin/env bash
# Where a simulation step's time goes: perf on the criterion step benchmark
# (computed torque + rapier step, arm + held object + table), pinned to one
# core, self time per function, the heaviest first. Run by hand (needs perf).
#
#   tools/peer_bench/profile_step.sh [CORE]
set -euo pipefail
cd "$(dirname "$0")/../.."
core="${1:-0}"
bench=$(cargo bench --no-run --bench simulation 2>&1 | sed -n 's/.*(\(target\/[^)]*\)).*/\1/p' | tail -1)
out=target/peer_bench
mkdir -p "$out"
taskset -c "$core" perf record -q -F 1999 -g -o "$out/step.perf" "$bench" --bench --profile-time 6 step_with_computed_torque >/dev/null
perf report -i "$out/step.perf" --no-children --percent-limit 0.7 --stdio -g none 2>/dev/null |
  grep -E '^ +[0-9]' | awk '{pct=$1; $1=$2=$3=$4=""; sub(/^ +/, ""); printf "%7s  %s\n", pct, $0}'
