"""The which-radius study's radii: for every settled state a stretch starts from (the shared
compressions' compressed*.state in out/which_radius/), the moments of the monomer radii and
the reduced radii of its contacts (and the relative sd its config drew the radii with), kept as a compact table so that the analysis needs no
scratch files.

    /usr/bin/python3 studies/which_radius/measure_radii.py

Writes studies/which_radius/data/radii.csv: per state (its sweep, compression id, file), N,
phi, the number mean <r>, the surface-weighted mean <r^3>/<r^2>, the volume-weighted mean
<r^4>/<r^3>, the contacts and the harmonic and arithmetic means of their reduced radii
R = r_i r_j/(r_i + r_j). Rows of states already in the table are kept; new ones are added."""
import csv
import glob
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "python"))
import dustagg  # noqa: E402

TABLE = os.path.join(HERE, "data", "radii.csv")
FIELDS = ["sweep", "compression", "state", "relative_sd", "N", "phi", "r_number_m", "r_surface_m", "r_volume_m", "contacts",
          "R_contact_harmonic_m", "R_contact_mean_m"]


def row_of(sweep, compression, path):
    import tomllib

    with open(os.path.join(os.path.dirname(path), "config.toml"), "rb") as fh:
        sd = tomllib.load(fh)["generate"].get("radius_relative_sd", 0.0)
    s = dustagg.read_state(path)
    r = s.radius
    i, j = s.contacts["i"], s.contacts["j"]
    R = r[i] * r[j] / (r[i] + r[j])
    phi = float((4.0 / 3.0 * np.pi * r**3).sum() / np.prod(s.box_m))
    return {"sweep": sweep, "compression": compression, "state": os.path.basename(path), "relative_sd": sd, "N": len(r), "phi": f"{phi:.6f}",
            "r_number_m": f"{r.mean():.6e}", "r_surface_m": f"{(r**3).sum() / (r**2).sum():.6e}",
            "r_volume_m": f"{(r**4).sum() / (r**3).sum():.6e}", "contacts": len(R),
            "R_contact_harmonic_m": f"{1.0 / (1.0 / R).mean():.6e}", "R_contact_mean_m": f"{R.mean():.6e}"}


def main():
    rows = {}
    if os.path.exists(TABLE):
        with open(TABLE) as fh:
            rows = {(r["sweep"], r["compression"], r["state"]): r for r in csv.DictReader(fh)}
    for path in sorted(glob.glob(os.path.join(ROOT, "out", "which_radius", "*", "compressions", "*", "compressed*.state"))):
        compression = os.path.basename(os.path.dirname(path))
        sweep = os.path.basename(os.path.dirname(os.path.dirname(os.path.dirname(path))))
        key = (sweep, compression, os.path.basename(path))
        if key not in rows:
            rows[key] = row_of(*key[:2], path)
    os.makedirs(os.path.dirname(TABLE), exist_ok=True)
    dustagg.write_csv(TABLE, [rows[k] for k in sorted(rows)])
    print(f"{TABLE}: {len(rows)} states")


if __name__ == "__main__":
    main()
