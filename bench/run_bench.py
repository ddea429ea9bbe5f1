#!/usr/bin/env python3
"""The benchmark driver (scripts/bench.sh calls it): one process per workload and tool, so that
VmHWM is the workload's own peak; collects the JSON objects, prints the table, writes
OUT/results.json (the list of records), OUT/summary.json (ratios, the scaling fit) and
OUT/table.txt. Benchmarks, not tests: nothing is asserted, a failed workload is reported and skipped.

usage: run_bench.py BUILD_BENCH_DIR OUT_DIR [--quick] [--only W1,W2,...]   (W1 W2 W3 W4 W5 W6 W7 W8 W9 scaling read-vtu memory)
"""
import json
import math
import os
import subprocess
import sys
import time

build, out = sys.argv[1], sys.argv[2]
quick = "--quick" in sys.argv
only = None
if "--only" in sys.argv:
    only = set(sys.argv[sys.argv.index("--only") + 1].split(","))
EVO = os.path.join(build, "bench", "bench_evomesh")
CGAL = os.path.join(build, "bench", "bench_cgal")
TETGEN = os.path.join(build, "bench", "bench_tetgen")
have_cgal = os.path.exists(CGAL)
have_tetgen = os.path.exists(TETGEN)
os.makedirs(out, exist_ok=True)
TIMING = ["--runs", "1", "--no-warmup"] if quick else ["--runs", "3"]
# W4 at 1e6 triangles: one Jacobi cycle takes 80 s here (six rounds of move, coarsen, enrich), so the
# full run's median of 3 after a warm-up is about 5.5 minutes of it (EVOMESH_BENCH_W4_RUNS=1: one run,
# no warm-up). A scheme whose process exceeds EVOMESH_BENCH_W4_TIMEOUT is rerun at the fallback size.
W4_RUNS = int(os.environ.get("EVOMESH_BENCH_W4_RUNS", "3"))
W4_TIMING = TIMING if quick or W4_RUNS >= 3 else ["--runs", str(W4_RUNS), "--no-warmup"]
W4_TIMEOUT = int(os.environ.get("EVOMESH_BENCH_W4_TIMEOUT", "900"))  # seconds per W4 process, then the fallback size
W4_FALLBACK = 0.012  # ~2.8e5 triangles
W4_NOTE = "median of 3 after a warm-up" if W4_RUNS >= 3 else f"{W4_RUNS} run(s), no warm-up (EVOMESH_BENCH_W4_RUNS)"

# read-vtu: the W1 mesh (~1.16e6 triangles at H = 0.0015; ~2.2e5 at 0.0034 in --quick) read back from
# ASCII and appended raw + zlib .vtu files; about 10 s in all (meshing, writing, 2 x 4 reads).
READ_VTU = 0.0034 if quick else 0.0015

# Sizes. Triangles ~ 2.25 area / H^2 for the uniform H of the mesher.
# W6: tetrahedra ~ 0.105 / H^3 for the unit cube (1.05e6 at H = 0.022).
W6 = 0.05 if quick else 0.022
# W7: `evomesh mesh FILE` on a gear-shaped boundary of 1e4 segments with a hole (area ~2.86):
# ~1.1e6 triangles at H = 0.0026, ~1.2e5 at 0.008.
W7 = 0.008 if quick else 0.0026
# W8: `evomesh mesh FILE` on the icosphere's 81920 triangles (level 6): ~1e6 tetrahedra at H = 0.036;
# level 4 (5120 triangles) at H = 0.08 in --quick.
W8, W8_LEVEL = (0.08, 4) if quick else (0.036, 6)
# W9: one 3D cycle of sphere-in-box per scheme (the mesh and rho of `evomesh demo sphere-in-box
# --size H`): ~1e6 tetrahedra at H = 0.055 (meshing them takes minutes, so one run, no warm-up),
# ~2e4 at 0.2 in --quick.
W9 = 0.2 if quick else float(os.environ.get("EVOMESH_BENCH_W9_SIZE", "0.055"))
W9_TIMING = ["--runs", "1", "--no-warmup"]
if quick:
    W1, W2, W3, W4 = 0.005, 0.04, 100000, 0.03
    W4_ELASTIC = 0.03
    SCALING = [(0.015, "1e4"), (0.00474, "1e5"), (0.0015, "1e6")]
