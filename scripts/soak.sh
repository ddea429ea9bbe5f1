#!/usr/bin/env bash
# The endurance soak (issue 24): long runs of the dynamic cycle, each checked for drift against its
# first cycle. Writes out/soak/results.json (one record per case: its drift figures, seconds and
# "ok") and prints a table; exits 1 when a case is outside a bound.
#
#   scripts/soak.sh [--quick]      EVOMESH: the binary (default build/apps/evomesh); SOAK_OUT: the folder
#                                  (default out/soak); SOAK_CASES, SOAK_CYCLES, SOAK_CYCLES_3D: a subset,
#                                  other cycle counts
#
# Cases (--quick: 300 cycles each):
#   ellipse-jacobi, ellipse-laplace, ellipse-elastic
#                 demo rotating-ellipse, 15 degrees per cycle, back and forth every 12 cycles (half a
#                 turn each way), 10000 cycles, with each movement scheme
#   naca0012      a NACA 0012 airfoil meshed by gmsh (scripts/naca0012.py: two splines in a box, four
#                 physical curves), pitched between 0 and 10 degrees about its quarter chord with
#                 `evomesh move`: 1 degree per cycle, back and forth every 10 cycles, 10000 cycles, with
#                 the paper's rho (--size-from boundary)
#   naca0012-input  the same with move's default rho, the input's grading carried with the vertices
#   naca0012-laplace, naca0012-elastic, naca0012-input-laplace, naca0012-input-elastic
#                 the two above with the Laplace and the elasticity scheme (the others: Jacobi)
#   sphere        demo sphere-in-box (3D), moved 0.1 per cycle (a solver's step: about one spacing of
#                 the sphere's 0.08) back and forth every 25 cycles, 1000 cycles
#   sphere-diameter  the same moved one diameter (0.5) per cycle, back and forth every 5 cycles
#   sphere-laplace, sphere-elastic  `sphere` with the Laplace and the elasticity scheme
# Bounds (scripts/soak_check.py): element count within 10% of the first cycle's, minimum angle at
# most 1 degree below the first cycle's (3D: minimum dihedral at most 2 degrees below), the body's
# area (3D: volume) within 1e-3 relative of the first cycle's, on average over the cycles at least 90%
# of the edges within [0.7, 1.4] of rho (the lowest cycle is reported), the resident set flat within
# 5% (its largest after the run's first tenth over its largest within it), every mesh valid. The
# smallest angle is compared with the first cycle's or evomesh's own floor, 30 degrees (3D: 10
# dihedral), when the input was better (scripts/soak_check.py). Measured here (2 cores, shared):
# each 2D case 2-5 minutes, the sphere 1000 cycles 2.3 minutes (moved a diameter: 8 minutes).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
EVOMESH=${EVOMESH:-$ROOT/build/apps/evomesh}
OUT=${SOAK_OUT:-$ROOT/out/soak}
QUICK=0
[ "${1:-}" = --quick ] && QUICK=1
if [ $QUICK -eq 1 ]; then N2=300; N3=300; EVERY=1; else N2=10000; N3=1000; EVERY=10; fi
N2=${SOAK_CYCLES:-$N2}; N3=${SOAK_CYCLES_3D:-$N3}  # overrides (SOAK_CASES: a subset of the cases)
CASES=${SOAK_CASES:-ellipse-jacobi ellipse-laplace ellipse-elastic naca0012 naca0012-input naca0012-laplace naca0012-elastic naca0012-input-laplace naca0012-input-elastic sphere sphere-diameter sphere-laplace sphere-elastic}
mkdir -p "$OUT"
[ -x "$EVOMESH" ] || { echo "soak: $EVOMESH is not built (./run soak builds it)" >&2; exit 1; }

timed() {  # timed NAME CMD...: runs CMD, writes OUT/NAME.seconds and OUT/NAME.command
  local name=$1; shift
  printf '%s\n' "$*" > "$OUT/$name.command"
  local start rc=0
  start=$(date +%s%N)
  "$@" > "$OUT/$name.log" 2>&1 || rc=$?
  awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f\n", (b - a) / 1e9 }' > "$OUT/$name.seconds"
  echo "$rc" > "$OUT/$name.rc"
  echo "soak: $name exited $rc after $(cat "$OUT/$name.seconds") s" >&2
}

for c in $CASES; do
  rm -f "$OUT/$c.json"
  case $c in
    ellipse-*)
      timed "$c" "$EVOMESH" demo rotating-ellipse --scheme "${c#ellipse-}" --cycles $N2 --angle 15 --back-and-forth 12 \
        --frames none --report-every $EVERY --report "$OUT/$c.json" --quiet ;;
    naca0012|naca0012-input|naca0012-laplace|naca0012-elastic|naca0012-input-laplace|naca0012-input-elastic)
      if [ ! -f "$OUT/naca0012.msh" ] || [ "$OUT/naca0012.msh" -ot "$ROOT/scripts/naca0012.py" ]; then
        python3 "$ROOT/scripts/naca0012.py" "$OUT/naca0012.geo"
        gmsh -2 -format msh41 "$OUT/naca0012.geo" -o "$OUT/naca0012.msh" > "$OUT/naca0012.gmsh.log" 2>&1
      fi
      # naca0012: the paper's rho (the boundary's spacing carried with it, Laplace inside);
      # naca0012-input: move's default, the input's grading carried with the vertices.
      sizes=(--size-from boundary)
      case $c in naca0012-input*) sizes=() ;; esac
      scheme=jacobi
      case $c in *-laplace) scheme=laplace ;; *-elastic) scheme=elastic ;; esac
      timed "$c" "$EVOMESH" move "$OUT/naca0012.msh" "$OUT/$c-moved.msh" --tag airfoil --rotate 10 --about 0.25,0 \
        --scheme $scheme --back-and-forth 10 --cycles $N2 "${sizes[@]}" --frames none --report-every $EVERY --report "$OUT/$c.json" --quiet ;;
    sphere|sphere-diameter|sphere-laplace|sphere-elastic)
      shift=(--shift 0.1 --back-and-forth 25)
      [ "$c" = sphere-diameter ] && shift=(--shift 0.5 --back-and-forth 5)
      scheme=jacobi
      case $c in sphere-laplace) scheme=laplace ;; sphere-elastic) scheme=elastic ;; esac
      timed "$c" "$EVOMESH" demo sphere-in-box --scheme $scheme --cycles $N3 "${shift[@]}" --frames none --report-every $EVERY \
        --report "$OUT/$c.json" --quiet ;;
    *) echo "soak: unknown case $c" >&2; exit 2 ;;
  esac
done
python3 "$ROOT/scripts/soak_check.py" "$OUT" $CASES
