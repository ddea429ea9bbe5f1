#!/usr/bin/env python3
"""The memory budget of every command (issue 24): each command of `evomesh` run once on a mesh of about
1e6 triangles and one of about 1e6 tetrahedra, in its own process, its peak resident set (ru_maxrss of
that child, os.wait4) less the resident set of `evomesh --version` (the program and its libraries),
over the larger of the input's and the output's element counts: bytes per triangle and per
tetrahedron at peak, file reading and writing included.

usage: memory_budget.py EVOMESH OUT_DIR [--quick]      (--quick: about 1e5 elements each)
Writes OUT_DIR/memory.json (one record per command and dimension) and prints a table. The bench
driver (bench/run_bench.py, workload `memory`) calls it; so can a user, with the Release command.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

evomesh, out = os.path.abspath(sys.argv[1]), sys.argv[2]
quick = "--quick" in sys.argv
os.makedirs(out, exist_ok=True)
# Sizes: the square at H has ~2.25 / H^2 triangles (1.16e6 at 0.0015), the box ~0.105 / H^3
# tetrahedra (1.05e6 at 0.022).
H2, H3 = (0.0047, 0.047) if quick else (0.0015, 0.022)


def peak(words, cwd):
    """Runs evomesh WORDS; returns (exit status, peak RSS in bytes, seconds)."""
    t0 = time.time()
    with tempfile.TemporaryFile() as err:
        p = subprocess.Popen([evomesh] + words, cwd=cwd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        if p.returncode != 0:
            err.seek(0)
            raise RuntimeError(f"evomesh {' '.join(words)} exited {p.returncode}: {err.read().decode(errors='replace').strip()[-300:]}")
    return usage.ru_maxrss * 1024, time.time() - t0


def elements(path, cwd):
    p = subprocess.run([evomesh, "info", path, "--json", "--quiet"], cwd=cwd, capture_output=True, text=True, check=True)
    return json.loads(p.stdout)["elements"]


records = []
with tempfile.TemporaryDirectory(prefix="evomesh-memory-") as work:
    base, _ = peak(["--version"], work)
    peak(["mesh", "square", "in2.msh", "--size", str(H2), "--binary", "--quiet"], work)
    peak(["mesh", "box", "in3.msh", "--size", str(H3), "--binary", "--quiet"], work)
    # A boundary of segments for `mesh FILE`: the square's 4 sides as Triangle's .poly.
    with open(os.path.join(work, "square.poly"), "w") as f:
        f.write("4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 1\n1 1 2 1\n2 2 3 2\n3 3 4 3\n4 4 1 4\n0\n")
    cases = {
        2: [("info", ["info", "in2.msh", "--json"], None),
            ("convert", ["convert", "in2.msh", "out.vtu"], "out.vtu"),
            ("mesh", ["mesh", "square", "out.msh", "--size", str(H2)], "out.msh"),
            ("mesh FILE", ["mesh", "square.poly", "out.msh", "--size", str(H2)], "out.msh"),
            ("refine", ["refine", "in2.msh", "out.msh", "--size", str(H2 / 1.2)], "out.msh"),
            ("coarsen", ["coarsen", "in2.msh", "out.msh", "--size", str(2 * H2)], None),
            ("swap", ["swap", "in2.msh", "out.msh"], None),
            ("move", ["move", "in2.msh", "out.msh", "--tag", "2", "--translate", "0.05,0", "--cycles", "1", "--frames", "none"], "out.msh")],
        3: [("info", ["info", "in3.msh", "--json"], None),
            ("convert", ["convert", "in3.msh", "out.vtu"], "out.vtu"),
            ("mesh", ["mesh", "box", "out.msh", "--size", str(H3)], "out.msh"),
            ("refine", ["refine", "in3.msh", "out.msh", "--size", str(H3 / 1.2)], "out.msh"),
            ("coarsen", ["coarsen", "in3.msh", "out.msh", "--size", str(2 * H3)], None),
            ("swap", ["swap", "in3.msh", "out.msh"], None),
            ("move", ["move", "in3.msh", "out.msh", "--tag", "2", "--translate", "0.05,0,0", "--cycles", "1", "--frames", "none"], "out.msh")],
    }
    for dim, runs in cases.items():
        n_in = elements(f"in{dim}.msh", work)
        for name, words, output in runs:
            try:
                rss, seconds = peak(words + ["--quiet"], work)
            except RuntimeError as e:
                print(f"memory: {name} {dim}D: {e}", file=sys.stderr)
                continue
            n = max(n_in if name != "mesh" and name != "mesh FILE" else 0, elements(output, work) if output else 0)
            records.append({"workload": "memory", "tool": "evomesh", "command": name, "dim": dim, "elements": n,
                            "seconds": round(seconds, 3), "peak_rss_mb": round(rss / 2**20, 1),
                            "bytes_per_element": round((rss - base) / n, 1)})
            print(f"memory: {name:<10} {dim}D {n:>9} elements  {rss / 2**20:8.1f} MB  {(rss - base) / n:7.1f} bytes/element  {seconds:6.1f} s",
                  flush=True)
with open(os.path.join(out, "memory.json"), "w") as fh:
    json.dump(records, fh, indent=1)
