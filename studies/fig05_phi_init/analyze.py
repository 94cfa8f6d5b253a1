"""The Fig. 5 study's analysis: the tensile strength of ice BCCAs of N = 16384 against
phi_init by the default protocol, from the kept runs (runs/*/summary.json), fitted to
P_max = C F_c/r0^2 phi_init^beta over the points whose every stretch reached its maximum.

    /usr/bin/python3 studies/fig05_phi_init/analyze.py [--out DIR] [--png FILE]

Writes DIR/fig05_runs.csv (one row per run: seed, phi_init, P_max, the peak of the windows'
moving mean over +-0.5% of strain (dustagg.stress_peaks), the largest mean over the strain
of the paper's 10,000-step windows, where the maximum came,
whether the stretch stopped with its stress still at its maximum, and P_max times the box's
cross-section over F_c: the strands at the pull-off force that would carry it, and whether
that is under MIN_STRANDS_LOADED: no load taken), DIR/fig05.csv (per
phi_init: seeds, mean, sd, ratio to the paper's law) and DIR/fig05_fit.json (beta and C over
the true maxima, per seed and over the point means; the fit over every point beside it);
DIR defaults to this folder. A stretch that stopped with its maximum among its last
stop_windows_below windows gives a lower bound, not a strength, and is left out of the fit.
And DIR/fig05_v_b.csv: the same aggregates at phi_init 0.3 and 0.5 stretched at v_b = 0.1
c_s,eff(phi_init) (runs_v_b_0.1cs/, the default before v_b was held to 0.1 v_break, 0.12 and
0.20 v_break there) beside the default's runs, seed by seed. And DIR/fig05_n4096_low.csv: the
two loosest points at N = 4096 (low_phi_n4096/), run by run, as fig05_runs.csv; and
DIR/fig05_n16384_low.csv: phi_init 0.02 and 0.01 at N = 16384 stretched on past 0.4 phi_init
(low_phi_n16384/, lowest_phi_n16384/), with in fig05_fit.json the fit over the maxima with
those points added."""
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


def maximum_at_stop(run):
    """Whether the stretch ended with its maximum among its last stop_windows_below windows
    (summary.json says so; runs from before the flag are judged from their stress table)."""
    st = run.summary["stretch"]
    if "maximum_at_stop" in st:
        return bool(st["maximum_at_stop"])
    windows = len(run.stress["phi"])
    return windows - 1 - st["window_at_max"] < run.config["stretch"]["stop_windows_below"]


def strands(run):
    """P_max times the box's cross-section over F_c: how many strands, each at the pull-off force,
    would carry the largest stress. The box is cubic at the stretch's start and only x grows,
    so the cross-section is L0^2 with L0 = Lx phi/phi_init in any window."""
    side_m = run.stress["Lx_m"][0] * run.stress["phi"][0] / run.phi_init
    return run.tensile_strength * side_m**2 / laws.ICE.pull_off_force_N


# A largest window below this share of one pull-off force across the box's section has loaded
# no contact: the stress was still at its noise (0.2-0.7 Pa at phi_init 0.01). Before the
# stretch's stop waited for a load (stop_stress_floor_Fc, the same 0.05), the study's stop at
# half the maximum took a fluctuation of it for a peak; since, such a stretch goes on to 0.1
# phi_init. Either way the run measures no strength.
MIN_STRANDS_LOADED = 0.05


# The box lengthening over one of the paper's stress windows: 10,000 steps of 1.9e-11 s with
# each face at v_b = 0.1 m/s (L_x = L0 + 2 v_b t, its Eq. 10).
PAPER_WINDOW_LENGTHENING_M = 10_000 * 1.9e-11 * 2 * 0.1


def paper_window_maximum(run):
    """The largest stress averaged over the strain of 10,000 of the paper's steps in this run's
    box (at N = 16384 the paper's own box): block means of this run's windows, the blocks
    starting at the stretch's first window."""
    strain = PAPER_WINDOW_LENGTHENING_M / run.stress["Lx_m"][0]
    k = max(1, round(strain / run.summary["stretch"]["window_strain"]))
    p = run.stress["tensile_stress_x_Pa"]
    n = len(p) // k
    return max(statistics.mean(p[i * k:(i + 1) * k]) for i in range(n)) if n else max(p)