else:
    W1, W2, W3, W4 = 0.0015, 0.0135, 1000000, 0.006
    W4_ELASTIC = float(os.environ.get("EVOMESH_BENCH_ELASTIC_SIZE", "0.006"))  # 1e6 too: one factorisation, ~70 s and 2 GB
    SCALING = [(0.015, "1e4"), (0.00474, "1e5"), (0.0015, "1e6"), (0.00075, "4e6")]

records, failures = [], []


# Every tool's process gets the same environment. By default malloc is asked for transparent huge
# pages (GLIBC_TUNABLES=glibc.malloc.hugetlb=1; this kernel gives them on madvise only): on the
# benchmark VM a first touch of a 4 KiB page costs about 20 microseconds, 0.24 s of evomesh's 0.39 s
# first W2 run and 0.1-0.2 s of CGAL's. EVOMESH_BENCH_HUGEPAGES=0 runs with glibc's defaults.
HUGEPAGES = os.environ.get("EVOMESH_BENCH_HUGEPAGES", "1") != "0"
ENV = dict(os.environ)
if HUGEPAGES:
    ENV["GLIBC_TUNABLES"] = ":".join(t for t in [os.environ.get("GLIBC_TUNABLES", ""), "glibc.malloc.hugetlb=1"] if t)


def run(label, cmd, timeout=1800):
    t0 = time.time()
    print(f"bench: {label}: {' '.join(os.path.basename(c) if i == 0 else c for i, c in enumerate(cmd))}", file=sys.stderr, flush=True)
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=ENV)
    except subprocess.TimeoutExpired:
        failures.append({"label": label, "error": f"timeout after {timeout} s"})
        print(f"bench: {label}: timeout", file=sys.stderr)
        return None
    lines = [l for l in p.stdout.splitlines() if l.startswith("{")]
    if p.returncode != 0 or not lines:
        failures.append({"label": label, "error": (p.stderr or "").strip()[-500:], "status": p.returncode})
        print(f"bench: {label}: failed ({p.returncode}) {p.stderr.strip()[-300:]}", file=sys.stderr)
        return None
    r = json.loads(lines[-1])
    r["wall_seconds_process"] = round(time.time() - t0, 3)
    r["huge_pages"] = HUGEPAGES
    records.append(r)
    with open(os.path.join(out, "results.json"), "w") as fh:  # partial results, rewritten after every run
        json.dump(records, fh, indent=1)
    print(f"bench: {label}: {r['elements']:.0f} elements, {r['seconds']:.3f} s", file=sys.stderr, flush=True)
    return r


def want(w):
    return only is None or w in only


if want("W1"):
    e = run("W1 evomesh", [EVO, "refine-square", "--size", str(W1)] + TIMING)
    if have_cgal:
        run("W1 cgal", [CGAL, "refine-square", "--size", str(W1), "--target", str(int(e["elements"]) if e else 0)] + TIMING)
if want("W2"):
    e = run("W2 evomesh", [EVO, "refine-duct", "--size", str(W2)] + TIMING)
    if have_cgal:
        run("W2 cgal", [CGAL, "refine-duct", "--size", str(W2), "--target", str(int(e["elements"]) if e else 0)] + TIMING)
if want("W3"):
    run("W3 evomesh", [EVO, "delaunay-points", "--points", str(W3)] + TIMING)
    if have_cgal:
        run("W3 cgal", [CGAL, "delaunay-points", "--points", str(W3)] + TIMING)
if want("W7"):
    e = run("W7 evomesh", [EVO, "mesh-boundary", "--size", str(W7)] + TIMING)
    if have_cgal:
        run("W7 cgal", [CGAL, "mesh-boundary", "--size", str(W7), "--target", str(int(e["elements"]) if e else 0)] + TIMING)
