#!/usr/bin/python3
"""The vortex shedding example against the Schäfer-Turek benchmark (`./run validate`, not a test).

Runs `evomesh validate schaefer-turek --case 2D-1` and (without --quick) `--case 2D-2` on the meshes
adapted to the vorticity, writes out/validate/schaefer-turek-2D-1.json and -2D-2.json (the 2D-2 one
with the whole force series), prints the table of computed values against the reference intervals,
draws out/validate/schaefer-turek-2D-2.svg (c_D, c_L and the vertex count over time), and exits 1 if a
value falls outside its interval.

usage: validate_schaefer_turek.py EVOMESH OUTDIR [--quick]
"""
import json
import os
import subprocess
import sys


def run(evomesh, case, report):
    cmd = [evomesh, "validate", "schaefer-turek", "--case", case, "--json", "--report", report]
    print("running:", " ".join(cmd), flush=True)
    out = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(out)


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    evomesh, outdir = sys.argv[1], sys.argv[2]
    quick = "--quick" in sys.argv[3:]
    os.makedirs(outdir, exist_ok=True)
    rows, failed = [], []
    cases = ["2D-1"] if quick else ["2D-1", "2D-2"]
    results = {}
    for case in cases:
        report = os.path.join(outdir, "schaefer-turek-%s.json" % case)
        results[case] = v = run(evomesh, case, report)
        for key, interval in v["intervals"].items():
            ok = interval["inside"]
            rows.append((case, key, interval["value"], interval["low"], interval["high"], ok))
            if not ok:
                failed.append("%s %s" % (case, key))
        if not v.get("periodic", True):
            failed.append("%s: no periodic shedding" % case)
    print("\n%-5s %-8s %12s   %-18s %s" % ("case", "measure", "computed", "interval", ""))
    for case, key, value, low, high, ok in rows:
        print("%-5s %-8s %12.5f   [%.4f, %.4f]   %s" % (case, key, value, low, high, "inside" if ok else "OUTSIDE"))
    for case, v in results.items():
        print("%s: %s vertices%s, %.0f s" % (case, round(v["vertices"]), " (time-averaged)" if case == "2D-2" else "", v["seconds"]))
    if "2D-2" in results:
        figure(os.path.join(outdir, "schaefer-turek-2D-2.json"), os.path.join(outdir, "schaefer-turek-2D-2.svg"))
    if failed:
        print("validate schaefer-turek: OUTSIDE the intervals: " + ", ".join(failed), file=sys.stderr)
        return 1
    print("validate schaefer-turek: every value inside its interval")
    return 0


def figure(report, svg):
    import matplotlib
    matplotlib.use("svg")
    import matplotlib.pyplot as plt
    v = json.load(open(report))
    s = v["series"]
    t = [r[0] for r in s]
    fig, axs = plt.subplots(3, 1, figsize=(10, 7.5), sharex=True)
    axs[0].plot(t, [r[1] for r in s], lw=0.8)
    axs[0].axhspan(3.22, 3.24, color="C2", alpha=0.25, label="c_D,max interval [3.22, 3.24]")
    axs[0].set_ylabel("c_D"); axs[0].legend(fontsize=8, loc="lower right")
    axs[0].set_ylim(2.9, 3.4)
    axs[1].plot(t, [r[2] for r in s], lw=0.8, color="C1")
    axs[1].axhspan(0.99, 1.01, color="C2", alpha=0.25, label="c_L,max interval [0.99, 1.01]")
    axs[1].set_ylabel("c_L"); axs[1].legend(fontsize=8, loc="lower right")
    axs[2].plot(t, [r[4] for r in s], lw=0.8, color="C3")
    axs[2].set_ylabel("vertices"); axs[2].set_xlabel("t")
    axs[0].set_title("Schäfer-Turek 2D-2 on the adapted mesh: St %.4f, c_D,max %.4f, c_L,max %.4f, delta p %.4f" %
                     (v["St"], v["c_D_max"], v["c_L_max"], v["delta_p"]), fontsize=10)
    fig.tight_layout()
    fig.savefig(svg)
    print("wrote", svg)


if __name__ == "__main__":
    sys.exit(main())
