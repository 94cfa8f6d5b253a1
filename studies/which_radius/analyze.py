"""The which-radius study's analysis: the tensile strength of aggregates of log-normal radii
against identical monomers of their number-mean radius, and the radius that the law's 1/r0
would need to give it, beside the candidate radii.

    /usr/bin/python3 studies/which_radius/analyze.py [--out DIR] [--png FILE]

Reads the kept runs (monodisperse/ and lognormal/ at N = 1024, the *_n4096/ ones at 4096;
runs/*/summary.json) and data/radii.csv
(the radii of each stretch's starting state: measure_radii.py). The law P = C F_c/r0^2
phi^beta with F_c = 3 pi gamma r0/2 is P ~ 1/r0 at fixed gamma and phi, so an aggregate
whose strength is P has the effective radius r_eff = r0 P_mono/P, with P_mono the strength of
identical monomers of r0 = 0.1 um at the same phi_init (the mean over seeds). Writes
DIR/which_radius.csv: per N, relative sd and phi_init, the seeds, the mean and sd of P_max,
P/P_mono, r_eff with its standard error, and each candidate radius (the number mean <r>, the
surface-weighted <r^3>/<r^2>, the volume-weighted <r^4>/<r^3>, and twice the harmonic mean
of the contacts' reduced radii, which is r0 for identical monomers) with r_eff over it; and
DIR/speed.csv: P_max at phi_init 0.2 against the compression's face speed, per relative sd;
DIR/stretch_speed.csv: P_max at phi_init 0.2 with the stretch at f = 0.03 over the default
f = 0.1, paired by seed (stretch_speed/). DIR defaults to this folder."""
import csv
import glob
import math
import os
import statistics
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import dustagg  # noqa: E402

R0_M = 1e-7  # the number-mean radius of every aggregate here, and the monodisperse radius
# (N, the identical monomers' sweep, the log-normal one)
SWEEPS_BY_N = ((1024, "monodisperse", "lognormal"), (4096, "monodisperse_n4096", "lognormal_n4096"))
CANDIDATES = {  # name -> the radii.csv column, and the factor that makes it a monomer radius
    "number mean <r>": ("r_number_m", 1.0),
    "surface-weighted <r^3>/<r^2>": ("r_surface_m", 1.0),
    "volume-weighted <r^4>/<r^3>": ("r_volume_m", 1.0),
    "2 x harmonic mean of contacts' R": ("R_contact_harmonic_m", 2.0),
}


def load_runs(sweep, radii):
    """(relative sd, phi_init, seed) -> (P_max, (compression id, state file)). A run from a
    shared compression has no [generate] of its own: its sd is its starting state's (radii.csv)."""
    out = {}
    for path in sorted(glob.glob(os.path.join(HERE, sweep, "runs", "*", "summary.json"))):
        run = os.path.dirname(path)
        s = dustagg.read_run(run).summary
        src = s["source"]
        start = (os.path.basename(os.path.dirname(src)), os.path.basename(src))
        with open(os.path.join(run, "config.toml"), "rb") as fh:
            gen = tomllib.load(fh).get("generate")
        if gen is not None:
            sd = gen.get("radius_relative_sd", 0.0)
        elif (sweep,) + start in radii:
            sd = float(radii[(sweep,) + start]["relative_sd"])
        else:
            continue  # its starting state has not been measured yet (measure_radii.py)
        seed = int(os.path.basename(run).rsplit("_s", 1)[1])
        out[(round(sd, 4), round(s["phi_init"], 4), seed)] = (s["tensile_strength_Pa"], start)
    return out


def read_radii():
    """data/radii.csv by (sweep, compression, state file)."""
    with open(os.path.join(HERE, "data", "radii.csv")) as fh:
        return {(r["sweep"], r["compression"], r["state"]): r for r in csv.DictReader(fh)}


def analyze(out_dir, radii):
    rows = []
    for n_monomers, mono_sweep, poly_sweep in SWEEPS_BY_N:
        mono = load_runs(mono_sweep, radii)
        poly = load_runs(poly_sweep, radii)
        for (sd, phi) in sorted({(k[0], k[1]) for k in poly}):
            ref = [v[0] for k, v in mono.items() if k[1] == phi]
            if not ref:
                continue
            rows.append(compare(n_monomers, sd, phi, ref, {k: v for k, v in poly.items() if k[0] == sd and k[1] == phi},
                                radii, poly_sweep))
    if rows:
        dustagg.write_csv(os.path.join(out_dir, "which_radius.csv"), rows)
    return rows


