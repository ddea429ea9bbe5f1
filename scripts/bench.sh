#!/usr/bin/env bash
# The benchmarks (./run bench [--quick]): installs what is missing (the build packages and the peers:
# CGAL libcgal-dev libgmp-dev libmpfr-dev libboost-dev, TetGen libtet1.5-dev; apt-get as root or
# through sudo), configures build-bench/ (Release, EVOMESH_BENCH_PEERS=ON, only the libraries and the
# bench targets), builds bench_evomesh, bench_cgal and bench_tetgen, runs every workload
# (bench/run_bench.py: one process per workload and tool), prints the table and writes
# out/bench/results.json, summary.json and table.txt.
# Exits 0 whenever it completes, whatever the numbers: benchmarks are not tests.
#   --quick          one run per workload, no warm-up, smaller sizes (a few minutes)
#   --only W1,W3,..  a subset (W1 W2 W3 W4 W5 W6 scaling)
# Environment: EVOMESH_BENCH_DIR (default build-bench), EVOMESH_BENCH_OUT (default out/bench),
#   EVOMESH_BENCH_ELASTIC_SIZE (the H of the elastic W4 run, default 0.006),
#   EVOMESH_BENCH_W4_RUNS (default 3: the median of 3 after a warm-up), EVOMESH_BENCH_W4_TIMEOUT (900 s).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD_DIR=${EVOMESH_BENCH_DIR:-$ROOT/build-bench}
OUT_DIR=${EVOMESH_BENCH_OUT:-$ROOT/out/bench}
JOBS=$(nproc 2>/dev/null || echo 2)

PACKAGES=(cmake g++ pkg-config ninja-build libopenmesh-dev libeigen3-dev python3 zlib1g-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libtet1.5-dev)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bench: installing missing Debian packages: ${missing[*]}" >&2
  sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then sudo=(sudo); else
      echo "bench: packages missing (${missing[*]}) and neither root nor sudo is available" >&2; exit 1
    fi
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

generator=()
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
cmake -S "$ROOT" -B "$BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DEVOMESH_BUILD_BENCH=ON -DEVOMESH_BENCH_PEERS=ON \
  -DEVOMESH_BUILD_TESTS=OFF -DEVOMESH_BUILD_VIEWER=OFF -DEVOMESH_BUILD_EXAMPLES=OFF -DEVOMESH_BUILD_APPS=ON >/dev/null
targets=(bench_evomesh evomesh)  # the command: the memory budget of every command (bench/memory_budget.py)
for peer in bench_cgal bench_tetgen; do
  if grep -q "$peer" "$BUILD_DIR/build.ninja" "$BUILD_DIR/Makefile" 2>/dev/null; then targets+=("$peer"); fi
done
cmake --build "$BUILD_DIR" -j "$JOBS" --target "${targets[@]}"

# The numbers: never a failure status for slow results (run_bench.py reports failed workloads).
python3 "$ROOT/bench/run_bench.py" "$BUILD_DIR" "$OUT_DIR" "$@" || echo "bench: the driver stopped early (see above)" >&2
exit 0
