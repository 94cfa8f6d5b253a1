#!/usr/bin/python3
"""The fit P_max = P0 phi_init^beta of a sweep, again with some runs' maxima taken from
re-stretches of the same aggregates with shorter stress windows (issue 4: at phi_init 0.3
and 0.5 the paper's 10,000-step windows do not resolve the peak at N = 4096).

  /usr/bin/python3 python/window_fit.py SWEEP_RUNS_DIR WINDOW_RUNS_DIR [--at 0.3 0.5] [--json OUT.json]
                                        [--png OUT.png]

SWEEP_RUNS_DIR holds the sweep's runs (pK_sS/summary.json); WINDOW_RUNS_DIR holds runs of the
same ids, stretched from the same compressed states with a shorter average_steps. For each
phi_init (or only those given with --at) it prints the mean P_max over seeds with the sweep's windows and with the shorter
ones wherever a re-stretch exists (with --only-restretched: only the re-stretched runs at
those phi_init, e.g. runs from another compression of some of the seeds), and fits both sets
of means the way `dustagg sweep` does
(unweighted least squares of ln P_max on ln phi_init; errors from the scatter), with
C = P0 r0^2 / F_c, F_c = 3 pi gamma R, R = r0 / 2.
"""
import argparse
import json
import math
import os
import statistics

from figures import law as paper_law


def load(dirname):
    runs = {}
    for rid in sorted(os.listdir(dirname)):
        path = os.path.join(dirname, rid, "summary.json")
        if os.path.isfile(path):
            with open(path) as f:
                runs[rid] = json.load(f)
    return runs


def fit(phis, ps):
    u = [math.log(x) for x in phis]
    v = [math.log(y) for y in ps]
    n = len(u)
    su, sv = sum(u), sum(v)
    suu = sum(a * a for a in u)
    suv = sum(a * b for a, b in zip(u, v))
    det = n * suu - su * su
    b = (n * suv - su * sv) / det
    ln_a = (suu * sv - su * suv) / det
    chi2 = sum((vv - ln_a - b * uu) ** 2 for uu, vv in zip(u, v))
    scale = chi2 / (n - 2) if n > 2 else 0.0
    return math.exp(ln_a), b, math.sqrt(scale * n / det), math.sqrt(scale * suu / det)


def plot(png, table, fits, law):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.5))
    phis = [t["phi_init"] for t in table]
    for (name, fit), key, color, dx in zip(fits.items(), ("P_max", "P_max_short"), ("C0", "C1"), (0.97, 1.03)):
        means = [t[key + "_mean_Pa"] for t in table]
        sds = [t[key + "_std_Pa"] for t in table]
        ax.errorbar([p * dx for p in phis], means, yerr=sds, fmt="o", color=color, capsize=3,
                    label=f"{name}: beta = {fit['beta']:.2f} +- {fit['beta_sigma']:.2f}, C = {fit['C']:.3f}")
        xs = [min(phis) * 0.8, max(phis) * 1.2]
        ax.plot(xs, [fit["P0_Pa"] * x ** fit["beta"] for x in xs], color=color, lw=0.8)
    xs = [min(phis) * 0.8, max(phis) * 1.2]
    ax.plot(xs, [law(x) for x in xs], "k--", lw=1, label=r"paper: $0.12\,F_c/r_0^2\,\phi^{1.8}$")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\phi_{\rm init}$")
    ax.set_ylabel(r"$P_{\rm max}$ [Pa] (mean and sd over seeds)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    print(f"wrote {png}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep_runs")
    ap.add_argument("window_runs")
    ap.add_argument("--at", type=float, nargs="+", help="take re-stretches only at these phi_init")
    ap.add_argument("--only-restretched", action="store_true",
                    help="in the second set, leave out the runs of those phi_init that have no re-stretch")
    ap.add_argument("--json", help="also write the table and both fits here")
    ap.add_argument("--png", help="also plot both sets of means, their fits and the paper's law here")
    args = ap.parse_args()
    sweep, window = load(args.sweep_runs), load(args.window_runs)
    if not sweep:
        raise SystemExit(f"no runs with summary.json in {args.sweep_runs}")
    points = {}
    for rid, s in sweep.items():
        key = round(s["phi_init"], 6)
        w = window.get(rid)
        if args.at is not None and not any(abs(s["phi_init"] - a) < 1e-6 for a in args.at):
            w = None
        if w is not None and abs(w["phi_init"] - s["phi_init"]) > 1e-9:
            raise SystemExit(f"{rid}: the re-stretch starts at phi {w['phi_init']}, the sweep's run at {s['phi_init']}")
        points.setdefault(key, []).append((rid, s, w))
    r0, gamma = next(iter(sweep.values()))["r0_m"], next(iter(sweep.values()))["gamma_J_m2"]
    F_c = 3 * math.pi * gamma * (r0 / 2)
    law = lambda phi: paper_law(gamma, r0, phi)
    print(f"{'phi_init':>8s} {'n':>2s} {'P_max, sweep windows [Pa]':>28s} {'/law':>5s} "
          f"{'re-stretched':>12s} {'P_max, shorter where re-stretched [Pa]':>40s} {'/law':>5s}")
    table, phis, mean_sweep, mean_short = [], [], [], []
    for phi in sorted(points):
        runs = points[phi]
        a = [s["tensile_strength_Pa"] for _, s, _ in runs]
        b = [(w or s)["tensile_strength_Pa"] for _, s, w in runs]
        if args.only_restretched and any(w is not None for _, _, w in runs):
            b = [w["tensile_strength_Pa"] for _, _, w in runs if w is not None]
        n_re = sum(1 for _, _, w in runs if w is not None)
        sd = lambda x: statistics.stdev(x) if len(x) > 1 else 0.0
        ma, mb = statistics.mean(a), statistics.mean(b)
        print(f"{phi:8.3f} {len(a):2d} {ma:14.0f} +- {sd(a):9.0f} {ma / law(phi):5.2f} {n_re:12d} "
              f"{mb:26.0f} +- {sd(b):9.0f} {mb / law(phi):5.2f}")
        table.append({"phi_init": phi, "n": len(a), "re_stretched": n_re,
                      "windows": sorted({(w or s)["stretch"]["average_steps"] for _, s, w in runs}),
                      "P_max_mean_Pa": ma, "P_max_std_Pa": sd(a),
                      "P_max_short_mean_Pa": mb, "P_max_short_std_Pa": sd(b)})
        phis.append(phi); mean_sweep.append(ma); mean_short.append(mb)
    fits = {}
    for name, ys in (("sweep windows", mean_sweep), ("shorter where re-stretched", mean_short)):
        P0, beta, s_beta, s_lnP0 = fit(phis, ys)
        C = P0 * r0**2 / F_c
        fits[name] = {"P0_Pa": P0, "beta": beta, "beta_sigma": s_beta, "C": C, "C_sigma": C * s_lnP0}
        print(f"fit, {name}: beta = {beta:.2f} +- {s_beta:.2f}, C = {C:.3f} +- {C * s_lnP0:.3f}")
    if args.png:
        plot(args.png, table, fits, law)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"points": table, "fits": fits}, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
