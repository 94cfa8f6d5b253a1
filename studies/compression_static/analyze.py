"""Is every aggregate compressed as statically? The default compression moves its faces at
c_s,eff(phi) = sqrt(E_roll/(rho0 r0^3)) phi, so in units of E_roll/r0^3 the pressure on the
way should be one curve for every material and rolling energy if it is static, and lie on
Kataoka et al. 2013's static law P r0^3/E_roll = (1/phi - 1/phi_max)^-3. The kept
compressions of the other studies are compared: ice with xi_crit 2-32 A (E_roll over 16x,
studies/parameters) and silicate (two of studies/static_stretch's, kept in data/), N = 4096
each.

    /usr/bin/python3 studies/compression_static/analyze.py [--out DIR] [--png FILE]

Writes DIR/pressure.csv: per case and phi, the median of the window pressures within 5% of
phi in units of E_roll/r0^3, and over Kataoka's law in its full form (phi_max = 0.33) and in
its low-phi form E_roll/r0^3 phi^3 (the line the paper draws), each with E_roll as the paper
writes it (12 pi^2 gamma R xi_crit) and as it is often quoted (6 pi^2 gamma R xi_crit, R the
reduced radius: half, so each ratio doubles); DIR defaults to this folder."""
import glob
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "python"))
import dustagg  # noqa: E402
from dustagg import laws  # noqa: E402

PHIS = (0.005, 0.01, 0.02, 0.05, 0.1)


def tables(pattern):
    """The kept tables matching pattern, each once (read_table opens a gzipped copy itself)."""
    return sorted({p.removesuffix(".gz") for p in glob.glob(pattern + "*")})


def cases():
    """(label, material, compress.tsv paths) of the kept compressions."""
    out = []
    for point, xi in enumerate((2e-10, 4e-10, 8e-10, 1.6e-9, 3.2e-9)):
        paths = tables(os.path.join(ROOT, "studies", "parameters", "xi", "runs", f"p{point}_s*", "compress.tsv"))
        out.append((f"ice, xi_crit {xi * 1e10:.0f} A", laws.ICE.with_(rolling_critical_m=xi), paths))
    # Kept here (data/): the static-stretch sweep drops a compression once its runs are done.
    paths = tables(os.path.join(HERE, "data", "silicate_*", "compress.tsv"))
    out.append(("silicate", laws.SILICATE, paths))
    return out


def normalised_pressure(path, material):
    """phi and P r0^3/E_roll of the windows while the faces move (not the settling at the
    target or at a snapshot, where the pressure relaxes)."""
    t = dustagg.read_table(path)
    scale = material.rolling_energy_J() / material.radius_m**3
    moving = [k for k in range(len(t["phi"])) if t["settling"][k] == 0 and t["face_speed_m_s"][k] > 0]
    return [float(t["phi"][k]) for k in moving], [float(t["compressive_pressure_Pa"][k]) / scale for k in moving]


def main():
    args = dustagg.analysis_arguments(__doc__, HERE)
    rows, curves = [], []
    for label, material, paths in cases():
        if not paths:
            continue
        series = [normalised_pressure(p, material) for p in paths]
        curves.append((label, series))
        for phi in PHIS:
            near = [p for phis, ps in series for f, p in zip(phis, ps) if abs(f / phi - 1) < 0.05]
            if not near:
                continue
            pressure_Pa = statistics.median(near) * material.rolling_energy_J() / material.radius_m**3
            row = {"case": label, "compressions": len(paths), "phi": phi, "windows": len(near),
                   "P_r0^3_over_E_roll": f"{statistics.median(near):.4g}"}
            for form in ("full", "low_phi"):
                for convention, suffix in (("paper", ""), ("reduced", "_reduced_E_roll")):
                    kataoka_Pa = laws.compressive_strength(material, phi, form=form, convention=convention)
                    row[f"over_Kataoka_{form}{suffix}"] = f"{pressure_Pa / kataoka_Pa:.3f}"
            rows.append(row)
    dustagg.write_csv(os.path.join(args.out, "pressure.csv"), rows)
    for r in rows:
        print(f"{r['case']:22s} phi {r['phi']:<6} P r0^3/E_roll {r['P_r0^3_over_E_roll']:>10s}  / Kataoka full "
              f"{r['over_Kataoka_full']} ({r['over_Kataoka_full_reduced_E_roll']} reduced), low-phi "
              f"{r['over_Kataoka_low_phi']} ({r['over_Kataoka_low_phi_reduced_E_roll']})")
    if args.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np

        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for k, (label, series) in enumerate(curves):
            for n, (phis, ps) in enumerate(series):
                ax.plot(phis, np.maximum(ps, 1e-12), lw=0.6, color=f"C{k}", alpha=0.8, label=label if n == 0 else None)
        phi = np.linspace(0.003, 0.3, 200)
        ax.plot(phi, (1 / phi - 1 / 0.33) ** -3, color="k", ls="--", label="Kataoka et al. 2013, phi_max = 0.33")
        ax.plot(phi, phi**3, color="k", ls=":", label="its low-phi form phi^3 (the paper's line)")
        ax.plot(phi, 0.5 * (1 / phi - 1 / 0.33) ** -3, color="0.5", ls="--", lw=0.8,
                label="full form, E_roll = 6 pi^2 gamma R xi_crit (R reduced)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(1e-8, 1e-1)
        ax.set_xlabel("phi")
        ax.set_ylabel("compressive pressure r0^3 / E_roll (window means)")
        ax.set_title("the default compression, N = 4096", fontsize=10)
        ax.legend(fontsize=7, frameon=False)
        fig.tight_layout()
        fig.savefig(args.png, dpi=120)


if __name__ == "__main__":
    main()
