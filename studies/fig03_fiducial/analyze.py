"""The fiducial study's analysis (the paper's Figs. 3, 9 and 10 at N = 4096): ten stretches
from phi_init = 0.1, from the kept runs (runs/*/summary.json, stress.csv) and seed 1's kept
snapshots (snapshots/*.xyz.gz).

    /usr/bin/python3 studies/fig03_fiducial/analyze.py [--out DIR] [--png FILE]

Writes, in DIR (default: this folder):
  fig03.csv  per seed: P_max with the run's windows (0.1% of strain) and re-averaged over
             0.44% and 8.8% of strain (the strain the paper's 10,000- and 200,000-step windows
             span at N = 16384 and v_b = 10 cm/s), phi at the maximum; and the mean and sd;
  fig09.csv  per seed: each dissipation channel's share of the energy dissipated in the
             stretch, up to the maximum and up to the end (phi = 0.04);
  fig10.csv  seed 1: N(r < r_in) at r_in = 2-4 r0 and 8 r0 to half the box, with the local
             fractal dimension d ln N / d ln r_in fitted in both ranges, per snapshot;
  fig03_n16384.csv  as fig03.csv at the paper's N = 16384: ten BCCAs compressed straight
             to phi_init = 0.1 and stretched by the default protocol (n16384/,
             sweep_n16384.toml), each stopped once its stress stayed below half its maximum
             for 10% of strain;
  compression_history.csv  per seed, P_max after two compressions of the same BCCA that
             differ below phi = 0.05 only: the default's (the face speed's floor at
             c_s,eff(0.05), half the target) and one with the floor at c_s,eff(0.005), as a
             compression to phi = 0.5 with a snapshot at 0.01 has it; at N = 4096 (runs/
             against floor_0.005/) and at N = 16384 (n16384/ against the phi_init = 0.1
             runs of studies/fig05_phi_init, seeds 1-5, which also landed on snapshots at
             0.01, 0.02 and 0.05 on the way, and against n16384_floor/, seeds 6-10)."""
import glob
import json
import math
import os
import statistics
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import dustagg  # noqa: E402
from dustagg import laws  # noqa: E402
from dustagg.plot import neighbours_within, render  # noqa: E402

CHANNELS = ("normal", "sliding", "rolling", "twisting", "damping")
# The strain the paper's windows span: 10,000 and 200,000 steps of t_step = 1.9e-11 s with
# each face at v_b = 0.1 m/s (L_x grows by 2 v_b per unit time), in a box of L = 8.8 um
# (N = 16384 at phi = 0.1).
PAPER_WINDOW_STRAIN = {"10k": 10_000 * 2 * 0.1 * 1.9e-11 / 8.8e-6, "200k": 200_000 * 2 * 0.1 * 1.9e-11 / 8.8e-6}


def seed_of(run):
    """The run's seed: its summary's, or (a run from a sweep's compressed state) its folder's _sK."""
    return run.summary.get("seed") or int(os.path.basename(run.path).rsplit("_s", 1)[1])


def runs(root):
    out = []
    for path in sorted(glob.glob(os.path.join(root, "runs", "*", "summary.json")),
                       key=lambda p: int(os.path.basename(os.path.dirname(p)).rsplit("_s", 1)[1])):
        out.append(dustagg.read_run(os.path.dirname(path)))
    return out


def block_mean(y, k):
    """Means of consecutive blocks of k windows (equal windows: the mean over the longer one)."""
    n = len(y) // k
    return np.asarray(y[: n * k]).reshape(n, k).mean(axis=1)


def fig03(rs):
    rows = []
    for r in rs:
        p = r.stress["tensile_stress_x_Pa"]
        w = r.summary["stretch"]["window_strain"]
        row = {"seed": seed_of(r), "P_max_Pa": round(r.tensile_strength, 1),
               "phi_at_max": round(r.summary["phi_at_max"], 4)}
        for name, strain in PAPER_WINDOW_STRAIN.items():
            k = max(1, round(strain / w))
            row[f"P_max_{name}_windows_Pa"] = round(float(block_mean(p, k).max()), 1)
        rows.append(row)
    mean = {"seed": "mean"}
    sd = {"seed": "sd"}
    for key in rows[0]:
        if key == "seed":
            continue
        v = [row[key] for row in rows]
        mean[key] = round(statistics.mean(v), 4 if key == "phi_at_max" else 1)
        sd[key] = round(statistics.stdev(v), 4 if key == "phi_at_max" else 1) if len(v) > 1 else ""
    return rows + [mean, sd]


