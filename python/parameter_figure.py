#!/usr/bin/python3
"""The paper's parameter checks as figures (Tatsuuma et al. 2019, Figs. 4, 6, 7), rebuilt from
the output of scripts/parameter_checks.sh alone:

  /usr/bin/python3 python/parameter_figure.py OUT [--png FILE]

OUT holds one sweep per variant (OUT/baseline, OUT/n512, ...; each runs/p0_sS/stress.csv and
summary.json). Left: P_x against phi of every seed, the baseline against each variant that
should change nothing (N, v_b, k_n, xi_crit: the paper's Fig. 4). Right: the mean P_max of
every variant over the baseline's, with the standard errors and the paper's law (1, or 0.5
for twice r0, 2 for twice gamma: Figs. 6, 7). Writes OUT/parameter_checks.png unless --png.
"""
import csv
import glob
import json
import math
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

# name, label, the ratio the paper's law predicts
VARIANTS = [("n512", "N = 512", 1.0), ("vb0.3", "v_b = 0.3 m/s", 1.0), ("kn0.1", "k_n = 0.1", 1.0),
            ("xi32A", "xi_crit = 32 A", 1.0), ("r0_0.2um", "r0 = 0.2 um", 0.5), ("gamma0.2", "gamma = 0.2 J/m^2", 2.0)]


def runs(out, name):
    found = []
    for p in sorted(glob.glob(os.path.join(out, name, "runs", "*", "summary.json"))):
        with open(p) as f:
            s = json.load(f)
        with open(os.path.join(os.path.dirname(p), "stress.csv")) as f:
            rows = list(csv.DictReader(f))
        found.append((s, [float(r["phi"]) for r in rows], [float(r["Px_Pa"]) for r in rows]))
    return found


def main():
    out = sys.argv[1]
    png = sys.argv[sys.argv.index("--png") + 1] if "--png" in sys.argv else os.path.join(out, "parameter_checks.png")
    base = runs(out, "baseline")
    if not base:
        raise SystemExit(f"no finished baseline runs in {out}/baseline")
    b = [s["tensile_strength_Pa"] for s, _, _ in base]
    present = [(n, l, law) for n, l, law in VARIANTS if runs(out, n)]
    curves = [v for v in present if v[2] == 1.0]
    fig = plt.figure(figsize=(11, 2.6 * max(len(curves), 1)))
    for row, (name, label, _) in enumerate(curves):
        ax = fig.add_subplot(max(len(curves), 1), 2, 2 * row + 1)
        for k, (s, phi, p) in enumerate(base):
            ax.plot(phi, [x / 1e3 for x in p], color="k", lw=0.8, label="baseline" if k == 0 else None)
        for k, (s, phi, p) in enumerate(runs(out, name)):
            ax.plot(phi, [x / 1e3 for x in p], color="C1", lw=0.8, ls="--", label=label if k == 0 else None)
        ax.invert_xaxis()
        ax.set_ylabel(r"$P_x$ [kPa]")
        ax.legend(fontsize=7)
        if row == len(curves) - 1:
            ax.set_xlabel(r"$\phi$ (stretching: right to left)")
    ax = fig.add_subplot(1, 2, 2)
    mb, eb = statistics.mean(b), statistics.stdev(b) / math.sqrt(len(b)) if len(b) > 1 else 0.0
    for k, (name, label, law) in enumerate(present):
        v = [s["tensile_strength_Pa"] for s, _, _ in runs(out, name)]
        m = statistics.mean(v)
        e = statistics.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else 0.0
        ratio = m / mb
        err = ratio * math.hypot(e / m, eb / mb)
        ax.errorbar([k], [ratio], yerr=[err], fmt="o", color="C0", label="dustagg, mean over seeds" if k == 0 else None)
        ax.plot([k - 0.3, k + 0.3], [law, law], color="C3", label="the paper's law" if k == 0 else None)
    ax.set_xticks(range(len(present)))
    ax.set_xticklabels([l for _, l, _ in present], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("P_max / baseline's P_max")
    ax.set_title(f"baseline: {mb:.0f} +- {eb:.0f} Pa (n = {len(b)})", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
