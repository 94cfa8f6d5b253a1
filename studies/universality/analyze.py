"""The universality study's analysis: the prefactor C of P_max = C F_c/r0^2 phi_init^beta for
every material and radius measured by a static stretch (N = 4096), with errors, beside the
dimensionless numbers of the contact law; and the silicate variants that change one input at
a time, paired seed by seed with silicate itself.

    /usr/bin/python3 studies/universality/analyze.py [--out DIR] [--png FILE]

Reads the kept runs of studies/static_stretch (ice at 0.1 and 0.3 um, silicate: every
stretch with f = v_b/c_s,eff(phi_init) <= 0.1, which that study found static, averaged per
aggregate), studies/parameters/r0 (ice at 0.1, 0.3 and 0.9 um, phi_init 0.1, f = 0.1) and
this folder's variants (xi_crit/, elastic/, density/: silicate with ice's xi_crit, with ice's
E and nu, with ice's rho0; f = 0.1). Writes DIR/C.csv (per case: the aggregates and seeds,
C at the paper's beta = 1.8 with its standard error over seeds, C and beta fitted freely
where there are two phi_init or more, and E_roll/E_break, xi_crit/delta_c, delta_c/r0,
xi_crit/r0), DIR/trend.json (C = a + b log10(delta_c/r0) fitted over the unmodified
materials, weighted by their errors: what `dustagg model --law dustagg` carries) and DIR/variants.csv (per variant and phi_init: P_max paired with silicate's by
seed, mean and standard error of the ratio). DIR defaults to this folder."""
import glob
import math
import os
import statistics
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
STUDIES = os.path.join(HERE, "..")
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import dustagg  # noqa: E402
from dustagg import laws  # noqa: E402

STATIC_F = 0.1  # the largest v_b/c_s,eff(phi_init) the static-stretch study found static

# case -> (its runs' folder, the material before the run's own [material] overrides, and
# which of the folder's runs: a test of the run's material, or None for all)
def _is(field, value):
    return lambda m: math.isclose(getattr(m, field), value, rel_tol=1e-9)


CASES = {
    "ice 0.1 um": ("static_stretch/ice_r0.1", laws.ICE, None),
    "ice 0.3 um": ("static_stretch/ice_r0.3", laws.ICE, None),
    "ice 0.9 um": ("parameters/r0", laws.ICE, _is("radius_m", 9e-7)),
    "silicate": ("static_stretch/silicate", laws.SILICATE, None),
    "silicate, ice's xi_crit": ("universality/xi_crit", laws.SILICATE, None),
    "silicate, ice's E and nu": ("universality/elastic", laws.SILICATE, None),
    "silicate, ice's rho0": ("universality/density", laws.SILICATE, None),
    # ice at 0.1 um with one input changed (studies/parameters, phi_init 0.1 only)
    "ice, xi_crit 2 A": ("parameters/xi", laws.ICE, _is("rolling_critical_m", 2e-10)),
    "ice, xi_crit 4 A": ("parameters/xi", laws.ICE, _is("rolling_critical_m", 4e-10)),
    "ice, xi_crit 16 A": ("parameters/xi", laws.ICE, _is("rolling_critical_m", 1.6e-9)),
    "ice, xi_crit 32 A": ("parameters/xi", laws.ICE, _is("rolling_critical_m", 3.2e-9)),
    "ice, gamma 25 mJ/m^2": ("parameters/gamma", laws.ICE, _is("surface_energy_J_m2", 0.025)),
    "ice, gamma 50 mJ/m^2": ("parameters/gamma", laws.ICE, _is("surface_energy_J_m2", 0.05)),
}
VARIANTS = [c for c in CASES if c.startswith("silicate, ")]
UNMODIFIED = [c for c in CASES if "," not in c]  # the materials as they are: the trend's cases