def run_rows(path):
    rows = []
    for run in dustagg.read_sweep(path).runs():
        seed = int(os.path.basename(run.path).split("_s")[-1])
        phi = run.phi_init
        n_strands = strands(run)
        rows.append({"run": os.path.basename(run.path), "seed": seed, "phi_init": round(phi, 6),
                     "P_max_Pa": round(run.tensile_strength, 2),
                     "moving_mean_peak_Pa": round(dustagg.stress_peaks(run).moving_mean_peak_Pa, 2),
                     "paper_window_peak_Pa": round(paper_window_maximum(run), 2),
                     "phi_at_max_over_phi_init": round(run.summary["phi_at_max"] / phi, 4),
                     "phi_final_over_phi_init": round(run.summary["stretch"]["phi_final"] / phi, 4),
                     "maximum_at_stop": maximum_at_stop(run),
                     "stretch_steps": run.summary["stretch"]["steps"],
                     "strands_at_F_c": round(n_strands, 2),
                     "stopped_unloaded": n_strands < MIN_STRANDS_LOADED})
    return sorted(rows, key=lambda r: (r["phi_init"], r["seed"]))


def point_rows(runs):
    points = {}
    for r in runs:
        points.setdefault(r["phi_init"], []).append(r)
    out = []
    for phi, rs in sorted(points.items()):
        p = [r["P_max_Pa"] for r in rs]
        m = statistics.mean(p)
        law = laws.tensile_strength(laws.ICE, phi)
        out.append({"phi_init": phi, "seeds": " ".join(str(r["seed"]) for r in rs), "n": len(rs),
                    "P_max_mean_Pa": round(m, 1), "P_max_sd_Pa": round(statistics.stdev(p), 1) if len(p) > 1 else 0.0,
                    "law_Pa": round(law, 1), "ratio_to_law": round(m / law, 3),
                    "phi_at_max_over_phi_init": round(statistics.mean(r["phi_at_max_over_phi_init"] for r in rs), 3),
                    "lower_bounds": sum(r["maximum_at_stop"] for r in rs)})
    return out


def fit(phis, strengths):
    """beta and C by least squares of ln P_max against ln phi_init; beside them C with beta held at
    the paper's 1.8 (C is the law's value at phi_init = 1, far outside the points, so the free
    fit's C moves with its beta; at a fixed beta it is the points' mean height over the law)."""
    P0, beta, s_lnP0, s_beta = laws.fit_power_law(phis, strengths)
    C = laws.prefactor_C(laws.ICE, P0)
    ln_over_law = [math.log(p / laws.tensile_strength(laws.ICE, phi)) for phi, p in zip(phis, strengths)]
    C_fixed = laws.PAPER_C * math.exp(statistics.mean(ln_over_law))
    s_fixed = C_fixed * statistics.stdev(ln_over_law) / math.sqrt(len(phis)) if len(phis) > 1 else 0.0
    return {"beta": round(beta, 3), "beta_sigma": round(s_beta, 3), "C": round(C, 4), "C_sigma": round(C * s_lnP0, 4),
            "C_at_paper_beta": round(C_fixed, 4), "C_at_paper_beta_sigma": round(s_fixed, 4), "phi_init": phis}


def fits(runs, points):
    true_points = [p for p in points if p["lower_bounds"] == 0]
    out = {"paper": {"beta": laws.PAPER_BETA, "C": laws.PAPER_C},
           "true_maxima": {**fit([p["phi_init"] for p in true_points], [p["P_max_mean_Pa"] for p in true_points]),
                           "seeds": sorted({r["seed"] for r in runs})},
           "every_point": fit([p["phi_init"] for p in points], [p["P_max_mean_Pa"] for p in points]),
           # The same maxima read from the windows' moving mean over +-0.5% of strain
           # (dustagg.stress_peaks), which does not ride on the windows' scatter.
           "true_maxima_moving_mean": fit([p["phi_init"] for p in true_points],
                                          [statistics.mean(r["moving_mean_peak_Pa"] for r in runs if r["phi_init"] == p["phi_init"])
                                           for p in true_points]),
           # ... and over the strain of the paper's 10,000-step windows (0.34-0.74% at N = 16384)
           "true_maxima_paper_windows": fit([p["phi_init"] for p in true_points],
                                            [statistics.mean(r["paper_window_peak_Pa"] for r in runs if r["phi_init"] == p["phi_init"])
                                             for p in true_points]),
           "per_seed": {}}
    phis = [p["phi_init"] for p in true_points]
    for seed in sorted({r["seed"] for r in runs}):
        mine = {r["phi_init"]: r["P_max_Pa"] for r in runs if r["seed"] == seed and not r["maximum_at_stop"]}
        if all(phi in mine for phi in phis):  # a seed with every point of the fit
            out["per_seed"][str(seed)] = fit(phis, [mine[phi] for phi in phis])
    return out