def compare(n_monomers, sd, phi, ref, runs, radii, poly_sweep):
    """One row of which_radius.csv: the polydisperse runs against identical monomers."""
    P_mono = statistics.mean(ref)
    se_mono = statistics.stdev(ref) / math.sqrt(len(ref)) if len(ref) > 1 else 0.0
    p = [v[0] for v in runs.values()]
    P = statistics.mean(p)
    se = statistics.stdev(p) / math.sqrt(len(p)) if len(p) > 1 else math.nan
    r_eff = R0_M * P_mono / P
    # error of a ratio of two means, from both seed scatters
    r_eff_se = r_eff * math.sqrt((se / P) ** 2 + (se_mono / P_mono) ** 2) if not math.isnan(se) else math.nan
    row = {"N": n_monomers, "relative_sd": sd, "phi_init": phi, "seeds": len(p), "P_max_mean_Pa": round(P, 1),
           "P_max_sd_Pa": round(statistics.stdev(p), 1) if len(p) > 1 else "", "P_mono_Pa": round(P_mono, 1),
           "P_over_P_mono": round(P / P_mono, 3), "r_eff_m": f"{r_eff:.4e}",
           "r_eff_se_m": f"{r_eff_se:.2e}" if not math.isnan(r_eff_se) else ""}
    for name, (col, factor) in CANDIDATES.items():
        vals = [factor * float(radii[(poly_sweep,) + src][col]) for (_, src) in runs.values() if (poly_sweep,) + src in radii]
        cand = statistics.mean(vals) if vals else math.nan
        row[f"{name} [m]"] = f"{cand:.4e}"
        row[f"r_eff / {name}"] = round(r_eff / cand, 3) if vals else ""
    return row


def speed_table(radii):
    """P_max at phi_init 0.2 against the compression's face speed (1.0 is the default, the
    monodisperse and lognormal sweeps' runs; 0.3 and 0.1 the speed sweeps'), per relative sd."""
    runs = {}  # (sd, speed) -> [P_max]
    for sweep, speed in (("monodisperse", 1.0), ("lognormal", 1.0)):
        for (sd, phi, _), (P, _) in load_runs(sweep, radii).items():
            if math.isclose(phi, 0.2, rel_tol=1e-3):
                runs.setdefault((sd, speed), []).append(P)
    for sweep in ("speed_monodisperse", "speed_sd0.2", "speed_sd0.47"):
        for path in sorted(glob.glob(os.path.join(HERE, sweep, "runs", "*", "summary.json"))):
            run = os.path.dirname(path)
            with open(os.path.join(run, "config.toml"), "rb") as fh:
                cfg = tomllib.load(fh)
            sd = round(cfg["generate"].get("radius_relative_sd", 0.0), 4)
            speed = round(cfg["compress"]["speed_factor"], 4)
            runs.setdefault((sd, speed), []).append(dustagg.read_run(run).summary["tensile_strength_Pa"])
    rows = []
    for (sd, speed) in sorted(runs):
        p = runs[(sd, speed)]
        rows.append({"relative_sd": sd, "speed_factor": speed, "seeds": len(p), "P_max_mean_Pa": round(statistics.mean(p), 1),
                     "P_max_se_Pa": round(statistics.stdev(p) / math.sqrt(len(p)), 1) if len(p) > 1 else ""})
    return rows


def stretch_speed_table(radii):
    """P_max at phi_init 0.2 with the stretch's boundary at f = 0.03 of c_s,eff(phi_init)
    (stretch_speed/) against the default f = 0.1 (the lognormal sweep's runs), from the same
    compressed aggregates, paired by seed, per relative sd."""
    table = os.path.join(HERE, "stretch_speed", "table.csv")
    if not os.path.exists(table):
        return []
    with open(table) as fh:
        sd_of_point = {int(r["point"]): round(float(r["generate.radius_relative_sd"]), 4) for r in csv.DictReader(fh)}
    default = {(sd, seed): P for (sd, phi, seed), (P, _) in load_runs("lognormal", radii).items() if math.isclose(phi, 0.2, rel_tol=1e-3)}
    pairs = {}  # sd -> [(P at 0.03, P at 0.1)]
    for path in sorted(glob.glob(os.path.join(HERE, "stretch_speed", "runs", "*", "summary.json"))):
        run = os.path.basename(os.path.dirname(path))
        point, seed = (int(x) for x in run[1:].split("_s"))
        sd = sd_of_point[point]
        if (sd, seed) in default:
            pairs.setdefault(sd, []).append((dustagg.read_run(os.path.dirname(path)).summary["tensile_strength_Pa"], default[(sd, seed)]))
    rows = []
    for sd in sorted(pairs):
        ratios = [slow / fast for slow, fast in pairs[sd]]
        rows.append({"relative_sd": sd, "seeds": len(ratios),
                     "P_max_f0.1_mean_Pa": round(statistics.mean(f for _, f in pairs[sd]), 1),
                     "P_max_f0.03_mean_Pa": round(statistics.mean(s for s, _ in pairs[sd]), 1),
                     "ratio_mean": round(statistics.mean(ratios), 3),
                     "ratio_se": round(statistics.stdev(ratios) / math.sqrt(len(ratios)), 3) if len(ratios) > 1 else ""})
    return rows


