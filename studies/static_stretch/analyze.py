"""The static-stretch study's analysis: P_max against v_b / c_s,eff(phi_init) for each
material, from the summary.json of every kept run (MATERIAL/runs/*/summary.json).

    /usr/bin/python3 studies/static_stretch/analyze.py [--out DIR] [--png FILE]

Writes DIR/convergence.csv: per material, phi_init and f = v_b/c_s,eff(phi_init), the number
of seeds, mean and sd of P_max, the paper's law 0.12 F_c/r0^2 phi_init^1.8, the ratio and the mean
number of stretch steps (the cost: a stretch to the same strain takes 1/f as many); and
DIR/converged.csv: per material and phi_init, the slowest stretch measured, and the largest f
whose seed-paired P_max lies within two standard errors (at least 5%) of the slowest one's at every f below
it (the fastest stretch that is static within the seed scatter; empty where the slowest has one
seed). And DIR/dense_silicate.csv: the dense-silicate experiment (dense_silicate/run.sh), per
compression (its faces' speed over v_break = sqrt(2 E_break/m0), the coordination and the
pressure once settled at phi = 0.5) and per stretch of it (v_b over v_break, P_max and its
ratio to the law). And DIR/paper_v_b.csv: the paper's Fig. 4 (centre) as it was run, ice at r0 =
0.1 um and phi_init = 0.1 stretched at v_b = 1, 10 and 100 cm/s (ice_r0.1_paper_v_b/), per v_b
the seeds, mean and sd of P_max, the ratio to the law, and the mean and standard error of
P_max over the same seed's at 10 cm/s. DIR defaults to this folder."""
import csv
import glob
import gzip
import json
import math
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import dustagg  # noqa: E402
from dustagg import laws  # noqa: E402

MATERIALS = {  # kept folder -> the material of its runs
    "ice_r0.1": laws.ICE,
    "ice_r0.1_low_phi": laws.ICE,
    "ice_r0.3": laws.ICE.with_(radius_m=3e-7),
    "silicate": laws.SILICATE,
}


def load_runs(folder):
    """(phi_init, f, seed) -> P_max for every finished run of a kept sweep folder, and the
    same keys -> the stretch's steps."""
    out, steps = {}, {}
    for path in sorted(glob.glob(os.path.join(folder, "runs", "*", "summary.json"))):
        with open(path) as fh:
            s = json.load(fh)
        seed = int(os.path.basename(os.path.dirname(path)).rsplit("_s", 1)[1])
        key = (round(s["phi_init"], 4), round(s["stretch"]["boundary_speed_factor"], 4), seed)
        out[key] = s["tensile_strength_Pa"]
        steps[key] = s["stretch"]["steps"]
    return out, steps


def paired_shift(runs, phi, f, f_ref):
    """Mean and standard error of P(f)/P(f_ref) - 1 over the seeds that have both (the same
    compressed aggregate, so the seed scatter cancels)."""
    d = [runs[(phi, f, s)] / runs[(phi, f_ref, s)] - 1 for (p, ff, s) in runs if p == phi and ff == f and (phi, f_ref, s) in runs]
    if not d:
        return None, None, 0
    se = statistics.stdev(d) / math.sqrt(len(d)) if len(d) > 1 else math.nan
    return statistics.mean(d), se, len(d)


def analyze(root):
    table, verdicts = [], []
    for name, mat in MATERIALS.items():
        runs, steps = load_runs(os.path.join(root, name))
        for phi in sorted({k[0] for k in runs}):
            fs = sorted({k[1] for k in runs if k[0] == phi}, reverse=True)
            law = laws.tensile_strength(mat, phi)
            for f in fs:
                p = [v for k, v in runs.items() if k[0] == phi and k[1] == f]
                m = statistics.mean(p)
                n_steps = statistics.mean(v for k, v in steps.items() if k[0] == phi and k[1] == f)
                table.append({"material": name, "phi_init": phi, "f": f, "v_b_m_s": round(f * mat.sound_speed_m_s(phi), 5),
                              "n": len(p), "P_max_mean_Pa": round(m, 1),
                              "P_max_sd_Pa": round(statistics.stdev(p), 1) if len(p) > 1 else "",
                              "law_Pa": round(law, 1), "ratio_to_law": round(m / law, 3),
                              "stretch_steps_mean": int(round(n_steps))})
            f_ref = fs[-1]
            static = f_ref
            for f in fs[-2::-1]:  # from the second slowest upwards
                shift, se, n = paired_shift(runs, phi, f, f_ref)
                if shift is None or n < 2 or abs(shift) > max(2 * se, 0.05):
                    break
                static = f
            ref = [v for k, v in runs.items() if k[0] == phi and k[1] == f_ref]
            if len(ref) < 2:
                static = ""  # one seed cannot tell a shift from scatter
            verdicts.append({"material": name, "phi_init": phi, "slowest_f": f_ref, "seeds_at_slowest": len(ref),
                             "P_max_slowest_mean_Pa": round(statistics.mean(ref), 1),
                             "ratio_to_law_slowest": round(statistics.mean(ref) / laws.tensile_strength(mat, phi), 3),
                             "static_up_to_f": static})
    return table, verdicts



