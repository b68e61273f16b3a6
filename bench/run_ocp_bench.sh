#!/usr/bin/env bash
# Runs bench_ocp once: cart-pole (RK4) at N = 50..800 with Ceres, NLopt SLSQP and Ipopt in one
# process, same solvers::Options for all; prints the markdown table of docs/benchmarks.md
# ("Optimal control: cart-pole") and the log-log slopes of time per iteration vs N.
#
# usage: bench/run_ocp_bench.sh [BUILD_DIR] [extra bench_ocp flags...]
#   BUILD_DIR defaults to build-bench beside this script's parent (build the bench_ocp target).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build_dir="${1:-$here/../build-bench}"
shift || true
exe="$build_dir/bench/bench_ocp"
[[ -x "$exe" ]] || { echo "run_ocp_bench.sh: $exe not found; build the bench_ocp target first" >&2; exit 1; }
exec "$exe" --problem cart-pole --integrator rk4 --sizes 50,100,200,400,800 --solvers ceres,nlopt,ipopt \
  --nlopt-budget 60 --tol-constraint 1e-6 --tol-optimality 1e-8 "$@"