def plot(rows, png, speeds=()):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (sp, ax) = plt.subplots(1, 2, figsize=(12, 4.3))
    for k, sd in enumerate(sorted({r["relative_sd"] for r in speeds})):
        pts = [r for r in speeds if r["relative_sd"] == sd]
        sp.errorbar([r["speed_factor"] for r in pts], [r["P_max_mean_Pa"] for r in pts],
                    yerr=[r["P_max_se_Pa"] or 0.0 for r in pts], fmt="o-", color=f"C{k}", capsize=3,
                    label="identical monomers" if sd == 0 else f"log-normal, relative sd {sd:g}")
    sp.set_xscale("log")
    sp.set_xlabel("compression face speed / c_s,eff (1: the default)")
    sp.set_ylabel(r"$P_{\max}$ at $\phi_{\rm init}$ = 0.2 [Pa]")
    sp.set_title("Is the compression static? (N = 1024, 3 seeds)", fontsize=10)
    sp.legend(fontsize=8)
    markers = ["o", "s", "D", "^"]
    for k, name in enumerate(CANDIDATES):
        for row in rows:
            ratio = row[f"r_eff / {name}"]
            if ratio == "":
                continue
            err = float(row["r_eff_se_m"]) / float(row["r_eff_m"]) * ratio if row["r_eff_se_m"] else 0.0
            x = row["relative_sd"] + 0.008 * (k - 1.5) + (0.0 if row["phi_init"] < 0.15 else 0.04) + (0.08 if row["N"] > 1024 else 0.0)
            ax.errorbar([x], [ratio], yerr=[err], fmt=markers[k], color=f"C{k}", mfc="white" if row["phi_init"] > 0.15 else f"C{k}",
                        capsize=3, label=f"{name}" if row is rows[0] else None)
    ax.axhline(1.0, color="k", ls="--", lw=1)
    ax.set_xlabel("relative sd of the radii (log-normal; phi_init 0.2 drawn 0.04 right, N = 4096 0.08)")
    ax.set_ylabel(r"$r_{\rm eff}$ / candidate radius")
    ax.set_title("Which radius sets the strength? (filled: phi_init 0.1, open: 0.2)", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=150)


def main():
    args = dustagg.analysis_arguments(__doc__, HERE)
    radii = read_radii()
    rows = analyze(args.out, radii)
    speeds = speed_table(radii)
    if speeds:
        dustagg.write_csv(os.path.join(args.out, "speed.csv"), speeds)
    for r in speeds:
        print(f"sd {r['relative_sd']} compression speed {r['speed_factor']}: P_max {r['P_max_mean_Pa']} +- {r['P_max_se_Pa']} Pa ({r['seeds']} seeds)")
    stretch = stretch_speed_table(radii)
    if stretch:
        dustagg.write_csv(os.path.join(args.out, "stretch_speed.csv"), stretch)
    for r in stretch:
        print(f"sd {r['relative_sd']} stretch at f = 0.03 over f = 0.1: {r['ratio_mean']} +- {r['ratio_se']} ({r['seeds']} seeds paired)")
    for r in rows:
        print(f"N {r['N']} sd {r['relative_sd']} phi_init {r['phi_init']}: P/P_mono {r['P_over_P_mono']} ({r['seeds']} seeds), r_eff {r['r_eff_m']} m; "
              + ", ".join(f"{n.split()[0]} {r[f'r_eff / {n}']}" for n in CANDIDATES))
    if args.png and rows:
        plot(rows, args.png, speeds)


if __name__ == "__main__":
    main()
