#!/usr/bin/python3
"""Two compression protocols on the same seeds, compared through their compress.tsv: for each
filling factor asked for, the ratio of the isotropic pressures (protocol B over A, each the
mean of its windows within 10% of that phi) and the difference of the coordination numbers,
seed by seed, then their mean, standard deviation and standard error over the seeds. The
pressure curve and the coordination are less noisy than P_max, so they test whether a
protocol change (for instance a face-speed floor) leaves the compressed aggregates the same.

  /usr/bin/python3 python/compare_compressions.py RUNS_DIR [--a p0] [--b p1] [--phi 0.03 0.05 0.07 0.09]

RUNS_DIR holds a sweep's runs, named POINT_sSEED (e.g. results/floor_check_N1024/runs, where
p0 has no floor and p1 the 0.3 m/s floor); seeds present for both points are compared.
"""
import argparse
import csv
import math
import os
import re
import statistics


def windows(path):
    """(phi, pressure [Pa], coordination) of the compression's windows, settling left out."""
    rows = [r for r in csv.DictReader(open(path), delimiter="\t") if r["settling"] == "0"]
    return [(float(r["phi"]), float(r["pressure_Pa"]), float(r["coordination"])) for r in rows]


def near(ws, phi):
    """Mean pressure and coordination of the windows within 10% of phi, or None."""
    sel = [w for w in ws if 0.9 * phi < w[0] < 1.1 * phi]
    if not sel:
        return None
    return statistics.mean(w[1] for w in sel), statistics.mean(w[2] for w in sel)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs_dir")
    ap.add_argument("--a", default="p0", help="reference point (default p0)")
    ap.add_argument("--b", default="p1", help="compared point (default p1)")
    ap.add_argument("--phi", type=float, nargs="+", default=[0.03, 0.05, 0.07, 0.09])
    args = ap.parse_args()

    seeds = sorted(int(m.group(1)) for d in os.listdir(args.runs_dir)
                   if (m := re.fullmatch(re.escape(args.a) + r"_s(\d+)", d))
                   and os.path.exists(os.path.join(args.runs_dir, f"{args.b}_s{m.group(1)}", "compress.tsv")))
    if not seeds:
        raise SystemExit(f"{args.runs_dir}: no seed has both {args.a}_sS/compress.tsv and {args.b}_sS/compress.tsv")
    print(f"pressure {args.b} / {args.a} per seed at phi = " + ", ".join(f"{p:g}" for p in args.phi))
    ratios = {p: [] for p in args.phi}
    dz = {p: [] for p in args.phi}
    for s in seeds:
        a = windows(os.path.join(args.runs_dir, f"{args.a}_s{s}", "compress.tsv"))
        b = windows(os.path.join(args.runs_dir, f"{args.b}_s{s}", "compress.tsv"))
        cells = []
        for p in args.phi:
            na, nb = near(a, p), near(b, p)
            if na is None or nb is None:
                cells.append("    -")
                continue
            ratios[p].append(nb[0] / na[0])
            dz[p].append(nb[1] - na[1])
            cells.append(f"{nb[0] / na[0]:5.2f}")
        print(f"  seed {s:2d}: " + " ".join(cells))
    for p in args.phi:
        r, z = ratios[p], dz[p]
        if len(r) < 2:
            print(f"phi {p:g}: fewer than two seeds")
            continue
        print(f"phi {p:g}: pressure ratio {statistics.mean(r):.3f} (sd {statistics.stdev(r):.3f}, "
              f"standard error {statistics.stdev(r) / math.sqrt(len(r)):.3f}); coordination difference "
              f"{statistics.mean(z):+.4f} (standard error {statistics.stdev(z) / math.sqrt(len(z)):.4f}); {len(r)} seeds")


if __name__ == "__main__":
    main()