if want("W8"):
    e = run("W8 evomesh", [EVO, "mesh-surface", "--size", str(W8), "--level", str(W8_LEVEL)] + TIMING)
    if have_tetgen:
        run("W8 tetgen", [TETGEN, "mesh-surface", "--size", str(W8), "--level", str(W8_LEVEL), "--target", str(int(e["elements"]) if e else 0)] + TIMING)
if want("W6"):
    e = run("W6 evomesh", [EVO, "refine-cube", "--size", str(W6)] + TIMING)
    if have_tetgen:
        run("W6 tetgen", [TETGEN, "refine-cube", "--size", str(W6), "--target", str(int(e["elements"]) if e else 0)] + TIMING)
if want("W5"):
    run("W5 jacobi", [EVO, "motion-jacobi", "--size", str(W1)] + TIMING)
    run("W5 laplace", [EVO, "motion-laplace", "--size", str(W1)] + TIMING)
if want("read-vtu"):
    # The file reads are short: always a warm-up (it also puts the files in the page cache) and the
    # median of 3, even in --quick.
    run("read-vtu", [EVO, "read-vtu", "--size", str(READ_VTU), "--runs", "3"], timeout=600)
if want("memory"):
    # The memory budget of every command (bench/memory_budget.py): peak bytes per triangle and per
    # tetrahedron, each command in its own process on ~1e6 elements (~1e5 in --quick).
    cli = os.path.join(build, "apps", "evomesh")
    if os.path.exists(cli):
        cmd = [sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "memory_budget.py"), cli, out] + (["--quick"] if quick else [])
        print("bench: memory: " + " ".join(cmd[1:]), file=sys.stderr, flush=True)
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=3600, env=ENV)
        if p.returncode == 0:
            with open(os.path.join(out, "memory.json")) as fh:
                for r in json.load(fh):
                    r.update(elements_per_s=r["elements"] / r["seconds"] if r["seconds"] > 0 else 0, cpu_seconds=0, huge_pages=HUGEPAGES)
                    records.append(r)
        else:
            failures.append({"label": "memory", "error": p.stderr.strip()[-500:], "status": p.returncode})
    else:
        failures.append({"label": "memory", "error": f"{cli} not built"})
scaling = []
if want("scaling"):
    for h, nominal in SCALING:
        w1 = next((r for r in records if r["workload"] == "refine-square" and r["tool"] == "evomesh" and r["size"] == h), None)
        if w1:  # the W1 run is the 1e6 point: reused, not run again
            r = dict(w1, workload="refine-square-scaling", reused_from="refine-square")
            records.append(r)
        else:
            r = run(f"scaling {nominal}", [EVO, "refine-square", "--size", str(h), "--name", "refine-square-scaling"] + TIMING)
        if r:
            r["nominal_elements"] = nominal
            scaling.append(r)

if want("W4"):
    for scheme in ["jacobi", "laplace", "elastic"]:
        h = W4_ELASTIC if scheme == "elastic" else W4
        r = run(f"W4 {scheme}", [EVO, "cycle-duct", "--size", str(h), "--scheme", scheme] + W4_TIMING,
                timeout=W4_TIMEOUT if not quick else 900)
        if r is None and not quick and h != W4_FALLBACK:  # ran out of time (a loaded machine): the smaller size
            h = W4_FALLBACK
            r = run(f"W4 {scheme} (H = {h})", [EVO, "cycle-duct", "--size", str(h), "--scheme", scheme] + W4_TIMING, timeout=W4_TIMEOUT)
        if r and not quick:
            r["runs_note"] = W4_NOTE
        if r and h != W4:
            r["size_note"] = (f"run at H = {h} instead of {W4}: " + ("EVOMESH_BENCH_ELASTIC_SIZE"
                              if scheme == "elastic" and h == W4_ELASTIC else f"the run at H = {W4} did not finish within {W4_TIMEOUT} s"))

