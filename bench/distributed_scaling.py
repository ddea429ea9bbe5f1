#!/usr/bin/env python3
"""The distributed layer's scaling on this machine (issue 25), not a test: `mpirun -np P evomesh refine`
at P = 1, 2, 4 (P = 1: the serial command), weak (the size shrunk so that each rank keeps about the
same number of output elements) and strong (one 2D mesh of about 1e6 triangles, P = 1 and 2; the 3D
strong-scaling row of the issue is not measured: the distributed 3D refinement is experimental and
far slower than serial at that size, README). Writes OUT/distributed.json and
prints the tables of bench/README.md's "Distributed adaptation" section.

usage: distributed_scaling.py EVOMESH OUT_DIR [--quick]
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time

evo, out = sys.argv[1], sys.argv[2]
quick = "--quick" in sys.argv
os.makedirs(out, exist_ok=True)
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe"]
tmp = tempfile.mkdtemp()


def run(np_, args):
    report = os.path.join(tmp, "r.json")
    cmd = ([evo] if np_ == 1 else MPIRUN + ["-np", str(np_), evo]) + args + ["--report", report, "--quiet"]
    start = time.monotonic()
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
    seconds = time.monotonic() - start
    r = json.load(open(report))
    rec = {"ranks": np_, "seconds": seconds, "elements": r["final"]["elements"], "partition_elements": r["partition_elements"]}
    d = r.get("distributed")
    if d:
        rounds = d["rounds"]
        rec.update({
            "rounds": len(rounds),
            "adapt_seconds_max": sum(x["adapt_seconds_max"] for x in rounds),
            "first_adapt_seconds_max": rounds[0]["adapt_seconds_max"],
            "partition_seconds": sum(x["partition_seconds"] for x in rounds),
            "bytes_sent": sum(x["bytes_sent"] for x in rounds) + d["distribute_bytes"],
            "migrated_elements": sum(x["migrated_elements"] for x in rounds),
            "interface_fraction": rounds[-1]["interface_fraction"],
            "distribute_seconds": d["distribute_seconds"], "gather_seconds": d["gather_seconds"],
        })
    return rec


def mesh(domain_or_file, size, name):
    path = os.path.join(tmp, name)
    subprocess.run([evo, "mesh", domain_or_file, path, "--size", str(size), "--quiet"], check=True)
    return path


records = {"weak_2d": [], "strong_2d": []}
# Weak, 2D: the square meshed coarse, refined so that each rank ends with about E triangles.
E = 5e4 if quick else 2e5
square = mesh("square", 0.1, "square.msh")
for p in (1, 2, 4):
    h = math.sqrt(4 / math.sqrt(3) / (E * p)) * 1.05  # the square's area 1; equilateral triangles of edge h
    records["weak_2d"].append(dict(run(p, ["refine", square, os.path.join(tmp, "o.msh"), "--size", f"{h:.6g}"]), size=h))
# Strong, 2D: the square refined to about 1e6 triangles (--quick: 2e5), serially and on 2 ranks.
h2 = math.sqrt(4 / math.sqrt(3) / (2e5 if quick else 1e6))
for p in (1, 2):
    records["strong_2d"].append(dict(run(p, ["refine", square, os.path.join(tmp, "o.msh"), "--size", f"{h2:.6g}"]), size=h2))
json.dump(records, open(os.path.join(out, "distributed.json"), "w"), indent=1)

print("weak scaling, 2D refine (the square), per rank about %.0f triangles" % E)
print("| ranks | size | triangles | seconds | slowest rank's adaptation | root partitioning | bytes sent | interface |")
print("|---|---|---|---|---|---|---|---|")
for r in records["weak_2d"]:
    print("| %d | %.4g | %d | %.2f | %s | %s | %s | %s |" % (
        r["ranks"], r["size"], r["elements"], r["seconds"], "%.2f" % r["adapt_seconds_max"] if "rounds" in r else "-",
        "%.2f" % r["partition_seconds"] if "rounds" in r else "-", "%.3g" % r["bytes_sent"] if "rounds" in r else "-",
        "%.4f" % r["interface_fraction"] if "rounds" in r else "-"))
print("\nstrong scaling, 2D refine (the square at %.4g)" % h2)
s1 = records["strong_2d"][0]["seconds"]
for r in records["strong_2d"]:
    print("| %d | %d | %.2f | x%.2f |" % (r["ranks"], r["elements"], r["seconds"], s1 / r["seconds"]))
