#!/usr/bin/env bash
# Executes every teaching notebook headless and writes it as HTML, with its outputs, to
# out/notebooks/ (or $1). The notebooks use the Python module `evomesh` of the build tree
# ${EVOMESH_BUILD_DIR:-build}/python (the target _evomesh; `./run build` makes it), put first on
# PYTHONPATH here. Exits non-zero as soon as a notebook fails (a cell raises).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(dirname "$HERE")
OUT=${1:-$ROOT/out/notebooks}
BUILD=${EVOMESH_BUILD_DIR:-$ROOT/build}
if [ ! -f "$BUILD/python/evomesh/__init__.py" ]; then
  echo "notebooks: no Python module in $BUILD/python (build it: ./run build, or set EVOMESH_BUILD_DIR)" >&2
  exit 1
fi
mkdir -p "$OUT"
export PYTHONPATH="$BUILD/python${PYTHONPATH:+:$PYTHONPATH}"
export PATH=/usr/bin:$PATH PYDEVD_DISABLE_FILE_VALIDATION=1 MPLBACKEND=agg PYTHONDONTWRITEBYTECODE=1
for nb in "$HERE"/[0-9][0-9]-*.ipynb; do
  echo "notebooks: $(basename "$nb")" >&2
  jupyter nbconvert --to html --execute --ExecutePreprocessor.kernel_name=python3 \
    --ExecutePreprocessor.timeout=600 "$nb" --output-dir "$OUT" --log-level=WARN
done
echo "notebooks: HTML in $OUT" >&2