if want("W9"):
    for scheme in ["jacobi", "laplace", "elastic"]:
        r = run(f"W9 {scheme}", [EVO, "cycle-sphere", "--size", str(W9), "--scheme", scheme] + W9_TIMING, timeout=3600)
        if r:
            r["runs_note"] = "1 run, no warm-up"

# The ratios: evomesh against its peer on the same workload, per element (the counts differ a little).
summary = {"quick": quick, "huge_pages": HUGEPAGES, "ratios": [], "failures": failures}
for r in records:
    if r["tool"] != "evomesh":
        continue
    for p in records:
        if p["workload"] == r["workload"] and p["tool"] != "evomesh" and p["workload"] != "refine-square-scaling":
            ratio = (r["seconds"] / r["elements"]) / (p["seconds"] / p["elements"])
            cpu_ratio = (r["cpu_seconds"] / r["elements"]) / (p["cpu_seconds"] / p["elements"])
            r.setdefault("ratio_seconds_per_element", {})[p["tool"]] = ratio
            r.setdefault("ratio_cpu_seconds_per_element", {})[p["tool"]] = cpu_ratio
            r.setdefault("ratio_seconds", {})[p["tool"]] = r["seconds"] / p["seconds"]
            summary["ratios"].append({"workload": r["workload"], "peer": p["tool"], "evomesh_over_peer_seconds_per_element": ratio,
                                      "evomesh_over_peer_cpu_seconds_per_element": cpu_ratio,
                                      "evomesh_over_peer_seconds": r["seconds"] / p["seconds"],
                                      "evomesh_elements": r["elements"], "peer_elements": p["elements"]})

# The scaling fit: seconds = a n^b (least squares in log-log), and seconds per element at each size.
if len(scaling) >= 2:
    xs = [math.log(r["elements"]) for r in scaling]
    ys = [math.log(r["seconds"]) for r in scaling]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    a = math.exp(my - b * mx)
    # and seconds = c n (through the origin), for a per-element constant
    c = sum(r["seconds"] * r["elements"] for r in scaling) / sum(r["elements"] ** 2 for r in scaling)
    summary["scaling_fit"] = {"model": "seconds = a * elements^b", "a": a, "b": b,
                              "linear_seconds_per_element": c,
                              "microseconds_per_element": {r["nominal_elements"]: 1e6 * r["seconds"] / r["elements"] for r in scaling}}


def fmt(v, spec):
    return format(v, spec) if isinstance(v, (int, float)) else "-"


header = (f"{'workload':<24} {'tool':<8} {'elements':>9} {'seconds':>9} {'cpu s':>8} {'elements/s':>11} {'bytes/el':>9} "
          f"{'angles':>14} {'evomesh/peer':>13} {'(cpu)':>6}")
lines = [header, "-" * len(header)]
for r in records:
    w = r["workload"] + (f" [{r['scheme']}]" if "scheme" in r else "") + (f" [{r['kernel']}]" if "kernel" in r else "")
    if r["workload"] == "refine-square-scaling":
        w += f" {r.get('nominal_elements', '')}"
    if r["workload"] == "memory":
        w += f" [{r['command']} {r['dim']}D]"
    if "min_dihedral_deg" in r:  # 3D: dihedral angles
        ang = f"{r['min_dihedral_deg']:.1f}-{r['max_dihedral_deg']:.1f}d"
    else:
        ang = f"{r.get('min_angle_deg', 0):.1f}-{r.get('max_angle_deg', 0):.1f}"
    ratio = cpu_ratio = ""
    if "ratio_seconds_per_element" in r:
        ratio = " ".join(f"{v:.2f}" for v in r["ratio_seconds_per_element"].values())
        cpu_ratio = " ".join(f"{v:.2f}" for v in r["ratio_cpu_seconds_per_element"].values())
    lines.append(f"{w:<24} {r['tool']:<8} {r['elements']:>9.0f} {r['seconds']:>9.3f} {r.get('cpu_seconds', 0):>8.3f} {r['elements_per_s']:>11.0f} "
                 f"{r['bytes_per_element']:>9.0f} {ang:>14} {ratio:>13} {cpu_ratio:>6}")