def v_b_rows(runs):
    """Per phi_init and seed: P_max at v_b = 0.1 c_s,eff (runs_v_b_0.1cs/) and by the default."""
    default = {(r["phi_init"], r["seed"]): r for r in runs}
    rows = []
    for path in sorted(glob.glob(os.path.join(HERE, "runs_v_b_0.1cs", "*", "summary.json"))):
        run = dustagg.read_run(os.path.dirname(path))
        seed = int(os.path.basename(run.path).split("_s")[-1])
        key = (round(run.phi_init, 6), seed)
        if key not in default:
            continue
        d = dustagg.read_run(os.path.join(HERE, "runs", default[key]["run"]))
        rows.append({"phi_init": key[0], "seed": seed,
                     "v_b_fast_m_s": round(run.summary["stretch"]["boundary_speed_m_s"], 5),
                     "P_max_fast_Pa": round(run.tensile_strength, 1),
                     "v_b_default_m_s": round(d.summary["stretch"]["boundary_speed_m_s"], 5),
                     "P_max_default_Pa": round(d.tensile_strength, 1),
                     "default_over_fast": round(d.tensile_strength / run.tensile_strength, 4)})
    return sorted(rows, key=lambda r: (r["phi_init"], r["seed"]))


def low_phi_runs(folders, n, csv_path):
    """The runs kept in HERE/folder for each folder (none if it holds none), written to csv_path
    and printed."""
    if isinstance(folders, str):
        folders = (folders,)
    rows = []
    for folder in folders:
        path = os.path.join(HERE, folder)
        rows += run_rows(path) if os.path.isdir(os.path.join(path, "runs")) else []
    rows.sort(key=lambda r: (r["phi_init"], r["seed"]))
    if rows:
        dustagg.write_csv(csv_path, rows)
    for r in rows:
        law = laws.tensile_strength(laws.ICE, r["phi_init"])
        print(f"N = {n}, phi_init {r['phi_init']}, seed {r['seed']}: P_max {r['P_max_Pa']} Pa, "
              f"{r['P_max_Pa'] / law:.3f} of the law, maximum at {r['phi_at_max_over_phi_init']} phi_init")
    return rows


def fit_with_low_point(points, low):
    """The fit over the maxima with, for each low phi_init, the mean of its runs that reached their
    maximum added (None if none did)."""
    done = [r for r in low if not r["maximum_at_stop"] and not r["stopped_unloaded"]]
    if not done:
        return None
    true_points = [p for p in points if p["lower_bounds"] == 0]
    low_phis = sorted({r["phi_init"] for r in done})
    low_means = [statistics.mean(r["P_max_Pa"] for r in done if r["phi_init"] == phi) for phi in low_phis]
    seeds = [sorted(r["seed"] for r in done if r["phi_init"] == phi) for phi in low_phis]
    return {**fit(low_phis + [p["phi_init"] for p in true_points], low_means + [p["P_max_mean_Pa"] for p in true_points]),
            # one phi_init: its seeds as a list (the form the committed tables have); several: one list each
            "low_seeds": seeds[0] if len(seeds) == 1 else seeds}