def fig09(rs):
    rows = []
    for r in rs:
        s = r.stress
        k = int(np.argmax(s["tensile_stress_x_Pa"]))
        row = {"seed": r.summary["seed"]}
        for at, idx in (("to_max", k), ("to_end", len(s["phi"]) - 1)):
            total = sum(s[f"diss_{c}_J"][idx] for c in CHANNELS)
            for c in CHANNELS:
                row[f"{c}_{at}"] = round(float(s[f"diss_{c}_J"][idx] / total), 4) if total > 0 else ""
        rows.append(row)
    return rows


def snapshots(root):
    out = []
    for path in glob.glob(os.path.join(root, "snapshots", "*.xyz.gz")):
        name = os.path.basename(path)[: -len(".xyz.gz")]
        xyz = dustagg.read_extxyz(path[: -len(".gz")])
        box = xyz["box_m"]
        phi = float(np.sum(4.0 / 3.0 * math.pi * xyz["radius"] ** 3) / np.prod(box))
        out.append((phi, name, xyz))
    return sorted(out, reverse=True)


def slope(r, n, lo, hi):
    m = (r >= lo) & (r <= hi) & (n > 0)
    return float(np.polyfit(np.log(r[m]), np.log(n[m]), 1)[0]) if m.sum() >= 2 else math.nan


def fig10(root):
    rows, curves = [], []
    for phi, name, xyz in snapshots(root):
        r0 = float(np.median(xyz["radius"]))
        half = 0.5 * float(xyz["box_m"].min()) / r0
        radii = np.geomspace(2.0, half, 30)
        n = neighbours_within(xyz["x"], xyz["box_m"], radii, r0)
        curves.append((phi, name, radii, n))
        rows.append({"snapshot": name, "phi": round(phi, 4), "half_box_r0": round(half, 1),
                     "N_within_4r0": round(float(np.interp(4.0, radii, n)), 3),
                     "D_2_to_4_r0": round(slope(radii, n, 2.0, 4.0), 3),
                     "D_8_r0_to_half_box": round(slope(radii, n, 8.0, half), 3)})
    return rows, curves



def compression_history(rs, large):
    """Per seed: P_max by the default compression and by one whose floor is c_s,eff(0.005)."""
    slow_small = {seed_of(r): r for r in runs(os.path.join(HERE, "floor_0.005"))}
    slow_large = {seed_of(r): r for r in runs(os.path.join(HERE, "..", "fig05_phi_init")) if abs(r.phi_init - 0.1) < 1e-6}
    slow_large.update({seed_of(r): r for r in runs(os.path.join(HERE, "n16384_floor"))})  # seeds 6-10
    rows = []
    for n, default, slow in ((4096, rs, slow_small), (16384, large, slow_large)):
        for r in default:
            other = slow.get(seed_of(r))
            if other is None:
                continue
            rows.append({"N": n, "seed": seed_of(r), "P_max_default_Pa": round(r.tensile_strength, 1),
                         "P_max_floor_0.005_Pa": round(other.tensile_strength, 1),
                         "slow_over_default": round(other.tensile_strength / r.tensile_strength, 4)})
    return rows


