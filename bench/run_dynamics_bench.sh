#!/usr/bin/env bash
# Runs bench_dynamics (median of repetitions) and prints markdown tables: per robot, nv, and per
# kernel marmot µs, MuJoCo µs and the ratio MuJoCo / marmot (> 1: marmot is faster).
# Times are CPU time per call (not wall time: on a shared machine a descheduled thread would
# count), medians over repetitions run in random interleaved order so drifts hit both libraries.
#
# usage: bench/run_dynamics_bench.sh [BUILD_DIR] [extra benchmark flags...]
#   BUILD_DIR defaults to build-bench beside this script's parent; REPETITIONS (default 7) and
#   MIN_TIME (default 0.1 s per repetition) can be set in the environment. The raw JSON is kept in
#   $BUILD_DIR/bench/bench_dynamics.json.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build_dir="${1:-$here/../build-bench}"
shift || true
exe="$build_dir/bench/bench_dynamics"
[[ -x "$exe" ]] || { echo "run_dynamics_bench.sh: $exe not found; build the bench_dynamics target first" >&2; exit 1; }
json="$build_dir/bench/bench_dynamics.json"

"$exe" --benchmark_repetitions="${REPETITIONS:-7}" --benchmark_report_aggregates_only=true \
  --benchmark_min_time="${MIN_TIME:-0.1}" --benchmark_enable_random_interleaving=true --benchmark_out="$json" --benchmark_out_format=json \
  "$@" >/dev/null

python3 - "$json" <<'PY'
import json, sys

runs = json.load(open(sys.argv[1]))["benchmarks"]
median = {}  # (kernel, library, robot) -> µs
nv = {}
for r in runs:
    if r.get("aggregate_name") != "median":
        continue
    kernel, library, robot = r["run_name"].split("/")
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[r["time_unit"]]
    median[(kernel, library, robot)] = r["cpu_time"] * scale
    nv[robot] = int(r.get("nv", 0))
robots = [r for r in ["ur5_robot", "panda", "solo12", "anymal", "talos_reduced"] if r in nv]
robots += [r for r in nv if r not in robots]

def fmt(x):
    return "–" if x is None else (f"{x:.3g}" if x < 10 else f"{x:.1f}")

def table(title, mujoco, kernels, marmot="marmot"):
    print(f"\n{title}\n")
    head = "| robot | nv |" + "".join(f" {k} {marmot} µs | {k} {mujoco} µs | {k} ratio |" for k in kernels)
    print(head)
    print("|---|---|" + "---|---|---|" * len(kernels))
    for robot in robots:
        row = f"| {robot} | {nv[robot]} |"
        for k in kernels:
            a, b = median.get((k, marmot, robot)), median.get((k, mujoco, robot))
            ratio = f"{b / a:.2f}" if a and b else "–"
            row += f" {fmt(a)} | {fmt(b)} | {ratio} |"
        print(row)

kernels = ["fk", "jacobians", "rnea", "crba", "aba"]
table("marmot vs MuJoCo with fixed links fused (fusestatic=true: as many bodies as marmot; "
      "ratio = MuJoCo / marmot, > 1 means marmot is faster)", "mujoco_fused", kernels)
table("marmot vs MuJoCo on the oracle model as loaded (fusestatic=false: one body per URDF link)",
      "mujoco", kernels)

print("\nMuJoCo variants (µs, median): jacobians_jacbody = + mj_jacBody for every body; "
      "crba_sparse = without mj_fullM; aba_mj_forward = whole mj_forward\n")
variants = ["jacobians_jacbody", "crba_sparse", "aba_mj_forward"]
print("| robot | " + " | ".join(f"{v} ({lib})" for lib in ["mujoco_fused", "mujoco"] for v in variants) + " |")
print("|---|" + "---|" * (2 * len(variants)))
for robot in robots:
    print(f"| {robot} | " + " | ".join(fmt(median.get((v, lib, robot))) for lib in ["mujoco_fused", "mujoco"]
                                       for v in variants) + " |")

print("\nmarmot on Jets (ceres::Jet<double, 8>, 8 seeded derivative directions), µs, median; "
      "ratio = Jet / double\n")
jet_kernels = ["rnea", "crba", "aba"]
print("| robot | nv |" + "".join(f" {k} Jet µs | {k} Jet/double |" for k in jet_kernels))
print("|---|---|" + "---|---|" * len(jet_kernels))
for robot in robots:
    row = f"| {robot} | {nv[robot]} |"
    for k in jet_kernels:
        j, d = median.get((k, "marmot_jet", robot)), median.get((k, "marmot", robot))
        row += f" {fmt(j)} | {f'{j / d:.0f}' if j and d else '–'} |"
    print(row)
PY
