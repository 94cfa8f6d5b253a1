#!/usr/bin/python3
"""Two stretches of the same compressed aggregate, seed by seed, compared through their
stress.csv and summary.json: the strengths' ratio (B over A), where the maximum came, how far
apart the two stress curves lie (window by window, in units of A's strength), and the ratio of
the energy dissipated by the end of A's stretch, and where a run kept its thermo.tsv, how far
its energy balance drifted (in units of the boundary work). Windows are matched by their filling factor
(the box's length), so that the two may use different time steps as long as their windows
span the same time, as scripts/dt_check_N1024.sh arranges.

  /usr/bin/python3 python/compare_stretches.py A_PATTERN B_PATTERN SEED...

A_PATTERN and B_PATTERN name a run folder with {seed} in place of the seed, e.g.
results/floor_check_N1024/runs/p1_s{seed} and results/dt_check_N1024/s{seed}_dt0.2.
"""
import csv
import json
import math
import os
import statistics
import sys


def read_stress(folder):
    with open(os.path.join(folder, "stress.csv")) as f:
        rows = list(csv.DictReader(f))
    phi = [float(r["phi"]) for r in rows]
    p = [float(r["Px_Pa"]) for r in rows]
    diss = [sum(float(r[k]) for k in r if k.startswith("diss_")) for r in rows]
    return phi, p, diss


def energy_drift(folder):
    """The largest change of the energy balance (kinetic + elastic + dissipated - boundary
    work) over the run, in units of the largest boundary work done by then, from thermo.tsv;
    None where the run kept no thermo.tsv."""
    path = os.path.join(folder, "thermo.tsv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    b0 = float(rows[0]["balance_J"])
    work = max(abs(float(r["boundary_work_J"])) for r in rows)
    return max(abs(float(r["balance_J"]) - b0) for r in rows) / work


def main(argv):
    if len(argv) < 4:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    a_pat, b_pat, seeds = argv[1], argv[2], argv[3:]
    print("seed\tP_max A [Pa]\tP_max B [Pa]\tB/A\tphi_at_max A\tphi_at_max B\tcurves: max |dP|/P_max A\t"
          "rms dP/P_max A\tdissipated B/A\twindows\tenergy drift A\tenergy drift B")
    ratios, rms_all = [], []
    for s in seeds:
        a_dir, b_dir = a_pat.format(seed=s), b_pat.format(seed=s)
        sa, sb = (json.load(open(os.path.join(d, "summary.json"))) for d in (a_dir, b_dir))
        phi_a, p_a, d_a = read_stress(a_dir)
        phi_b, p_b, d_b = read_stress(b_dir)
        n = min(len(phi_a), len(phi_b))
        # Same windows: the same filling factor (the same box length) to 1e-4; a window one step
        # apart at 0.1 t_c differs by about 1e-6.
        if any(abs(phi_a[k] - phi_b[k]) > 1e-4 * phi_a[k] for k in range(n)):
            print("seed %s: the two stretches' windows do not match in phi" % s, file=sys.stderr)
            return 1
        pmax = sa["tensile_strength_Pa"]
        dp = [(p_b[k] - p_a[k]) / pmax for k in range(n)]
        rms = math.sqrt(sum(x * x for x in dp) / n)
        r = sb["tensile_strength_Pa"] / pmax
        ratios.append(r)
        rms_all.append(rms)
        drifts = ["%.2e" % d if d is not None else "-" for d in (energy_drift(a_dir), energy_drift(b_dir))]
        print("%s\t%.5g\t%.5g\t%.3f\t%.4f\t%.4f\t%.3f\t%.3f\t%.3f\t%d\t%s\t%s" % (
            s, pmax, sb["tensile_strength_Pa"], r, sa["phi_at_max"], sb["phi_at_max"],
            max(abs(x) for x in dp), rms, d_b[n - 1] / d_a[n - 1], n, drifts[0], drifts[1]))
    if len(ratios) > 1:
        mean = statistics.mean(ratios)
        se = statistics.stdev(ratios) / math.sqrt(len(ratios))
        print("B/A over %d seeds: %.3f +- %.3f (mean +- standard error); curves' rms difference %.3f of P_max "
              "(mean over seeds)" % (len(ratios), mean, se, statistics.mean(rms_all)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
