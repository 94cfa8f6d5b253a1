"""The parameter study's analysis: P_max at phi_init = 0.1 (and 0.2, 0.3 for gamma, r0 and
xi_crit; N = 4096, three seeds, the default protocol) against one input at a time, from the summary.json of every kept run
(<sweep>/runs/*/summary.json), beside the paper's law 0.12 F_c/r0^2 phi_init^1.8 (which
scales as gamma/r0 and does not depend on xi_crit, k_n or N).

    /usr/bin/python3 studies/parameters/analyze.py [--out DIR] [--png FILE]

Writes DIR/parameters.csv: per sweep, value and phi_init, the seeds, mean and sd of P_max, the law and
the ratio, and the mean ratio to the fiducial value's P_max paired by seed and phi_init (the
same BCCA); and DIR/n_peaks.csv: for Fig. 4's N at phi_init = 0.1 (this study's N = 1024,
4096 and 65536, and the N = 16384 runs of studies/fig05_phi_init and studies/fig03_fiducial),
the peak of each stress curve three ways (the largest window, which is P_max; the largest of
the windows' moving mean over +-0.5% of strain; the vertex of a parabola fitted to the windows
within +-4% of strain of that), the windows' scatter about the moving mean near the peak, and
each way's power of N;
DIR defaults to this folder. --png draws the ratios and the stress curves of seed 1."""
import glob
import json
import math
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import dustagg  # noqa: E402
from dustagg import laws  # noqa: E402

# sweep folder -> (the input it changes, where the run's summary or config has it, the fiducial value)
SWEEPS = {
    "kn": ("k_n", lambda s, c: s["k_n"], 0.01),
    "kn_strong": ("k_n (at 0.1 t_c)", lambda s, c: s["k_n"], 0.01),
    "xi": ("xi_crit [m]", lambda s, c: s["xi_crit_m"], 8e-10),
    "gamma": ("gamma [J/m^2]", lambda s, c: s["gamma_J_m2"], 0.1),
    "r0": ("r0 [m]", lambda s, c: s["r0_m"], 1e-7),
    "n": ("N", lambda s, c: s["N"], 4096),
    "n_large": ("N", lambda s, c: s["N"], 4096),
    "gamma_phi": ("gamma [J/m^2]", lambda s, c: s["gamma_J_m2"], 0.1),
    "r0_phi": ("r0 [m]", lambda s, c: s["r0_m"], 1e-7),
    "xi_phi": ("xi_crit [m]", lambda s, c: s["xi_crit_m"], 8e-10),
}


def load(folder, value_of):
    """(value, phi_init) -> {seed: (P_max, run folder, summary)} for the finished runs of one sweep."""
    out = {}
    for path in sorted(glob.glob(os.path.join(folder, "runs", "*", "summary.json"))):
        run = os.path.dirname(path)
        with open(path) as fh:
            s = json.load(fh)
        seed = int(os.path.basename(run).rsplit("_s", 1)[1])
        out.setdefault((value_of(s, None), round(s["phi_init"], 6)), {})[seed] = (s["tensile_strength_Pa"], run, s)
    return out


def analyze(root):
    rows = []
    for sweep, (name, value_of, fiducial) in SWEEPS.items():
        runs = load(os.path.join(root, sweep), value_of)
        # kn_strong pairs with the kn sweep's fiducial runs (the same BCCAs).
        base_runs = load(os.path.join(root, "kn"), SWEEPS["kn"][1]) if sweep == "kn_strong" else runs
        for value, phi in sorted(runs, key=lambda k: (k[1], k[0])):
            seeds = runs[(value, phi)]
            # Paired with the fiducial value's run of the same seed and phi_init (the same BCCA).
            base = next((v for (b, bphi), v in base_runs.items() if math.isclose(b, fiducial, rel_tol=1e-9) and bphi == phi), {})
            p = [x[0] for x in seeds.values()]
            s0 = next(iter(seeds.values()))[2]
            mat = laws.ICE.with_(radius_m=s0["r0_m"], surface_energy_J_m2=s0["gamma_J_m2"])
            law = laws.tensile_strength(mat, s0["phi_init"])
            paired = [seeds[k][0] / base[k][0] for k in seeds if k in base]
            rows.append({"sweep": sweep, "input": name, "value": value, "phi_init": phi, "n": len(p),
                         "P_max_mean_Pa": round(statistics.mean(p), 1),
                         "P_max_sd_Pa": round(statistics.stdev(p), 1) if len(p) > 1 else "",
                         "law_Pa": round(law, 1), "ratio_to_law": round(statistics.mean(p) / law, 3),
                         "ratio_to_fiducial_paired": round(statistics.mean(paired), 3) if paired else "",
                         "ratio_sd": round(statistics.stdev(paired), 3) if len(paired) > 1 else ""})
    return rows


# The N series at phi_init = 0.1 for n_peaks.csv: (label, N, folders of finished runs).
N_SERIES = [
    ("parameters/n", 1024, "n", "p0_s*"),
    ("parameters/n", 4096, "n", "p1_s*"),
    ("fig05_phi_init", 16384, os.path.join("..", "fig05_phi_init"), "p3_s*"),
    ("fig03_fiducial/n16384", 16384, os.path.join("..", "fig03_fiducial", "n16384"), "p0_s*"),
    ("parameters/n_large", 65536, "n_large", "p0_s*"),
]


