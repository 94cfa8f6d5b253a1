"""Figs. 11 and 12 of Tatsuuma et al. 2019: the tensile-strength law and our static runs beside
laboratory tensile strengths, silicate (Fig. 11) and ice (Fig. 12). The simulations are
studies/static_stretch's (N = 4096, v_b = 0.1 c_s,eff, compressed and stretched without the
v_break cap) and this study's own silicate runs by the default protocol at phi_init 0.1-0.5
(silicate/, `run.sh`: v_b at most 0.1 v_break, and the same aggregates stretched with v_b at
most 0.25 v_break), the laws python/dustagg/laws.py's.

    /usr/bin/python3 studies/fig11_12_laboratory/analyze.py [--out DIR] [--png FILE]

Writes DIR/fig11.csv (each laboratory range against the law at its ends, for the paper's
gamma_silicate = 20 mJ/m^2 and for 210 mJ/m^2; our silicate runs against the law) and
DIR/fig12.csv (the ice law at Gundlach et al. 2018's r0 = 1.27, 2.38, 3.49 um for gamma_ice
= 0.19 and 0.02 J/m^2, and our ice runs scaled to 2.38 um and 0.19 J/m^2 by the law's
gamma/r0); DIR defaults to this folder."""
import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import dustagg  # noqa: E402
from dustagg import laws  # noqa: E402

STATIC = os.path.join(HERE, "..", "static_stretch", "convergence.csv")
STATIC_F = 0.1  # v_b / c_s,eff(phi_init) of the static-stretch runs drawn
DEFAULT_CAP = 0.1  # the default protocol's v_b at most this v_break
FAST_CAP = 0.25    # the faster stretch of the same aggregates

# Laboratory tensile strengths as the papers' abstracts give them: ranges, not points.
LAB_SILICATE = [
    # Blum et al. 2006, ApJ 652, 1768: 200-1100 Pa "for slightly compressed samples", whose
    # packing densities lie between the uncompressed 0.07-0.15 and the most compressed
    # 0.20-0.33: drawn over 0.15-0.33. Several kinds of micrometre-sized grains.
    {"source": "Blum et al. 2006", "phi_lo": 0.15, "phi_hi": 0.33, "P_lo_Pa": 200.0, "P_hi_Pa": 1100.0},
    # Meisner et al. 2012, A&A 544, A138: 1-6 kPa, quartz grains of 0.1-10 um, phi 0.34-0.50
    # (Brazilian disc test).
    {"source": "Meisner et al. 2012", "phi_lo": 0.34, "phi_hi": 0.50, "P_lo_Pa": 1000.0, "P_hi_Pa": 6000.0},
]
GAMMA_SILICATE = {"paper (Seizinger et al. 2013)": 0.02, "Tatsuuma et al. 2023": 0.21}
GAMMA_SILICATE_SD = 0.09  # Tatsuuma et al. 2023: 210 +- 90 mJ/m^2
GUNDLACH_RADII_M = (1.27e-6, 2.38e-6, 3.49e-6)  # 2.38 +- 1.11 um
GAMMA_ICE = (0.19, 0.02)  # Gundlach et al. 2015 (sticking) and 2018 (their tensile strength)
# Our ice runs (r0 = 0.1 um, gamma = 0.1 J/m^2) moved to 2.38 um and 0.19 J/m^2 by the law's
# gamma/r0, which the runs follow (1/r0: studies/static_stretch; gamma: docs/validation.md).
ICE_TO_GUNDLACH = (0.19 / laws.ICE.surface_energy_J_m2) * (laws.ICE.radius_m / 2.38e-6)


def static_runs(material):
    """The static-stretch study's P_max at f = 0.1 per phi_init: (phi, mean, sd, n)."""
    with open(STATIC) as f:
        rows = [r for r in csv.DictReader(f) if r["material"] == material and float(r["f"]) == STATIC_F]
    return [(float(r["phi_init"]), float(r["P_max_mean_Pa"]), float(r["P_max_sd_Pa"] or "nan"), int(r["n"])) for r in rows]


