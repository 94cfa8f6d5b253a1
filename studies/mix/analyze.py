"""The mix study's analysis: the tensile strength of ice/silicate mixes (N = 1024, both of
0.1 um, phi_init 0.2) against the share of silicate by number, beside two readings of the
law: the linear interpolation between the pure ends, the geometric one
P_ice^(1 - x) P_silicate^x, and the law's F_c averaged over the contacts of a random mix, P(x) = P_ice <gamma>(x)/gamma_ice with
<gamma>(x) = (1 - x)^2 gamma_ii + 2x(1 - x) sqrt(gamma_ii gamma_ss) + x^2 gamma_ss
(each pair's gamma the geometric mean, docs/physics.md).

    /usr/bin/python3 studies/mix/analyze.py [--out DIR] [--png FILE]

Reads the kept runs (ends/ and mix/, runs/*/summary.json) and writes DIR/mix.csv: per
silicate fraction, the seeds, mean and standard error of P_max, and the three readings. DIR
defaults to this folder."""
import glob
import math
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import dustagg  # noqa: E402
from dustagg import laws  # noqa: E402


def load():
    """silicate number fraction -> [P_max]."""
    out = {}
    for path in sorted(glob.glob(os.path.join(HERE, "ends", "runs", "*", "summary.json"))):
        s = dustagg.read_run(os.path.dirname(path)).summary
        out.setdefault(0.0 if s["material"] == "ice" else 1.0, []).append(s["tensile_strength_Pa"])
    for path in sorted(glob.glob(os.path.join(HERE, "mix", "runs", "*", "summary.json"))):
        s = dustagg.read_run(os.path.dirname(path)).summary
        out.setdefault(round(s["mix"]["number_fraction"], 2), []).append(s["tensile_strength_Pa"])
    return out


def analyze(out_dir):
    runs = load()
    if 0.0 not in runs or 1.0 not in runs:
        return []
    P_ice, P_sil = statistics.mean(runs[0.0]), statistics.mean(runs[1.0])
    g_i, g_s = laws.ICE.surface_energy_J_m2, laws.SILICATE.surface_energy_J_m2
    rows = []
    for x in sorted(runs):
        p = runs[x]
        g_mean = (1 - x) ** 2 * g_i + 2 * x * (1 - x) * math.sqrt(g_i * g_s) + x * x * g_s
        rows.append({"silicate_number_fraction": x, "seeds": len(p), "P_max_mean_Pa": round(statistics.mean(p), 1),
                     "P_max_se_Pa": round(statistics.stdev(p) / math.sqrt(len(p)), 1) if len(p) > 1 else "",
                     "linear_between_ends_Pa": round((1 - x) * P_ice + x * P_sil, 1),
                     "ice_times_mean_gamma_Pa": round(P_ice * g_mean / g_i, 1),
                     "geometric_between_ends_Pa": round(P_ice ** (1 - x) * P_sil ** x, 1)})
    dustagg.write_csv(os.path.join(out_dir, "mix.csv"), rows)
    return rows


def plot(rows, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = [r["silicate_number_fraction"] for r in rows]
    fig, ax = plt.subplots(figsize=(6.5, 4.3))
    ax.errorbar(x, [r["P_max_mean_Pa"] for r in rows], yerr=[r["P_max_se_Pa"] or 0.0 for r in rows], fmt="o", color="k",
                capsize=3, label="dustagg, N = 1024, 3 seeds")
    ax.plot(x, [r["linear_between_ends_Pa"] for r in rows], "--", color="C0", label="linear between the ends")
    ax.plot(x, [r["ice_times_mean_gamma_Pa"] for r in rows], ":", color="C3", label=r"ice $\times\ \langle\gamma\rangle/\gamma_{\rm ice}$ (contacts of a random mix)")
    ax.plot(x, [r["geometric_between_ends_Pa"] for r in rows], "-", color="C2", lw=1, label="geometric between the ends")
    ax.set_yscale("log")
    ax.set_xlabel("silicate monomers by number (both 0.1 um)")
    ax.set_ylabel(r"$P_{\max}$ at $\phi_{\rm init}$ = 0.2 [Pa]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=150)


def main():
    args = dustagg.analysis_arguments(__doc__, HERE)
    rows = analyze(args.out)
    for r in rows:
        print(f"silicate fraction {r['silicate_number_fraction']}: P_max {r['P_max_mean_Pa']} +- {r['P_max_se_Pa']} Pa "
              f"({r['seeds']} seeds); linear {r['linear_between_ends_Pa']}, ice x <gamma> {r['ice_times_mean_gamma_Pa']}, "
              f"geometric {r['geometric_between_ends_Pa']}")
    if args.png and rows:
        plot(rows, args.png)


if __name__ == "__main__":
    main()