def plot(rs, curves, png, large=()):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 4, figsize=(17, 4))
    mat = rs[0].material
    phis = np.linspace(0.04, 0.1, 50)
    kataoka = [laws.compressive_strength(mat, p) for p in phis]
    kataoka_low = [laws.compressive_strength(mat, p, form="low_phi") for p in phis]
    for ax, name in zip(axes[:2], ("run windows (0.1% of strain)", "200k")):
        for n, r in [(4096, r) for r in rs] + [(16384, r) for r in large]:
            s = r.stress
            style = {"color": "k", "zorder": 3, "label": "N = 16384" if r is large[0] else None} if n == 16384 else {}
            if name == "200k":
                k = max(1, round(PAPER_WINDOW_STRAIN["200k"] / r.summary["stretch"]["window_strain"]))
                ax.plot(block_mean(s["phi"], k), block_mean(s["tensile_stress_x_Pa"], k) / 1e3, lw=0.8, **style)
            else:
                ax.plot(s["phi"], s["tensile_stress_x_Pa"] / 1e3, lw=0.8 if n == 16384 else 0.4, **style)
        ax.plot(phis, np.array(kataoka) / 1e3, "y--", label="compressive strength (Kataoka et al. 2013)")
        ax.plot(phis, np.array(kataoka_low) / 1e3, "y:", label="its low-phi form E_roll/r0^3 phi^3 (the paper's line)")
        ax.set(xlabel="phi", ylabel="P_x [kPa]", ylim=(-2, None),
               title="windows of 8.8% of strain (the paper's 200,000 steps)" if name == "200k" else name)
        ax.invert_xaxis()
        ax.legend(fontsize=7)
    ax = axes[2]
    s = rs[0].stress
    total = sum(s[f"diss_{c}_J"] for c in CHANNELS)
    ax.plot(s["phi"], total, "b", label="total")
    for c in CHANNELS:
        ax.plot(s["phi"], s[f"diss_{c}_J"], lw=0.9, label=c)
    ax.axvline(rs[0].summary["phi_at_max"], color="grey")
    ax.set(xlabel="phi", ylabel="energy dissipated in the stretch [J] (seed 1)", yscale="log")
    ax.invert_xaxis()
    ax.legend(fontsize=7)
    ax = axes[3]
    for phi, name, radii, n in curves:
        ax.loglog(radii, n, lw=0.9, label=f"phi = {phi:.3f}")
    x = np.geomspace(2, 30, 10)
    ax.loglog(x, 0.3 * x**2, "b--", lw=0.7, label="D = 2")
    ax.loglog(x, 0.03 * x**3, "r--", lw=0.7, label="D = 3")
    ax.set(xlabel="r_in / r0 (to half the box)", ylabel="N(r < r_in) (seed 1)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def plot_renders(root, png):
    """The paper's Figs. 1 and 2 for seed 1: the BCCA, the compressed aggregate and the
    stretched snapshots, seen along z."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = ["initial", "compressed"] + [n for _, n, _ in snapshots(root) if n.startswith("snapshot")]
    frames = {n: xyz for _, n, xyz in snapshots(root)}
    names = [n for n in names if n in frames]
    if not names:
        return
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.4), squeeze=False)
    for ax, name in zip(axes[0], names):
        xyz = frames[name]
        box = xyz["box_m"]
        x = xyz["x"] - (xyz["origin_m"] + 0.5 * box)  # centred on the box
        phi = float(np.sum(4.0 / 3.0 * math.pi * xyz["radius"] ** 3) / np.prod(box))
        title = "the BCCA, N = 4096" if name == "initial" else f"{'compressed' if name == 'compressed' else 'stretched'}, phi = {phi:.3f}"
        render(ax, x, xyz["radius"], box, title=title)
    fig.tight_layout()
    fig.savefig(png, dpi=150)


def main():
    args = dustagg.analysis_arguments(__doc__, HERE, png_help="also draw Figs. 3, 9 and 10 here, and Figs. 1-2 (renders) as fig01_02.png beside it")
    rs = runs(HERE)
    if not rs:
        raise SystemExit("no finished runs kept yet: bash studies/fig03_fiducial/run.sh")
    t3 = fig03(rs)
    dustagg.write_csv(os.path.join(args.out, "fig03.csv"), t3)
    dustagg.write_csv(os.path.join(args.out, "fig09.csv"), fig09(rs))
    large = runs(os.path.join(HERE, "n16384"))
    history = compression_history(rs, large)
    if history:
        dustagg.write_csv(os.path.join(args.out, "compression_history.csv"), history)
        for n in (4096, 16384):
            q = [r["slow_over_default"] for r in history if r["N"] == n]
            if q:
                print(f"N = {n}: P_max with the floor at c_s,eff(0.005) over the default's: {statistics.mean(q):.3f} "
                      f"+- {statistics.stdev(q) / math.sqrt(len(q)) if len(q) > 1 else 0.0:.3f} (standard error, {len(q)} seeds)")
    if large:
        t3_large = fig03(large)
        dustagg.write_csv(os.path.join(args.out, "fig03_n16384.csv"), t3_large)
        m = t3_large[-2]
        print(f"N = 16384, {len(large)} runs: P_max {m['P_max_Pa']:.0f} Pa, with the paper's 10k / 200k windows "
              f"{m['P_max_10k_windows_Pa']:.0f} / {m['P_max_200k_windows_Pa']:.0f} Pa; phi_at_max {m['phi_at_max']}")
    t10, curves = fig10(HERE)
    if t10:
        dustagg.write_csv(os.path.join(args.out, "fig10.csv"), t10)
    law = laws.tensile_strength(rs[0].material, 0.1)
    m = t3[-2]
    print(f"{len(rs)} runs: P_max {m['P_max_Pa']:.0f} +- {t3[-1]['P_max_Pa']} Pa ({m['P_max_Pa'] / law:.2f} of the law), "
          f"with the paper's 10k / 200k windows {m['P_max_10k_windows_Pa']:.0f} / {m['P_max_200k_windows_Pa']:.0f} Pa; "
          f"phi_at_max {m['phi_at_max']}")
    for row in t10:
        print(f"  {row['snapshot']}: phi {row['phi']}, D(2-4 r0) {row['D_2_to_4_r0']}, D(8 r0 - L/2) {row['D_8_r0_to_half_box']}")
    if args.png:
        plot(rs, curves, args.png, large)
        plot_renders(HERE, os.path.join(os.path.dirname(os.path.abspath(args.png)), "fig01_02.png"))


if __name__ == "__main__":
    main()
