#!/usr/bin/python3
"""Several whole-run protocols (compression and stretch) on the same seeds, each against a
reference protocol, seed by seed: the tensile strength P_max, the strength of the stress curve
smoothed over SMOOTH consecutive windows (a broad peak's height, less sensitive to one
window's noise), the compression's steps, the compression's pressure at a few filling
factors and the coordination number at phi_init. Per protocol: the mean of the per-seed
ratios to the reference with its standard deviation and standard error, the mean paired
difference, and the ratio of the summed compression steps (what the protocol saves).

  /usr/bin/python3 python/compare_protocols.py [REF=PATTERN LABEL=PATTERN ...] [--seeds 11 12 ...] \
      [--smooth 10] [--phi 0.03 0.05 0.07 0.09]

The first LABEL=PATTERN is the reference. PATTERN may list alternatives, PAT1|PAT2: a seed
takes the first that holds a summary.json (a reference kept in two places). A PATTERN names a run folder (summary.json,
stress.csv, compress.tsv; a run stretched from a snapshot of another run's compression has
no compress.tsv, and then its thermo.tsv gives the coordination) with {seed} in place of the seed, e.g.
"floor=results/fast_compression_N1024/dt0.1/p1_s{seed}". Seeds missing from any protocol
are left out. With no protocols given, the fast-compression check's six
(results/fast_compression_N1024) are compared.
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_compressions import near, windows  # noqa: E402

FAST_COMPRESSION = [
    "dt0.1=results/fast_compression_N1024/dt0.1/p0_s{seed}",
    "floor=results/fast_compression_N1024/dt0.1/p1_s{seed}",
    "dt0.2=results/fast_compression_N1024/dt0.2/p0_s{seed}",
    "floor+dt0.2=results/fast_compression_N1024/dt0.2/p1_s{seed}",
    "1m/s=results/fast_compression_N1024/dt0.1/p2_s{seed}",
    "1m/s+dt0.2=results/fast_compression_N1024/dt0.2/p2_s{seed}",
]


def run_numbers(folder, smooth, phis):
    """P_max, smoothed P_max [Pa], compression steps, pressure at each phi and the coordination
    number at phi_init of one run."""
    s = json.load(open(os.path.join(folder, "summary.json")))
    with open(os.path.join(folder, "stress.csv")) as f:
        px = [float(r["Px_Pa"]) for r in csv.DictReader(f)]
    # Running mean over `smooth` consecutive windows; its maximum is a broad peak's height.
    broad = max(statistics.mean(px[k:k + smooth]) for k in range(max(1, len(px) - smooth + 1)))
    nan = float("nan")
    # A run stretched from a snapshot of a compression made elsewhere (the Fig. 5 sweep's
    # shared compressions) has no compress.tsv or compress section: its compression's numbers
    # are NaN, its coordination that of the stretch's first thermo row.
    tsv = os.path.join(folder, "compress.tsv")
    ws = windows(tsv) if os.path.exists(tsv) else []
    pressures = [(near(ws, p) or (nan,))[0] for p in phis]
    if s.get("compress"):
        return s["tensile_strength_Pa"], broad, s["compress"]["compress_steps"], pressures, s["compress"]["coordination"]
    with open(os.path.join(folder, "thermo.tsv")) as f:
        first = next(csv.DictReader(f, delimiter="\t"))
    return s["tensile_strength_Pa"], broad, nan, pressures, 2.0 * float(first["contacts"]) / s["N"]


def mean_se(xs):
    m = statistics.mean(xs)
    sd = statistics.stdev(xs) if len(xs) > 1 else float("nan")
    return m, sd, sd / math.sqrt(len(xs))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(11, 21)))
    ap.add_argument("--smooth", type=int, default=10, help="windows in the running mean (default 10)")
    ap.add_argument("--phi", type=float, nargs="+", default=[0.03, 0.05, 0.07, 0.09])
    ap.add_argument("protocols", nargs="*", help="LABEL=PATTERN, the first the reference")
    # --seeds takes the integers after it, so that protocols may come before or after it.
    argv, seeds = sys.argv[1:], None
    if "--seeds" in argv:
        k = argv.index("--seeds")
        end = k + 1
        while end < len(argv) and argv[end].isdigit():
            end += 1
        seeds = [int(a) for a in argv[k + 1:end]]
        if not seeds:
            ap.error("--seeds needs at least one seed")
        argv = argv[:k] + argv[end:]
    args = ap.parse_args(argv)
    if seeds is not None:
        args.seeds = seeds
    protocols = [p.split("=", 1) for p in (args.protocols or FAST_COMPRESSION)]
    if any(len(p) != 2 or any("{seed}" not in alt for alt in p[1].split("|")) for p in protocols):
        raise SystemExit("each protocol is LABEL=PATTERN with {seed} in the pattern (or in each of PATTERN|PATTERN...)")

    def folder_of(pattern, seed):
        """The first of the |-separated alternatives that holds a summary.json (or the first)."""
        options = [alt.format(seed=seed) for alt in pattern.split("|")]
        return next((f for f in options if os.path.exists(os.path.join(f, "summary.json"))), options[0])

    data = {}  # seed -> label -> numbers
    for seed in args.seeds:
        folders = {lab: folder_of(pat, seed) for lab, pat in protocols}
        if all(os.path.exists(os.path.join(f, "summary.json")) for f in folders.values()):
            data[seed] = {lab: run_numbers(f, args.smooth, args.phi) for lab, f in folders.items()}
    if len(data) < 2:
        raise SystemExit(f"fewer than two seeds have every protocol's summary.json ({sorted(data)})")
    seeds = sorted(data)
    labels = [lab for lab, _ in protocols]
    ref = labels[0]

    print(f"P_max [Pa] per seed (compression steps); {len(seeds)} seeds")
    print("seed\t" + "\t".join(labels))
    for s in seeds:
        print(f"{s}\t" + "\t".join(f"{data[s][lab][0]:.0f} ({data[s][lab][2]})" for lab in labels))
    print()
    print(f"mean P_max +- standard error [Pa]; smoothed over {args.smooth} windows")
    for lab in labels:
        m, sd, se = mean_se([data[s][lab][0] for s in seeds])
        mb, _, seb = mean_se([data[s][lab][1] for s in seeds])
        print(f"  {lab:12s} {m:8.0f} +- {se:5.0f} (sd {sd:5.0f}); smoothed {mb:8.0f} +- {seb:5.0f}")
    print()
    print(f"against {ref}, per-seed ratios (mean, sd, standard error) and the paired difference")
    for lab in labels[1:]:
        for k, name in ((0, "P_max"), (1, "smoothed")):
            r = [data[s][lab][k] / data[s][ref][k] for s in seeds]
            d = [data[s][lab][k] - data[s][ref][k] for s in seeds]
            rm, rsd, rse = mean_se(r)
            dm, _, dse = mean_se(d)
            refm = statistics.mean(data[s][ref][k] for s in seeds)
            print(f"  {lab:12s} {name:8s} ratio {rm:.3f} (sd {rsd:.3f}, se {rse:.3f}); difference "
                  f"{dm:+.0f} +- {dse:.0f} Pa = {dm / refm:+.3f} +- {dse / refm:.3f} of the reference's mean")
        steps = sum(data[s][lab][2] for s in seeds) / sum(data[s][ref][2] for s in seeds)
        if not math.isnan(steps):
            print(f"  {lab:12s} compression steps {steps:.3f} of {ref}'s")
        dm, _, dse = mean_se([data[s][lab][4] - data[s][ref][4] for s in seeds])
        print(f"  {lab:12s} coordination at phi_init {dm:+.4f} +- {dse:.4f}")
        for j, phi in enumerate(args.phi):
            r = [data[s][lab][3][j] / data[s][ref][3][j] for s in seeds
                 if not math.isnan(data[s][lab][3][j] / data[s][ref][3][j])]
            if len(r) > 1:
                rm, rsd, rse = mean_se(r)
                print(f"  {lab:12s} pressure at phi {phi:g}: ratio {rm:.3f} (sd {rsd:.3f}, se {rse:.3f}), {len(r)} seeds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
