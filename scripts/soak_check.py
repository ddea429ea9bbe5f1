#!/usr/bin/env python3
"""The endurance soak's bounds (scripts/soak.sh): reads DIR/CASE.json (the reports), DIR/CASE.seconds,
DIR/CASE.rc, DIR/CASE.command; writes DIR/results.json and prints a table; exits 1 when a case is
outside a bound.

usage: soak_check.py DIR CASE..."""
import json
import os
import sys

BOUNDS = {  # name: (the drift summary's key, how it is compared, the bound)
    "elements": ("elements_change", "<=", 0.10),
    "min angle": ("min_angle_drop", "<=", 1.0),
    "min dihedral": ("min_dihedral_drop", "<=", 2.0),
    "body measure": ("body_measure_drift", "<=", 1e-3),
    "size share": ("size_ratio_share_mean", ">=", 0.90),  # the mean over the cycles (the lowest is reported)
    "rss": ("rss_growth", "<=", 0.05),
}


def read(path, default=None):
    try:
        return open(path).read().strip()
    except OSError:
        return default


def check(folder, case):
    record = {"case": case, "command": read(os.path.join(folder, case + ".command"), ""),
              "seconds": float(read(os.path.join(folder, case + ".seconds"), "0")),
              "exit": int(read(os.path.join(folder, case + ".rc"), "-1"))}
    failed = []
    try:
        report = json.load(open(os.path.join(folder, case + ".json")))
    except (OSError, ValueError) as e:
        record.update(ok=False, failed=["no report: %s" % e])
        return record
    drift = dict(report.get("drift", {}))
    # The resident set's growth from the cycles listed (as the report computes it over every cycle):
    # the largest after the first tenth (at least 10 cycles) over the largest within it.
    window = max(10, drift.get("cycles", 0) // 10)
    early = [e["rss_kb"] for e in report.get("cycles", []) if e["cycle"] <= window]
    late = [e["rss_kb"] for e in report.get("cycles", []) if e["cycle"] > window]
    if early and late:
        drift["rss_growth"] = max(late) / max(early) - 1.0
    record["cycles"] = drift.get("cycles", 0)
    record["dim"] = report.get("initial", {}).get("dim", 2)
    record["drift"] = drift
    if record["exit"] != 0 or not report.get("ok"):
        failed.append("the run failed (exit %d)" % record["exit"])
    if not drift.get("valid", False):
        failed.append("an invalid mesh")
    # The smallest angle is compared with the first cycle's, or with the floor of evomesh's own
    # enrichment where the input was better (a gmsh mesh at 34 degrees: evomesh's CPI insertion
    # guarantees 30 degrees in 2D and its sliver removal 10 degrees dihedral in 3D, and the cycle
    # remeshes towards that floor, which is not a drift).
    angle = "dihedral" if record["dim"] == 3 else "angle"
    floor = 10.0 if record["dim"] == 3 else 30.0
    first = drift.get("min_%s_first" % angle)
    if first is not None:
        record["min_%s_reference" % angle] = min(first, floor)
        drift = dict(drift)
        drift["min_%s_drop" % angle] = min(first, floor) - drift["min_%s_lowest" % angle]
        record["min_%s_drop_checked" % angle] = drift["min_%s_drop" % angle]
    for name, (key, op, bound) in BOUNDS.items():
        if key not in drift:
            continue
        value = drift[key]
        good = value <= bound if op == "<=" else value >= bound
        if not good:
            failed.append("%s: %s = %.6g, bound %s %g" % (name, key, value, op, bound))
    record["ok"] = not failed
    record["failed"] = failed
    return record


def main():
    folder, cases = sys.argv[1], sys.argv[2:]
    records = [check(folder, c) for c in cases]
    json.dump({"cases": records, "bounds": {k: {"key": v[0], "op": v[1], "bound": v[2]} for k, v in BOUNDS.items()}},
              open(os.path.join(folder, "results.json"), "w"), indent=1)
    head = "%-16s %7s %8s %13s %9s %8s %6s %10s %9s %14s %8s %4s"
    print(head % ("case", "cycles", "seconds", "elements", "elem chg", "min ang", "lowest", "area drift",
                  "dist max", "share mean/low", "rss chg", "ok"))
    for r in records:
        d = r.get("drift", {})
        angle = "dihedral" if r.get("dim") == 3 else "angle"
        if not d:
            print("%-16s %s" % (r["case"], "; ".join(r["failed"])))
            continue
        print(head % (r["case"], d.get("cycles", 0), "%.0f" % r["seconds"],
                      "%d-%d" % (d.get("elements_min", 0), d.get("elements_max", 0)), "%.1f%%" % (100 * d.get("elements_change", 0)),
                      "%.2f" % d.get("min_%s_first" % angle, 0), "%.2f" % d.get("min_%s_lowest" % angle, 0),
                      "%.2e" % d.get("body_measure_drift", 0), "%.2e" % d.get("boundary_distance_max", -1),
                      "%.1f/%.1f%%" % (100 * d.get("size_ratio_share_mean", 0), 100 * d.get("size_ratio_share_lowest", 0)), "%.1f%%" % (100 * d.get("rss_growth", 0)),
                      "yes" if r["ok"] else "NO"))
        for f in r["failed"]:
            print("    outside: " + f)
    print("wrote " + os.path.join(folder, "results.json"))
    return 0 if all(r["ok"] for r in records) else 1


if __name__ == "__main__":
    sys.exit(main())
