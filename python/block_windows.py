#!/usr/bin/python3
"""A sweep's tensile strengths with its stress windows and with longer ones made of blocks of
them (issue 4): a run averaged over 1,000-step windows gives the maximum of 10,000-step
windows too, as the largest mean of ten consecutive windows from the start of the stretch.

  /usr/bin/python3 python/block_windows.py SWEEP_DIR [--blocks 10] [--json OUT.json]

Reads SWEEP_DIR/table.csv (the points and their grid values) and SWEEP_DIR/runs/pK_sS/
(stress.csv, summary.json). Prints, per point, the mean and standard deviation over seeds of
P_max with the run's windows and with blocks of BLOCKS windows, and their ratio to the
paper's law 0.12 F_c/r0^2 phi_init^1.8 (F_c = 3 pi gamma R, R = r0 / 2).
"""
import argparse
import csv
import glob
import json
import os
import statistics

from figures import law as paper_law


def stress_series(path):
    with open(path) as f:
        return [float(r["Px_Pa"]) for r in csv.DictReader(f)]


def block_max(p, blocks):
    """Largest mean of `blocks` consecutive windows, blocks aligned with the first window (as a
    run with windows `blocks` times longer would have them); a last, incomplete block is left
    out, as a run leaves out its last, incomplete window."""
    means = [sum(p[k:k + blocks]) / blocks for k in range(0, len(p) - blocks + 1, blocks)]
    if not means:
        raise ValueError("fewer windows than one block")
    return max(means)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--blocks", type=int, default=10)
    ap.add_argument("--json")
    args = ap.parse_args()
    with open(os.path.join(args.sweep_dir, "table.csv")) as f:
        points = list(csv.DictReader(f))
    if not points:
        raise SystemExit(f"{args.sweep_dir}/table.csv lists no point")
    fixed = {"point", "phi_init", "r0_m", "gamma_J_m2", "n", "P_max_mean_Pa", "P_max_std_Pa", "phi_at_max_mean"}
    keys = [k for k in points[0] if k not in fixed]
    out = []
    print(" ".join(f"{k:>12s}" for k in keys) +
          f" {'n':>2s} {'windows':>7s} {'P_max [Pa]':>20s} {'/law':>5s} {'x' + str(args.blocks):>7s}"
          f" {'P_max [Pa]':>20s} {'/law':>5s} {'ratio':>5s}")
    for pt in points:
        phi, r0, gamma = float(pt["phi_init"]), float(pt["r0_m"]), float(pt["gamma_J_m2"])
        law = paper_law(gamma, r0, phi)
        native, blocked, windows = [], [], set()
        for d in sorted(glob.glob(os.path.join(args.sweep_dir, "runs", f"p{pt['point']}_s*"))):
            if not os.path.isfile(os.path.join(d, "summary.json")):
                continue
            with open(os.path.join(d, "summary.json")) as f:
                s = json.load(f)
            p = stress_series(os.path.join(d, "stress.csv"))
            # The run's own maximum is the largest window of stress.csv: a check of the reading.
            if abs(max(p) - s["tensile_strength_Pa"]) > 1e-9 * abs(s["tensile_strength_Pa"]):
                raise SystemExit(f"{d}: stress.csv's largest window is not summary.json's tensile strength")
            native.append(max(p))
            blocked.append(block_max(p, args.blocks))
            windows.add(s["stretch"]["average_steps"])
        if not native:
            continue
        sd = lambda x: statistics.stdev(x) if len(x) > 1 else 0.0
        a, b = statistics.mean(native), statistics.mean(blocked)
        w = ",".join(str(x) for x in sorted(windows))
        print(" ".join(f"{pt[k]:>12.12s}" for k in keys) +
              f" {len(native):2d} {w:>7s} {a:10.0f} +- {sd(native):6.0f} {a / law:5.2f} {args.blocks:>7d}"
              f" {b:10.0f} +- {sd(blocked):6.0f} {b / law:5.2f} {a / b:5.2f}")
        out.append({**{k: pt[k] for k in keys}, "phi_init": phi, "n": len(native), "windows": sorted(windows),
                    "P_max_Pa": native, "P_max_blocks_Pa": blocked, "blocks": args.blocks,
                    "law_Pa": law})
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