def dense_silicate(root):
    """Rows of dense_silicate.csv from the kept compressions (c_*/compress.tsv.gz) and
    stretches (s_<compression>_f<f>/summary.json)."""
    mat = laws.SILICATE
    v_break = mat.breaking_speed_m_s
    law = laws.tensile_strength(mat, 0.5)
    rows = []
    for comp in sorted(glob.glob(os.path.join(root, "dense_silicate", "c_*")), reverse=True):
        with gzip.open(os.path.join(comp, "compress.tsv.gz"), "rt") as fh:
            windows = list(csv.DictReader(fh, delimiter="\t"))
        moving = [w for w in windows if w["settling"] == "0" and float(w["phi"]) > 0.3]
        face = max(float(w["face_speed_m_s"]) for w in moving)
        settled = windows[-1]
        name = os.path.basename(comp)[2:]
        for path in sorted(glob.glob(os.path.join(root, "dense_silicate", f"s_{name}_f*", "summary.json")),
                           key=lambda p: -float(p.rsplit("_f", 1)[1].split(os.sep)[0])):
            with open(path) as fh:
                s = json.load(fh)
            v_b = s["stretch"]["boundary_speed_m_s"]
            rows.append({"compression_face_speed_m_s": round(face, 5), "compression_over_v_break": round(face / v_break, 3),
                         "coordination_settled": round(float(settled["coordination"]), 3),
                         "pressure_settled_Pa": round(float(settled["compressive_pressure_Pa"]), 1),
                         "f": s["stretch"]["boundary_speed_factor"], "v_b_m_s": round(v_b, 5),
                         "v_b_over_v_break": round(v_b / v_break, 3), "P_max_Pa": round(s["tensile_strength_Pa"], 1),
                         "ratio_to_law": round(s["tensile_strength_Pa"] / law, 3), "phi_at_max": round(s["phi_at_max"], 4)})
    return rows


def paper_v_b(root, v_ref_m_s=0.1):
    """Rows of paper_v_b.csv from the kept runs of ice_r0.1_paper_v_b/ (none if it has none)."""
    runs = {}
    for path in sorted(glob.glob(os.path.join(root, "ice_r0.1_paper_v_b", "runs", "*", "summary.json"))):
        with open(path) as fh:
            s = json.load(fh)
        seed = int(os.path.basename(os.path.dirname(path)).rsplit("_s", 1)[1])
        runs[(round(s["stretch"]["boundary_speed_m_s"], 6), seed)] = (s["tensile_strength_Pa"], s["phi_init"], s["stretch"]["steps"])
    rows = []
    for v in sorted({k[0] for k in runs}):
        seeds = sorted(k[1] for k in runs if k[0] == v)
        p = [runs[(v, sd)][0] for sd in seeds]
        phi = runs[(v, seeds[0])][1]
        law = laws.tensile_strength(laws.ICE, phi)
        d = [runs[(v, sd)][0] / runs[(v_ref_m_s, sd)][0] for sd in seeds if (v_ref_m_s, sd) in runs]
        rows.append({"v_b_m_s": v, "f": round(v / laws.ICE.sound_speed_m_s(phi), 5), "phi_init": round(phi, 4),
                     "seeds": " ".join(map(str, seeds)), "n": len(p), "P_max_mean_Pa": round(statistics.mean(p), 1),
                     "P_max_sd_Pa": round(statistics.stdev(p), 1) if len(p) > 1 else "",
                     "ratio_to_law": round(statistics.mean(p) / law, 3),
                     "over_10_cm_s_paired": round(statistics.mean(d), 3) if d else "",
                     "over_10_cm_s_se": round(statistics.stdev(d) / math.sqrt(len(d)), 3) if len(d) > 1 else "",
                     "stretch_steps_mean": int(round(statistics.mean(runs[(v, sd)][2] for sd in seeds)))})
    return rows


def plot(table, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = [n for n in MATERIALS if any(r["material"] == n for r in table)]
    fig, axes = plt.subplots(1, len(names), figsize=(3.6 * len(names), 3.6), sharey=True, squeeze=False)
    for ax, name in zip(axes[0], names):
        for phi in sorted({r["phi_init"] for r in table if r["material"] == name}):
            rows = sorted((r for r in table if r["material"] == name and r["phi_init"] == phi), key=lambda r: r["f"])
            ax.errorbar([r["f"] for r in rows], [r["ratio_to_law"] for r in rows],
                        yerr=[(r["P_max_sd_Pa"] or 0) / r["law_Pa"] for r in rows], fmt="o-", capsize=3, label=f"phi_init {phi}")
        ax.axhline(1, color="k", ls="--", lw=0.8)
        ax.axvline(0.1, color="grey", ls=":", lw=0.8)
        ax.set(xscale="log", xlabel="v_b / c_s,eff(phi_init)", title=name)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("P_max / (0.12 F_c/r0^2 phi_init^1.8)")
    fig.tight_layout()
    fig.savefig(png, dpi=130)


def main():
    args = dustagg.analysis_arguments(__doc__, HERE, png_help="also draw P_max/law against v_b/c_s,eff per material here")
    table, verdicts = analyze(HERE)
    dustagg.write_csv(os.path.join(args.out, "convergence.csv"), table)
    dustagg.write_csv(os.path.join(args.out, "converged.csv"), verdicts)
    paper = paper_v_b(HERE)
    if paper:
        dustagg.write_csv(os.path.join(args.out, "paper_v_b.csv"), paper)
        for r in paper:
            print(f"ice_r0.1 phi_init {r['phi_init']} at v_b = {r['v_b_m_s']} m/s: P_max/law {r['ratio_to_law']}, over 10 cm/s "
                  f"{r['over_10_cm_s_paired']} +- {r['over_10_cm_s_se']} ({r['n']} seeds)")
    dense = dense_silicate(HERE)
    if dense:
        dustagg.write_csv(os.path.join(args.out, "dense_silicate.csv"), dense)
    for v in verdicts:
        print(f"{v['material']:>16s} phi_init {v['phi_init']:<5} P_max/law {v['ratio_to_law_slowest']:.2f} at f = {v['slowest_f']} "
              f"({v['seeds_at_slowest']} seeds); static up to f = {v['static_up_to_f'] or 'undetermined'}")
    if args.png:
        plot(table, args.png)


if __name__ == "__main__":
    main()
