#!/usr/bin/env bash
# Fuzzes the file readers (Gmsh, VTU, Medit) and the boundary readers with the triangulators behind
# them (`evomesh mesh FILE`: tests/fuzz/fuzz_boundary.cpp), and valid meshes structurally mutated
# through info, refine and move (tests/fuzz/fuzz_structure.cpp) with libFuzzer, ASan and UBSan.
#
#   scripts/fuzz.sh [TARGET...]     TARGET: gmsh, vtu, medit, boundary, structure (default: all five)
#
# Configures its own build directory (build-fuzz, or EVOMESH_FUZZ_BUILD_DIR) with clang and
# -DEVOMESH_FUZZ=ON, builds fuzz_gmsh, fuzz_vtu, fuzz_medit, fuzz_boundary and fuzz_structure, and runs
# each for FUZZ_SECONDS seconds (default 60), seeded from tests/data/io (structure: the Gmsh meshes of
# tests/data/io, tests/data/core2d and tests/data/core3d of at most 64 KiB, its longest input). The
# growing corpus stays in BUILD/corpus/TARGET between runs; crashes, leaks, timeouts and out-of-memory
# inputs go to BUILD/artifacts/TARGET/ and the log to BUILD/logs/TARGET.log. Exits 1 when any target
# found a problem (the log and the input are named), 2 on bad usage. Installs clang and
# libclang-rt-14-dev with apt-get when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD_DIR=${EVOMESH_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
SECONDS_EACH=${FUZZ_SECONDS:-60}
JOBS=${FUZZ_BUILD_JOBS:-$(nproc 2>/dev/null || echo 2)}

case "$SECONDS_EACH" in '' | *[!0-9]*) echo "fuzz: FUZZ_SECONDS must be a whole number of seconds" >&2; exit 2 ;; esac
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(gmsh vtu medit boundary structure)
for t in "${TARGETS[@]}"; do
  case "$t" in gmsh | vtu | medit | boundary | structure) ;; *) echo "fuzz: unknown target '$t' (gmsh, vtu, medit, boundary, structure)" >&2; exit 2 ;; esac
done

install_packages() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "fuzz: installing missing Debian packages: ${missing[*]}" >&2
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then sudo=(sudo); else
      echo "fuzz: packages missing (${missing[*]}) and neither root nor sudo is available" >&2; exit 1
    fi
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

install_packages clang libclang-rt-14-dev cmake ninja-build libopenmesh-dev libeigen3-dev catch2 libgmp-dev

generator=()
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
cmake -S "$ROOT" -B "$BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DEVOMESH_FUZZ=ON \
  -DEVOMESH_BUILD_APPS=OFF -DEVOMESH_BUILD_VIEWER=OFF -DEVOMESH_BUILD_EXAMPLES=OFF -DEVOMESH_BUILD_BENCH=OFF >/dev/null
BUILD_TARGETS=()
for t in "${TARGETS[@]}"; do BUILD_TARGETS+=("fuzz_$t"); done
cmake --build "$BUILD_DIR" -j "$JOBS" --target "${BUILD_TARGETS[@]}"

declare -A SEEDS=([gmsh]="*.msh" [vtu]="*.vtu" [medit]="*.mesh")
# The boundary target's seeds: its files with the kind byte in front (0 .poly, 1 .smesh, 2 .stl,
# 3 .msh, 4 .mesh: tests/fuzz/fuzz_boundary.cpp).
boundary_seeds() {
  local f kind
  for f in "$ROOT"/tests/data/io/boundary/* "$ROOT"/tests/data/apps/mesh/*.msh "$ROOT"/tests/data/apps/mesh/*.stl; do
    case "$f" in *.poly) kind='\x00' ;; *.smesh) kind='\x01' ;; *.stl) kind='\x02' ;; *.msh) kind='\x03' ;; *.mesh) kind='\x04' ;; *) continue ;; esac
    { printf "$kind"; cat "$f"; } >"$1/$(basename "$f")"
  done
}
# The structure target's seeds: valid Gmsh meshes that fit in its longest input (a longer one would be
# cut, and no longer parse).
structure_seeds() {
  local f
  for f in "$ROOT"/tests/data/io/*.msh "$ROOT"/tests/data/core2d/*.msh "$ROOT"/tests/data/core3d/*.msh; do
    [ -f "$f" ] && [ "$(wc -c <"$f")" -le 65536 ] && cp -f "$f" "$1/$(basename "$(dirname "$f")")_$(basename "$f")"
  done
  return 0
}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=()
for t in "${TARGETS[@]}"; do
  corpus=$BUILD_DIR/corpus/$t seeds=$BUILD_DIR/seeds/$t artifacts=$BUILD_DIR/artifacts/$t log=$BUILD_DIR/logs/$t.log
  mkdir -p "$corpus" "$seeds" "$artifacts" "$(dirname "$log")"
  # shellcheck disable=SC2086  # the glob is meant to expand
  case "$t" in
    boundary) boundary_seeds "$seeds" ;;
    structure) structure_seeds "$seeds" ;;
    *) cp -f "$ROOT"/tests/data/io/${SEEDS[$t]} "$seeds"/ ;;
  esac
  max_len=16384
  [ "$t" = structure ] && max_len=65536  # whole meshes, not fragments of syntax
  echo "fuzz: $t for ${SECONDS_EACH} s (corpus $corpus, log $log)"
  status=0
  dict=()
  [ -f "$ROOT/tests/fuzz/$t.dict" ] && dict=(-dict="$ROOT/tests/fuzz/$t.dict")
  "$BUILD_DIR/tests/fuzz/fuzz_$t" "$corpus" "$seeds" "${dict[@]}" \
    -max_total_time="$SECONDS_EACH" -timeout=25 -rss_limit_mb=2048 -max_len="$max_len" \
    -artifact_prefix="$artifacts/" -print_final_stats=1 >"$log" 2>&1 || status=$?
  grep -E '^(Done [0-9]+ runs|stat::new_units_added|stat::peak_rss_mb)' "$log" | sed "s/^/fuzz: $t: /" || true
  if [ "$status" -ne 0 ]; then
    failed+=("$t")
    echo "fuzz: $t FOUND A PROBLEM (exit $status); see $log" >&2
    grep -E '^(==[0-9]+==ERROR|SUMMARY|fuzz oracle failed|.*runtime error)' "$log" | head -5 >&2 || true
    grep -E 'Test unit written to' "$log" | sed 's/^/fuzz: /' >&2 || true
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: problems found by: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: no problem found in ${SECONDS_EACH} s per target (${TARGETS[*]})"
