#!/usr/bin/python3
"""P_max of stretches of the same aggregates at several boundary speeds (issue 4; written by
scripts/dense_vb_check.sh), with how far the stretch had come when the stress peaked:

  /usr/bin/python3 python/dense_vb_table.py KEEP_DIR

For each run (KEEP_DIR/<id>/summary.json, stress.csv, config.toml): phi_init, v_b, the stress
window, P_max, P_max over blocks of ten windows, the strain at the maximum
(phi_init / phi_at_max - 1), the strain one window spans (2 v_b average_steps dt / L_x0), and the time from the start of the stretch to the middle of the
window of the maximum in units of the crossing time L_x0 / c_s,eff(phi_init), with Kataoka's
c_s,eff = sqrt(E_roll / (rho0 r0^3)) phi, E_roll = 6 pi^2 gamma r0 xi_crit. (The hypothesis this
tested: a maximum within about one crossing comes before the load has spread through the box
and so depends on v_b. At phi_init = 0.5 it does not, within 4% from 0.1 to 0.01 m/s:
docs/results.md.)
"""
import csv
import json
import math
import os
import re
import sys

from block_windows import block_max


def config_number(text, key):
    m = re.search(rf"^{key} = ([0-9.eE+-]+)", text, re.M)
    return float(m.group(1))


def main():
    keep = sys.argv[1]
    print(f"{'run':28s} {'phi_init':>8s} {'v_b':>5s} {'window':>6s} {'P_max [Pa]':>10s} {'x10 [Pa]':>10s} "
          f"{'strain at max':>13s} {'window strain':>13s} {'crossings':>9s}")
    for rid in sorted(os.listdir(keep)):
        d = os.path.join(keep, rid)
        if not os.path.isfile(os.path.join(d, "summary.json")):
            continue
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        with open(os.path.join(d, "config.toml")) as f:
            cfg = f.read()
        with open(os.path.join(d, "stress.csv")) as f:
            rows = list(csv.DictReader(f))
        p = [float(r["Px_Pa"]) for r in rows]
        x10 = block_max(p, 10) if len(p) >= 10 else float("nan")
        st = s["stretch"]
        phi0, vb, window = s["phi_init"], st["boundary_speed_m_s"], st["average_steps"]
        rho = config_number(cfg, "density")
        e_roll = 6 * math.pi**2 * s["gamma_J_m2"] * s["r0_m"] * s["xi_crit_m"]
        c_s = math.sqrt(e_roll / (rho * s["r0_m"] ** 3)) * phi0
        # y and z are fixed, so phi L_x is constant: L_x0 from the final L_x and phi.
        lx0 = float(rows[-1]["Lx_m"]) * float(rows[-1]["phi"]) / phi0
        # The window of the maximum (runs before session 5 did not record it: the largest row).
        w_max = st.get("window_at_max", p.index(max(p)))
        t_max = (w_max + 0.5) * window * s["dt_s"]
        strain = phi0 / s["phi_at_max"] - 1
        print(f"{rid:28s} {phi0:8.3f} {vb:5.2f} {window:6d} {s['tensile_strength_Pa']:10.0f} "
              f"{x10:10.0f} {strain:13.4f} {2 * vb * window * s['dt_s'] / lx0:13.5f} "
              f"{t_max * c_s / lx0:9.2f}")


if __name__ == "__main__":
    main()