def n_peaks(root):
    import numpy as np

    rows, by_n = [], {}
    for label, n, folder, pattern in N_SERIES:
        runs = [dustagg.read_run(os.path.dirname(f))
                for f in sorted(glob.glob(os.path.join(root, folder, "runs", pattern, "summary.json")))]
        runs = [r for r in runs if r.summary["N"] == n and math.isclose(r.phi_init, 0.1, rel_tol=1e-6)]
        if not runs:
            continue
        got = np.array([[q.largest_window_Pa, q.moving_mean_peak_Pa, q.parabola_peak_Pa, q.scatter_over_peak]
                        for q in map(dustagg.stress_peaks, runs)])
        by_n.setdefault(n, []).append(got)
        sd = lambda a: round(float(np.std(a, ddof=1)), 1) if len(a) > 1 else ""
        rows.append({"runs_of": label, "N": n, "seeds": len(runs),
                     "largest_window_Pa": round(float(got[:, 0].mean()), 1), "largest_window_sd_Pa": sd(got[:, 0]),
                     "moving_mean_peak_Pa": round(float(got[:, 1].mean()), 1), "moving_mean_peak_sd_Pa": sd(got[:, 1]),
                     "parabola_peak_Pa": round(float(got[:, 2].mean()), 1), "parabola_peak_sd_Pa": sd(got[:, 2]),
                     "scatter_over_peak": round(float(got[:, 3].mean()), 4)})
    # Each way's power of N: a least-squares line of ln(mean over every run at that N) on ln N.
    ns = sorted(by_n)
    if len(ns) > 1:
        means = np.array([np.vstack(by_n[n]).mean(axis=0) for n in ns])
        slope = {k: round(float(np.polyfit(np.log(ns), np.log(means[:, k]), 1)[0]), 3) for k in range(4)}
        rows.append({"runs_of": "power of N over all of them", "N": f"{ns[0]}-{ns[-1]}", "seeds": sum(len(np.vstack(by_n[n])) for n in ns),
                     "largest_window_Pa": slope[0], "largest_window_sd_Pa": "", "moving_mean_peak_Pa": slope[1],
                     "moving_mean_peak_sd_Pa": "", "parabola_peak_Pa": slope[2], "parabola_peak_sd_Pa": "",
                     "scatter_over_peak": slope[3]})
    return rows


def plot(root, rows, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sweeps = [s for s in SWEEPS if any(r["sweep"] == s for r in rows)]
    fig, axes = plt.subplots(2, len(sweeps), figsize=(3.4 * len(sweeps), 6.4), squeeze=False)
    for col, sweep in enumerate(sweeps):
        name, value_of, _ = SWEEPS[sweep]
        rs = [r for r in rows if r["sweep"] == sweep]
        ax = axes[0][col]
        for phi in sorted({r["phi_init"] for r in rs}):
            at = [r for r in rs if r["phi_init"] == phi]
            ax.errorbar([r["value"] for r in at], [r["ratio_to_law"] for r in at],
                        yerr=[(r["P_max_sd_Pa"] or 0) / r["law_Pa"] for r in at], fmt="o", capsize=3,
                        label=f"phi_init {phi:g}")
        if len({r["phi_init"] for r in rs}) > 1:
            ax.legend(fontsize=7)
        ax.axhline(1, color="k", ls="--", lw=0.8)
        ax.set(xlabel=name, ylabel="P_max / law", xscale="symlog" if sweep == "kn" else "log", title=sweep)
        if sweep == "kn":
            ax.set_xscale("symlog", linthresh=0.01)
        ax = axes[1][col]
        curves = load(os.path.join(root, sweep), value_of)
        low_phi = min(phi for _, phi in curves)
        for (value, phi), seeds in sorted(curves.items()):
            if 1 not in seeds or phi != low_phi:  # one phi_init's curves per panel
                continue
            run = dustagg.read_run(seeds[1][1])
            ax.plot(run.stress["phi"], run.stress["tensile_stress_x_Pa"] / 1e3, lw=0.7, label=f"{value:g}")
        ax.invert_xaxis()
        ax.set(xlabel="phi", ylabel=f"P_x [kPa] (seed 1, phi_init {low_phi:g})")
        ax.legend(fontsize=7, title=name, title_fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=130)


def main():
    args = dustagg.analysis_arguments(__doc__, HERE, png_help="also draw the ratios and seed 1's stress curves here")
    rows = analyze(HERE)
    if not rows:
        raise SystemExit("no finished runs kept yet: bash studies/parameters/run.sh")
    dustagg.write_csv(os.path.join(args.out, "parameters.csv"), rows)
    peak_rows = n_peaks(HERE)
    if peak_rows:
        dustagg.write_csv(os.path.join(args.out, "n_peaks.csv"), peak_rows)
        for r in peak_rows:
            print(f"{r['runs_of']:>28s} N {r['N']}: largest window {r['largest_window_Pa']}, moving mean {r['moving_mean_peak_Pa']}, "
                  f"parabola {r['parabola_peak_Pa']}, scatter {r['scatter_over_peak']}")
    for r in rows:
        print(f"{r['sweep']:>9s} {r['value']:<8g} phi_init {r['phi_init']:<4g} n {r['n']}  P_max/law {r['ratio_to_law']:.2f}  "
              f"paired ratio to the fiducial {r['ratio_to_fiducial_paired']}")
    if args.png:
        plot(HERE, rows, args.png)


if __name__ == "__main__":
    main()