notes = ["evomesh/peer: evomesh seconds per element over the peer's (above 1: evomesh slower), by the wall clock and (cpu) by CPU time, "
         "which drifts less on a shared machine; bytes/el: (VmHWM - start RSS) / elements, one process per workload; angles: triangle "
         "angles, or dihedral angles (d) in 3D",
         "seconds: " + ("ONE run, no warm-up (--quick)" if quick else "median of 3 runs after one warm-up"),
         "malloc: " + ("transparent huge pages for every tool (GLIBC_TUNABLES=glibc.malloc.hugetlb=1; EVOMESH_BENCH_HUGEPAGES=0: glibc defaults)" if HUGEPAGES else "glibc defaults (EVOMESH_BENCH_HUGEPAGES=0)")]
for r in records:
    if r["workload"] in ("cycle-duct", "cycle-sphere"):
        st = r["stage_seconds"]
        notes.append(f"{r['workload']} [{r['scheme']}] H={r['size']}: adaptation share {100 * r['adaptation_share']:.1f}%, stages "
                     + ", ".join(f"{k} {v:.2f}s" for k, v in st.items()) + f", {r['substeps']:.0f} substeps, {r['rounds']:.0f} rounds"
                     + (f" ({r['size_note']})" if "size_note" in r else ""))
    if r["tool"] == "cgal" and r["workload"].startswith("refine"):
        notes.append(f"{r['workload']} cgal: S = {r['criteria_S']:.5g} = {r['criteria_S_over_H']:.3f} H (calibrated from S = 1.25 H, which gave {r['calibration_elements']:.0f} triangles)")
    if r["workload"] == "refine-cube" and r["tool"] == "evomesh":
        notes.append(f"refine-cube evomesh: {r['refinement_seconds']:.2f}s refinement + {r['sliver_removal_seconds']:.2f}s sliver removal "
                     f"(last run), {r['insertions']:.0f} insertions, {r['boundary_splits']:.0f} boundary splits")
    if r["workload"] == "refine-cube" and r["tool"] == "tetgen":
        notes.append(f"refine-cube tetgen: volume bound {r['volume_bound']:.4g} (calibrated from {r['calibration_volume_bound']:.4g}, "
                     f"which gave {r['calibration_elements']:.0f} tetrahedra)")
    if r["workload"] == "read-vtu":
        notes.append(f"read-vtu: read_vtu_file of {r['elements']:.0f} triangles: ASCII {r['ascii_seconds']:.3f}s ({r['ascii_bytes'] / 1e6:.0f} MB), "
                     f"appended raw + zlib {r['binary_seconds']:.3f}s ({r['binary_bytes'] / 1e6:.0f} MB): binary/ASCII {r['binary_over_ascii']:.2f} (seconds = binary)")
    if r["workload"] == "delaunay-points" and r["tool"] == "evomesh":
        notes.append(f"delaunay-points evomesh: Hilbert sort {r['sort_seconds']:.3f}s of the total, mean walk {r['mean_walk_steps']:.2f} steps, {r['skipped_points']:.0f} points skipped")
if "scaling_fit" in summary:
    f = summary["scaling_fit"]
    notes.append(f"refine-square-scaling fit: seconds = {f['a']:.3g} * n^{f['b']:.3f}; "
                 + ", ".join(f"{k}: {v:.2f} us/element" for k, v in f["microseconds_per_element"].items()))
for fl in failures:
    notes.append(f"FAILED {fl['label']}: {fl['error']}")
text = "\n".join(lines + [""] + notes) + "\n"
print(text)
with open(os.path.join(out, "table.txt"), "w") as fh:
    fh.write(text)
with open(os.path.join(out, "results.json"), "w") as fh:
    json.dump(records, fh, indent=1)
with open(os.path.join(out, "summary.json"), "w") as fh:
    json.dump(summary, fh, indent=1)
print(f"bench: wrote {os.path.join(out, 'results.json')}, summary.json, table.txt", file=sys.stderr)