def default_protocol_runs(cap=DEFAULT_CAP):
    """This study's own silicate runs by the default protocol whose v_b was held to at most
    `cap` v_break (silicate/runs, where the sweep has kept any): (phi, mean, sd, n) per
    phi_init."""
    by_phi = {}
    path = os.path.join(HERE, "silicate")
    if not os.path.isdir(os.path.join(path, "runs")):
        return []
    for run in dustagg.read_sweep(path).runs():
        if run.config["stretch"].get("max_speed_over_v_break") != cap:
            continue
        by_phi.setdefault(round(run.phi_init, 6), []).append(run.tensile_strength)
    out = []
    for phi, p in sorted(by_phi.items()):
        mean = sum(p) / len(p)
        sd = (sum((x - mean) ** 2 for x in p) / (len(p) - 1)) ** 0.5 if len(p) > 1 else float("nan")
        out.append((phi, mean, sd, len(p)))
    return out


def fig11_rows():
    rows = []
    for lab in LAB_SILICATE:
        for name, gamma in GAMMA_SILICATE.items():
            m = laws.SILICATE.with_(surface_energy_J_m2=gamma)
            lo, hi = laws.tensile_strength(m, lab["phi_lo"]), laws.tensile_strength(m, lab["phi_hi"])
            rows.append({"what": lab["source"], "gamma_J_m2": gamma, "gamma_from": name,
                         "phi_range": f"{lab['phi_lo']}-{lab['phi_hi']}",
                         "measured_Pa": f"{lab['P_lo_Pa']:.0f}-{lab['P_hi_Pa']:.0f}",
                         "law_Pa": f"{lo:.0f}-{hi:.0f}",
                         "measured_over_law": f"{lab['P_lo_Pa'] / hi:.2g}-{lab['P_hi_Pa'] / lo:.2g}"})
    for what, runs in (("this code, silicate, N = 4096, no v_break cap", static_runs("silicate")),
                       ("this code, silicate, default protocol, N = 4096", default_protocol_runs()),
                       (f"this code, silicate, default but v_b <= {FAST_CAP} v_break", default_protocol_runs(FAST_CAP))):
        for phi, mean, sd, n in runs:
            law = laws.tensile_strength(laws.SILICATE, phi)
            rows.append({"what": f"{what}, {n} seed(s)", "gamma_J_m2": 0.02,
                         "gamma_from": "paper (Seizinger et al. 2013)", "phi_range": f"{phi}",
                         "measured_Pa": f"{mean:.0f}", "law_Pa": f"{law:.0f}", "measured_over_law": f"{mean / law:.3f}"})
    return rows


def fig12_rows():
    rows = []
    for gamma in GAMMA_ICE:
        for r0 in GUNDLACH_RADII_M:
            m = laws.ICE.with_(surface_energy_J_m2=gamma, radius_m=r0)
            rows.append({"what": "law", "r0_um": round(r0 * 1e6, 2), "gamma_J_m2": gamma,
                         **{f"P_at_phi_{phi}_Pa": f"{laws.tensile_strength(m, phi):.4g}" for phi in (0.2, 0.35, 0.5)}})
    scaled = {phi: mean * ICE_TO_GUNDLACH for phi, mean, _, _ in static_runs("ice_r0.1")}
    rows.append({"what": "this code, ice at 0.1 um and 0.1 J/m^2 scaled by gamma/r0", "r0_um": 2.38, "gamma_J_m2": 0.19,
                 **{f"P_at_phi_{phi}_Pa": (f"{scaled[phi]:.4g}" if phi in scaled else "") for phi in (0.2, 0.35, 0.5)}})
    return rows


