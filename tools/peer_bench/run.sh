#!/usr/bin/env bash
# Peer benchmarks, run by hand (not in CI): postgrasp's criterion benches beside
# Pinocchio 4.1 (C++) and MuJoCo 4.1 (C) on the same Baxter left arm + 0.4 kg box,
# all pinned to one core in one go, one statistic (the median) on every side.
#
#   pip install pin mujoco cmeel-eigen cmeel-urdfdom-headers   # once
#   tools/peer_bench/run.sh [CORE]                             # default core 0
#
# Prints a Markdown ratio table (postgrasp / peer; below 1 means postgrasp is
# faster) and writes it to target/peer_bench/table.md.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
core="${1:-0}"
out="$root/target/peer_bench"
mkdir -p "$out"
pin() { taskset -c "$core" "$@"; }

site="$(python3 -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
cmeel="$site/cmeel.prefix"
mj="$(python3 -c 'import mujoco, os; print(os.path.dirname(mujoco.__file__))')"
mjlib="$(cd "$mj" && ls libmujoco.so.* 2>/dev/null | head -1)"
if [ ! -d "$cmeel/include/pinocchio" ] || [ ! -d "$cmeel/include/eigen3" ] || [ -z "$mjlib" ]; then
  echo "peer_bench: need the pin, cmeel-eigen, cmeel-urdfdom-headers and mujoco wheels:" >&2
  echo "  pip install pin mujoco cmeel-eigen cmeel-urdfdom-headers" >&2
  exit 2
fi

echo "== building the peers" >&2
python3 "$here/model.py" "$root/urdf/baxter.urdf" "$out/baxter_left_arm.xml"
gcc -O2 -o "$out/mujoco_bench" "$here/mujoco_bench.c" -I"$mj/include" -L"$mj" -l:"$mjlib" -Wl,-rpath,"$mj" -lm
g++ -O3 -DNDEBUG -std=c++17 -o "$out/pinocchio_bench" "$here/pinocchio_bench.cpp" \
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
  -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_WITH_URDFDOM \
  -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 \
  -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0 \
  -I"$cmeel/include" -I"$cmeel/include/eigen3" -I"$cmeel/include/urdfdom_headers" \
  -L"$cmeel/lib" -lpinocchio_default -lpinocchio_parsers -lurdfdom_model -Wl,-rpath,"$cmeel/lib"

echo "== building postgrasp's benches" >&2
(cd "$root" && cargo bench --no-run --bench dynamics --bench simulation --bench candidates >&2)

echo "== running (core $core)" >&2
pin "$out/pinocchio_bench" "$root/urdf/baxter.urdf" | tee "$out/pinocchio.txt" >&2
pin "$out/mujoco_bench" "$out/baxter_left_arm.xml" | tee "$out/mujoco.txt" >&2
crit=(--warm-up-time 2 --measurement-time 5 --noplot)
(cd "$root" && pin cargo bench --bench dynamics -- "${crit[@]}" >&2)
(cd "$root" && pin cargo bench --bench simulation -- "${crit[@]}" step_with_computed_torque >&2)
# Candidates are a throughput over all cores (rayon), as their target is stated: not pinned.
(cd "$root" && cargo bench --bench candidates -- "${crit[@]}" >&2)

python3 - "$root/target/criterion" "$out" <<'EOF' | tee "$out/table.md"
import json, os, subprocess, sys
crit, out = sys.argv[1], sys.argv[2]
def peer(name):
    vals = {}
    for line in open(os.path.join(out, name)):
        k, v = line.split(None, 1)
        vals[k] = v.strip()
    return vals
def median_ns(group, bench):
    with open(os.path.join(crit, group, bench, "new", "estimates.json")) as f:
        return json.load(f)["median"]["point_estimate"]
def show(ns):
    return f"{ns / 1000:.2f} µs" if ns >= 1000 else f"{ns:.0f} ns"
pin, mj = peer("pinocchio.txt"), peer("mujoco.txt")
rows = [
    ("forward kinematics", ("baxter_left_arm", "forward_kinematics"), "Pinocchio forwardKinematics", float(pin["pinocchio_forward_kinematics_ns"])),
    ("RNEA", ("baxter_left_arm", "rnea"), "Pinocchio rnea", float(pin["pinocchio_rnea_ns"])),
    ("CRBA (full M)", ("baxter_left_arm", "crba"), "Pinocchio crba + lower fill", float(pin["pinocchio_crba_ns"])),
    ("frame Jacobian (with FK)", ("baxter_left_arm", "frame_jacobian"), "Pinocchio computeFrameJacobian", float(pin["pinocchio_frame_jacobian_ns"])),
    ("metric bundle per waypoint", ("baxter_left_arm", "waypoint_scalars"), "Pinocchio same sequence", float(pin["pinocchio_bundle_ns"])),
    ("control step: computed torque + step", ("simulation", "step_with_computed_torque_arm_and_object"), "MuJoCo mj_inverse + mj_step, dt 1 ms", float(mj["mujoco_step_with_computed_torque_ns"])),
]
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
date = subprocess.run(["date", "-u", "+%Y-%m-%d"], capture_output=True, text=True).stdout.strip()
print(f"Measured {date} on {cpu}, one core; medians on every side. "
      f"Pinocchio {pin.get('pinocchio_version', '4.1')}, MuJoCo {mj.get('mujoco_version', '?')}.\n")
print("| operation | postgrasp | peer | peer time | ratio |")
print("|---|---|---|---|---|")
for name, (g, b), peer_name, peer_ns in rows:
    ours = median_ns(g, b)
    print(f"| {name} | {show(ours)} | {peer_name} | {show(peer_ns)} | {ours / peer_ns:.2f}x |")
print()
for integ, label in (("rk4", "reference (RK4)"), ("taylor", "screening (Taylor)")):
    try:
        ns = median_ns("candidates", integ)
    except FileNotFoundError:
        continue
    print(f"- candidates, {label} integrator, all {os.cpu_count()} cores: {92 / (ns * 1e-9):.0f}/s (92 per iteration, median {ns / 1e6:.1f} ms)")
EOF