# [material] keys of a run config -> laws.Material fields
MATERIAL_KEYS = {"radius": "radius_m", "density": "density_kg_m3", "surface_energy": "surface_energy_J_m2",
                 "poisson_ratio": "poisson_ratio", "youngs_modulus": "youngs_modulus_Pa",
                 "rolling_critical": "rolling_critical_m"}


def run_material(run_dir, base):
    with open(os.path.join(run_dir, "config.toml"), "rb") as fh:
        section = tomllib.load(fh).get("material", {})
    return base.with_(**{MATERIAL_KEYS[k]: v for k, v in section.items() if k in MATERIAL_KEYS})


def load(folder, base, which=None):
    """(seed, phi_init) -> (mean P_max over its static stretches, material) of a case."""
    per = {}
    for path in sorted(glob.glob(os.path.join(STUDIES, folder, "runs", "*", "summary.json"))):
        run = dustagg.read_run(os.path.dirname(path))
        s = run.summary
        if s["stretch"]["boundary_speed_factor"] > STATIC_F * (1 + 1e-9):
            continue
        mat = run_material(os.path.dirname(path), base)
        if which is not None and not which(mat):
            continue
        seed = int(os.path.basename(os.path.dirname(path)).rsplit("_s", 1)[1])
        per.setdefault((seed, round(s["phi_init"], 4)), ([], mat))[0].append(s["tensile_strength_Pa"])
    return {k: (statistics.mean(p), mat) for k, (p, mat) in per.items()}


def case_C(aggs):
    """C at beta = 1.8: the mean over phi_init of the mean over seeds, with the standard error
    from each phi_init's seed scatter (a seed's phi_init points come from one compression and
    may scatter together, so this error is a lower bound); and (C, beta) fitted freely over
    every aggregate."""
    c = {}
    for (seed, phi), (p, mat) in aggs.items():
        c.setdefault(phi, []).append(p * mat.radius_m**2 / (mat.pull_off_force_N * phi**laws.PAPER_BETA))
    C = statistics.mean(statistics.mean(v) for v in c.values())
    var = [statistics.variance(v) / len(v) for v in c.values() if len(v) > 1]
    se = math.sqrt(sum(var)) / len(var) if len(var) == len(c) else math.nan
    n_seeds = len({k[0] for k in aggs})
    phis = sorted({k[1] for k in aggs})
    free = (math.nan, math.nan, math.nan, math.nan)
    if len(phis) >= 2:
        mat = next(iter(aggs.values()))[1]
        keys = sorted(aggs)
        P0, b, sa, sb = laws.fit_power_law([k[1] for k in keys], [aggs[k][0] for k in keys])
        free = (laws.prefactor_C(mat, P0), b, laws.prefactor_C(mat, P0) * sa, sb)
    return C, se, n_seeds, phis, free


