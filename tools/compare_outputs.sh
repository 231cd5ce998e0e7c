#!/usr/bin/env bash
# Compare what two postgrasp binaries write for the same inputs, file by file.
# Used to show that a refactoring changes no output:
#
#     git worktree add /tmp/old dab20ee && (cd /tmp/old && cargo build --release)
#     cargo build --release
#     tools/compare_outputs.sh /tmp/old/target/release/postgrasp target/release/postgrasp
#
# Runs, with each binary: evaluate (gravity on and off), pareto on the three
# tasks with the paper's grasps and the dense set, pareto on the example
# candidate file, sweep, reach, robust (with claims), simulate (one run, with
# its step log), dynamics on the three example state tables, and pareto,
# robust and sweep split into shards and merged. Per-step simulation CSVs of
# the sweep (sim/) are left out: they are opt-in (--step-logs) since issue 11.
# Files only the new binary writes are listed as new. Exit 0 when every file of
# the old output is byte-identical.
#
# Renames: a file NAME of the old output that the new binary writes as NEW is
# compared with it when RENAMES names a file of lines `OLD_PATH NEW_PATH`
# (paths relative to the output folder): RENAMES=file tools/compare_outputs.sh A B
# ADDED_FIELDS=label: JSON keys or CSV columns the new binary adds (and only
# those) are a stated difference, not a failure. KEEP=1 keeps the outputs.
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1
new=$2
work=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
run() {
  local bin=$1 out=$2
  "$bin" evaluate --quiet --out "$out/evaluate"
  "$bin" evaluate --quiet --gravity off --out "$out/evaluate_g0"
  for t in 1 2 3; do
    "$bin" pareto --quiet --task tasks/task$t.toml --out "$out/pareto_paper"
    "$bin" pareto --quiet --grasps dense --task tasks/task$t.toml --out "$out/pareto_dense"
  done
  "$bin" pareto --quiet --grasps scenes/example_candidates.csv --task tasks/task1.toml --out "$out/pareto_file"
  "$bin" sweep --quiet --out "$out/sweep"
  "$bin" reach --quiet > "$out/reach.txt"
  rm -rf "$out/sweep/sim"
  local vary=(--vary object.mass=0.1,object.position=0.01)
  "$bin" robust --quiet --samples 4 "${vary[@]}" --claims tasks/paper_claims.toml --out "$out/robust"
  # What simulate prints, with the output folder (which differs between the two runs) as OUT.
  "$bin" simulate --task tasks/task2.toml --grasp 6 --step-logs --out "$out/simulate" | sed "s|$out|OUT|g" > "$out/simulate.txt"
  mkdir -p "$out/dynamics"
  "$bin" dynamics --arm left --input examples/states/baxter_left.csv --output "$out/dynamics/baxter.csv" 2>/dev/null
  "$bin" dynamics --urdf urdf/panda.urdf --tip panda_hand_tcp --input examples/states/panda.csv --output "$out/dynamics/panda.csv" 2>/dev/null
  "$bin" dynamics --urdf urdf/ur5.urdf --tip tool0 --input examples/states/ur5.csv --output "$out/dynamics/ur5.csv" 2>/dev/null
  for k in 1 2 3; do
    "$bin" pareto --quiet --grasps dense --task tasks/task2.toml --shard $k/3 --out "$out/shards/pareto$k"
    "$bin" robust --quiet --samples 4 "${vary[@]}" --shard $k/3 --out "$out/shards/robust$k"
    "$bin" sweep --quiet --no-record --task tasks/task1.toml --shard $k/3 --out "$out/shards/sweep$k"
  done
  for study in pareto robust sweep; do
    "$bin" merge --quiet "$out/shards/${study}1" "$out/shards/${study}2" "$out/shards/${study}3" --out "$out/merged_$study"
  done
  # Shard files embed the binary's request encoding and digests; the merged results are what must agree.
  rm -rf "$out/shards"
}
run "$old" "$work/old"
run "$new" "$work/new"
# Empty directories do not count (old versions created some that stay empty).
find "$work" -type d -empty -delete
(cd "$work/old" && find . -type f | sort) > "$work/old.list"
(cd "$work/new" && find . -type f | sort) > "$work/new.list"
# Files the new binary adds are listed (new outputs); files it no longer writes are a failure.
comm -13 "$work/old.list" "$work/new.list" | sed 's/^/new: /'
missing=$(comm -23 "$work/old.list" "$work/new.list")
if [ -n "$missing" ]; then
  echo "the new binary no longer writes:" >&2
  echo "$missing" >&2
  exit 1
fi
differ=0
if [ -n "${RENAMES:-}" ]; then
  while read -r from to; do
    [ -z "$from" ] && continue
    if [ -f "$work/old/$from" ] && [ -f "$work/new/$to" ]; then
      mkdir -p "$(dirname "$work/new/$from")"
      mv "$work/new/$to" "$work/new/$from"
      echo "renamed: $from -> $to"
    fi
  done < "$RENAMES"
  (cd "$work/new" && find . -type f | sort) > "$work/new.list"
fi
# ADDED_FIELDS=a,b: a JSON or CSV file that differs only by these keys or
# columns, which the old file lacks, counts as the same (a stated addition).
same_but_added() {
  [ -n "${ADDED_FIELDS:-}" ] || return 1
  python3 - "$1" "$2" "$ADDED_FIELDS" <<'PY'
import csv, json, sys
old, new, added = sys.argv[1], sys.argv[2], set(sys.argv[3].split(","))
def strip(o, n):
    if isinstance(n, dict):
        keep = {k: v for k, v in n.items() if not (k in added and not (isinstance(o, dict) and k in o))}
        return {k: strip(o.get(k) if isinstance(o, dict) else None, v) for k, v in keep.items()}
    if isinstance(n, list):
        return [strip(o[i] if isinstance(o, list) and i < len(o) else None, v) for i, v in enumerate(n)]
    return n
if old.endswith(".json"):
    a, b = json.load(open(old)), json.load(open(new))
    sys.exit(0 if strip(a, b) == a else 1)
if old.endswith(".csv"):
    a, b = list(csv.reader(open(old))), list(csv.reader(open(new)))
    drop = [i for i, h in enumerate(b[0]) if h in added and h not in a[0]] if b else []
    b = [[c for i, c in enumerate(r) if i not in drop] for r in b]
    sys.exit(0 if a == b else 1)
sys.exit(1)
PY
}
added=0
while read -r f; do
  if ! cmp -s "$work/old/$f" "$work/new/$f"; then
    if same_but_added "$work/old/$f" "$work/new/$f"; then
      echo "same but for the added $ADDED_FIELDS: $f"
      added=$((added + 1))
    else
      echo "differs: $f"
      differ=1
    fi
  fi
done < "$work/old.list"
n=$(wc -l < "$work/old.list")
if [ "$differ" -eq 0 ]; then
  if [ "$added" -eq 0 ]; then
    echo "all $n files byte-identical"
  else
    echo "$((n - added)) of $n files byte-identical, $added differ only by the added fields ${ADDED_FIELDS}"
  fi
fi
exit "$differ"