def plot(png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    phi = np.linspace(0.08, 0.6, 100)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    for name, gamma in GAMMA_SILICATE.items():
        m = laws.SILICATE.with_(surface_energy_J_m2=gamma)
        a.plot(phi, laws.tensile_strength(m, phi), ls="--", label=f"law, gamma = {gamma * 1e3:.0f} mJ/m^2 ({name})")
    lo = laws.SILICATE.with_(surface_energy_J_m2=0.21 - GAMMA_SILICATE_SD)
    hi = laws.SILICATE.with_(surface_energy_J_m2=0.21 + GAMMA_SILICATE_SD)
    a.fill_between(phi, laws.tensile_strength(lo, phi), laws.tensile_strength(hi, phi), color="C1", alpha=0.15,
                   label="210 +- 90 mJ/m^2")
    for k, lab in enumerate(LAB_SILICATE):
        a.add_patch(plt.Rectangle((lab["phi_lo"], lab["P_lo_Pa"]), lab["phi_hi"] - lab["phi_lo"],
                                  lab["P_hi_Pa"] - lab["P_lo_Pa"], fill=False, ec=f"C{k + 3}", lw=1.5,
                                  label=f"{lab['source']} (range)"))
    runs = static_runs("silicate")
    a.errorbar([r[0] for r in runs], [r[1] for r in runs], yerr=[0 if r[2] != r[2] else r[2] for r in runs],
               fmt="o", color="grey", label="this code, r0 = 0.6 um, N = 4096, f = 0.1 without the v_break cap")
    for cap, fmt, label in ((DEFAULT_CAP, "s", "this code, the default protocol, N = 4096"),
                            (FAST_CAP, "D", f"the same aggregates, v_b at most {FAST_CAP} v_break")):
        own = default_protocol_runs(cap)
        if own:
            a.errorbar([r[0] for r in own], [r[1] for r in own], yerr=[0 if r[2] != r[2] else r[2] for r in own],
                       fmt=fmt, color="k", mfc="none", label=label)
    a.set_xscale("log")
    a.set_yscale("log")
    a.set_xlabel("phi_init")
    a.set_ylabel("tensile strength [Pa]")
    a.set_title("Fig. 11: silicate (r0 = 0.6 um in the law)", fontsize=10)
    a.legend(fontsize=7, frameon=False)
    for gamma, ls in zip(GAMMA_ICE, ("--", ":")):
        for r0, c in zip(GUNDLACH_RADII_M, ("C1", "C0", "C2")):
            m = laws.ICE.with_(surface_energy_J_m2=gamma, radius_m=r0)
            b.plot(phi, laws.tensile_strength(m, phi), ls=ls, color=c,
                   label=f"law, r0 = {r0 * 1e6:.2f} um, gamma = {gamma} J/m^2")
    ice = static_runs("ice_r0.1")
    b.plot([r[0] for r in ice], [r[1] * ICE_TO_GUNDLACH for r in ice], "o", color="k",
           label="this code (0.1 um, 0.1 J/m^2) scaled to 2.38 um, 0.19 J/m^2")
    b.set_xscale("log")
    b.set_yscale("log")
    b.set_xlabel("phi_init")
    b.set_title("Fig. 12: ice, Gundlach et al. 2018's r0 = 2.38 +- 1.11 um", fontsize=10)
    b.legend(fontsize=7, frameon=False)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    args = dustagg.analysis_arguments(__doc__, HERE)
    r11, r12 = fig11_rows(), fig12_rows()
    dustagg.write_csv(os.path.join(args.out, "fig11.csv"), r11)
    dustagg.write_csv(os.path.join(args.out, "fig12.csv"), r12)
    for r in r11:
        print(f"{r['what']:45s} gamma {r['gamma_J_m2']:<5} phi {r['phi_range']:10s} measured {r['measured_Pa']:>10s} "
              f"law {r['law_Pa']:>12s} ratio {r['measured_over_law']}")
    if args.png:
        plot(args.png)


if __name__ == "__main__":
    main()