def analyze(out_dir):
    rows, data = [], {}
    for case, (folder, base, which) in CASES.items():
        aggs = load(folder, base, which)
        if not aggs:
            continue
        data[case] = aggs
        mat = next(iter(aggs.values()))[1]
        C, se, n_seeds, phis, (Cf, bf, sCf, sbf) = case_C(aggs)
        rows.append({"case": case, "r0_m": mat.radius_m, "aggregates": len(aggs), "seeds": n_seeds,
                     "phi_init": " ".join(f"{p:g}" for p in phis),
                     "C_at_beta_1.8": round(C, 4), "C_se": round(se, 4) if not math.isnan(se) else "",
                     "C_free": round(Cf, 4) if not math.isnan(Cf) else "",
                     "C_free_se": round(sCf, 4) if not math.isnan(sCf) else "",
                     "beta_free": round(bf, 3) if not math.isnan(bf) else "",
                     "beta_free_se": round(sbf, 3) if not math.isnan(sbf) else "",
                     "E_roll_over_E_break": round(mat.rolling_energy_J() / mat.breaking_energy_J, 2),
                     "xi_crit_over_delta_c": round(mat.rolling_critical_m / mat.critical_separation_m, 3),
                     "delta_c_over_r0": f"{mat.critical_separation_m / mat.radius_m:.3e}",
                     "xi_crit_over_r0": f"{mat.rolling_critical_m / mat.radius_m:.3e}"})
    dustagg.write_csv(os.path.join(out_dir, "C.csv"), rows)

    # The trend of C with delta_c/r0 over the unmodified materials, C = a + b log10(delta_c/r0)
    # weighted by 1/se^2: its slope b, and what it predicts for each variant.
    base = [r for r in rows if r["case"] in UNMODIFIED and r["C_se"] != ""]
    trend = None
    if len(base) >= 3:
        import numpy as np
        x = np.array([math.log10(float(r["delta_c_over_r0"])) for r in base])
        y = np.array([r["C_at_beta_1.8"] for r in base])
        w = 1.0 / np.array([r["C_se"] for r in base]) ** 2
        A = np.vstack([np.ones_like(x), x]).T
        cov = np.linalg.inv(A.T @ (A * w[:, None]))
        a, b = cov @ (A.T @ (w * y))
        chi2 = float((w * (y - a - b * x) ** 2).sum())
        trend = {"a": a, "b": b, "sa": math.sqrt(cov[0, 0]), "sb": math.sqrt(cov[1, 1]), "chi2": chi2, "dof": len(base) - 2,
                 "x_range": (min(float(r["delta_c_over_r0"]) for r in base), max(float(r["delta_c_over_r0"]) for r in base))}
        trend["cov_ab"] = float(cov[0, 1])
        for r in rows:
            r["C_from_delta_c_trend"] = round(a + b * math.log10(float(r["delta_c_over_r0"])), 4)
        dustagg.write_csv(os.path.join(out_dir, "C.csv"), rows)
        # What `dustagg model --law dustagg` carries (src/dustagg/physics/strength_model.cpp;
        # a test holds the two equal).
        import json
        with open(os.path.join(out_dir, "trend.json"), "w") as fh:
            json.dump({"form": "C = a + b log10(delta_c/r0), beta = 1.8", "a": round(a, 5), "b": round(b, 5),
                       "var_a": float(f"{cov[0, 0]:.4e}"), "var_b": float(f"{cov[1, 1]:.4e}"), "cov_ab": float(f"{cov[0, 1]:.4e}"),
                       "delta_c_over_r0_range": [float(f"{trend['x_range'][0]:.4e}"), float(f"{trend['x_range'][1]:.4e}")],
                       "chi2": round(chi2, 3), "dof": len(base) - 2, "cases": [r["case"] for r in base]}, fh, indent=1)
            fh.write("\n")

    # The variants against silicate itself: the same seed and phi_init, both at f = 0.1.
    ref_f01 = {}
    for path in glob.glob(os.path.join(STUDIES, CASES["silicate"][0], "runs", "*", "summary.json")):
        s = dustagg.read_run(os.path.dirname(path)).summary
        if math.isclose(s["stretch"]["boundary_speed_factor"], STATIC_F, rel_tol=1e-9):
            seed = int(os.path.basename(os.path.dirname(path)).rsplit("_s", 1)[1])
            ref_f01[(seed, round(s["phi_init"], 4))] = s["tensile_strength_Pa"]
    vrows = []
    for case in VARIANTS:
        aggs = data.get(case, {})
        for phi in sorted({k[1] for k in aggs}):
            r = [aggs[k][0] / ref_f01[k] for k in aggs if k[1] == phi and k in ref_f01]
            if not r:
                continue
            vrows.append({"variant": case, "phi_init": phi, "pairs": len(r), "ratio_to_silicate_mean": round(statistics.mean(r), 3),
                          "ratio_se": round(statistics.stdev(r) / math.sqrt(len(r)), 3) if len(r) > 1 else ""})
    if vrows:
        dustagg.write_csv(os.path.join(out_dir, "variants.csv"), vrows)
    return rows, vrows, data, trend