def plot(png, runs, points, f, low, low16):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(6, 4.5))
    phi = np.geomspace(0.008, 0.6, 100)
    ax.plot(phi, laws.tensile_strength(laws.ICE, phi), "k--", label="the paper: C = 0.12, beta = 1.8")
    t = f["true_maxima"]
    ax.plot(phi, laws.tensile_strength(laws.ICE, phi, C=t["C"], beta=t["beta"]), "C0-",
            label=f"fit to the maxima: C = {t['C']:.3f}, beta = {t['beta']:.2f}")
    for bound, marker, label in ((False, "o", "runs (seeds)"), (True, "^", "lower bounds: still rising at the stop")):
        rs = [r for r in runs if r["maximum_at_stop"] == bound]
        if rs:
            ax.plot([r["phi_init"] for r in rs], [r["P_max_Pa"] for r in rs], marker, color="C1" if bound else "C0",
                    ms=5, alpha=0.7, ls="none", label=label)
    if low:
        ax.plot([r["phi_init"] for r in low if not r["stopped_unloaded"]],
                [r["P_max_Pa"] for r in low if not r["stopped_unloaded"]], "s", mfc="none", color="C2",
                ms=6, ls="none", label="N = 4096 (phi_init 0.01, 0.02)")
    if low16:
        loaded = [r for r in low16 if not r["stopped_unloaded"]]
        ax.plot([r["phi_init"] for r in loaded], [r["P_max_Pa"] for r in loaded], "D", color="C3", ms=6, ls="none",
                label=f"N = 16384 at {', '.join(f'{phi:g}' for phi in sorted({r['phi_init'] for r in loaded}))}, "
                      "stretched on past 0.4 phi_init")
    unloaded = [r for r in low + low16 if r["stopped_unloaded"]]
    if unloaded:
        ax.plot([r["phi_init"] for r in unloaded], [max(r["P_max_Pa"], 1e-3) for r in unloaded], "x", color="0.4", ms=6,
                ls="none", label="no load taken (no strength)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("phi_init")
    ax.set_ylabel("tensile strength P_max [Pa]")
    ax.set_title("Fig. 5: ice BCCAs, N = 16384, r0 = 0.1 um, default protocol", fontsize=10)
    ax.legend(fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    args = dustagg.analysis_arguments(__doc__, HERE)
    runs = run_rows(HERE)
    points = point_rows(runs)
    f = fits(runs, points)
    dustagg.write_csv(os.path.join(args.out, "fig05_runs.csv"), runs)
    dustagg.write_csv(os.path.join(args.out, "fig05.csv"), points)
    low = low_phi_runs("low_phi_n4096", 4096, os.path.join(args.out, "fig05_n4096_low.csv"))
    # phi_init 0.02 (low_phi_n16384/) and 0.01 (lowest_phi_n16384/), stretched on
    low16 = low_phi_runs(("low_phi_n16384", "lowest_phi_n16384"), 16384, os.path.join(args.out, "fig05_n16384_low.csv"))
    with_low = fit_with_low_point(points, low16)
    if with_low:
        f["true_maxima_with_low_n16384"] = with_low
    checks = v_b_rows(runs)
    if checks:
        dustagg.write_csv(os.path.join(args.out, "fig05_v_b.csv"), checks)
        for phi in sorted({r["phi_init"] for r in checks}):
            q = [r["default_over_fast"] for r in checks if r["phi_init"] == phi]
            print(f"phi_init {phi}: P_max at the default v_b over at 0.1 c_s,eff: {statistics.mean(q):.3f} ({len(q)} seeds)")
    with open(os.path.join(args.out, "fig05_fit.json"), "w") as fh:
        json.dump(f, fh, indent=2)
        fh.write("\n")
    for p in points:
        print(f"phi_init {p['phi_init']:<5} n {p['n']} P_max {p['P_max_mean_Pa']:>10.1f} +- {p['P_max_sd_Pa']:<8} Pa "
              f"law {p['law_Pa']:>9.1f} ratio {p['ratio_to_law']:<6} lower bounds {p['lower_bounds']}")
    t = f["true_maxima"]
    print(f"fit over the maxima (phi_init {t['phi_init']}): beta {t['beta']} +- {t['beta_sigma']}, "
          f"C {t['C']} +- {t['C_sigma']}")
    if args.png:
        plot(args.png, runs, points, f, low, low16)


if __name__ == "__main__":
    main()