def plot(rows, data, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"ice": "tab:blue", "silicate": "tab:red"}
    markers = ["o", "s", "D", "o", "^", "v", "<", "P", "X", "s", "D", "h", "p"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.3))
    for i, row in enumerate(rows):
        colour = colours[row["case"].split()[0].rstrip(",")]
        x = row["E_roll_over_E_break"]
        se = row["C_se"] if row["C_se"] != "" else 0.0
        a.errorbar([x], [row["C_at_beta_1.8"]], yerr=[se], fmt=markers[i % len(markers)], color=colour,
                   mfc="white" if "," in row["case"] else colour, capsize=3, label=row["case"])
        aggs = data[row["case"]]
        for phi in sorted({k[1] for k in aggs}):
            p = [v[0] / laws.tensile_strength(v[1], phi) for k, v in aggs.items() if k[1] == phi]
            b.errorbar([phi * (1 + 0.012 * (i - 6))], [statistics.mean(p)],
                       yerr=[statistics.stdev(p) / math.sqrt(len(p)) if len(p) > 1 else 0.0],
                       fmt=markers[i % len(markers)], color=colour, mfc="white" if "," in row["case"] else colour, capsize=3,
                       label=row["case"] if phi == min(k[1] for k in aggs) else None)
    a.axhline(laws.PAPER_C, color="k", ls="--", lw=1, label="paper: C = 0.12")
    a.set_xscale("log")
    a.set_xlabel(r"$E_{\rm roll}/E_{\rm break}$")
    a.set_ylabel(r"$C = P_{\max} r_0^2 / (F_c \phi_{\rm init}^{1.8})$")
    a.axhspan(0.9 * laws.PAPER_C, 1.1 * laws.PAPER_C, color="0.9", zorder=0)
    a.set_ylim(0.08, 0.18)
    a.legend(fontsize=6.5, loc="lower left", ncol=2)
    a.set_title("C per material (mean over seeds, standard error)")
    b.axhline(1.0, color="k", ls="--", lw=1)
    b.set_xscale("log")
    b.set_xlabel(r"$\phi_{\rm init}$")
    b.set_ylabel(r"$P_{\max}$ / (0.12 $F_c/r_0^2\ \phi_{\rm init}^{1.8}$)")
    b.set_ylim(0.5, 1.5)
    b.legend(fontsize=6.5, loc="lower left", ncol=2)
    b.set_title("static stretches, N = 4096 (filled: the materials as they are)")
    fig.tight_layout()
    fig.savefig(png, dpi=150)


def main():
    args = dustagg.analysis_arguments(__doc__, HERE)
    rows, vrows, data, trend = analyze(args.out)
    for r in rows:
        print(f"{r['case']:26s} n={r['aggregates']:2d} seeds={r['seeds']} phi {r['phi_init']:12s} C(1.8) = {r['C_at_beta_1.8']:.4f} "
              f"+- {r['C_se'] or float('nan'):.4f}  free: C {r['C_free'] or float('nan'):.3f} beta {r['beta_free'] or float('nan'):.2f} "
              f"+- {r['beta_free_se'] or float('nan'):.2f}  E_roll/E_break {r['E_roll_over_E_break']}")
    for r in vrows:
        print(f"{r['variant']:26s} phi_init {r['phi_init']}: {r['ratio_to_silicate_mean']} x silicate "
              f"(+- {r['ratio_se']}, {r['pairs']} pairs)")
    if trend:
        print(f"C = {trend['a']:.4f} (+- {trend['sa']:.4f}) + {trend['b']:.4f} (+- {trend['sb']:.4f}) log10(delta_c/r0) over "
              f"delta_c/r0 {trend['x_range'][0]:.2e}-{trend['x_range'][1]:.2e} (chi2 {trend['chi2']:.2f} for {trend['dof']} dof)")
    if args.png:
        plot(rows, data, args.png)


if __name__ == "__main__":
    main()
