"""Readers for the files dustagg writes. One reader per format; every script and study uses
these. Tables come back as dicts of numpy arrays keyed by column name."""
import gzip
import json
import os
import tomllib
from dataclasses import dataclass, field

import numpy as np


def _open_text(path):
    """A file, or its gzipped copy PATH.gz (as studies keep large tables)."""
    if os.path.exists(path):
        return open(path, encoding="utf-8")
    if os.path.exists(path + ".gz"):
        return gzip.open(path + ".gz", "rt", encoding="utf-8")
    raise FileNotFoundError(path)


def exists(path):
    return os.path.exists(path) or os.path.exists(path + ".gz")


# Columns of dustagg 0.1 under the names they carry now, per file: a table written by 0.1
# reads as one written today.
RENAMED_COLUMNS = {
    "stress.csv": {"time_s": "stretch_time_s", "Px_Pa": "tensile_stress_x_Pa"},
    "compress.tsv": {"pressure_Pa": "compressive_pressure_Pa", "pressure_virial_Pa": "compressive_pressure_virial_Pa"},
}


def read_table(path):
    """A dustagg table (.tsv tab-separated, .csv comma-separated; lines starting with # are
    comments) as {column: numpy array of float}, with the columns of older versions under
    their current names (RENAMED_COLUMNS)."""
    sep = "," if path.endswith(".csv") else "\t"
    with _open_text(path) as f:
        lines = [line for line in f if line.strip() and not line.startswith("#")]
    if not lines:
        raise ValueError(f"{path}: empty table")
    names = lines[0].rstrip("\n").split(sep)
    rows = [line.rstrip("\n").split(sep) for line in lines[1:]]
    for k, r in enumerate(rows):
        if len(r) != len(names):
            raise ValueError(f"{path}:{k + 2}: {len(r)} fields, the header has {len(names)}")
    data = np.array(rows, dtype=float).reshape(len(rows), len(names))
    renamed = RENAMED_COLUMNS.get(os.path.basename(path).removesuffix(".gz"), {})
    return {renamed.get(n, n): data[:, c] for c, n in enumerate(names)}


def analysis_arguments(doc, default_out, png_help="also draw the study's figure into this file"):
    """The command line every study's analyze.py takes: --out DIR (where its tables go, the
    study's folder by default; made if missing) and --png FILE. doc: the analysis's
    docstring, whose first paragraph is the description."""
    import argparse

    ap = argparse.ArgumentParser(description=doc.split("\n\n")[0])
    ap.add_argument("--out", default=default_out)
    ap.add_argument("--png", help=png_help)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    return args


def write_csv(path, rows):
    """A list of dicts (one per row, the same keys) as CSV with a header: the compact tables
    the studies keep."""
    import csv

    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def _column(table, *names):
    """The first of `names` the table has (columns renamed between versions)."""
    for n in names:
        if n in table:
            return table[n]
    raise KeyError(f"none of {names} in the table")


@dataclass
class Run:
    """One run's output folder."""

    path: str
    summary: dict
    config: dict
    _tables: dict = field(default_factory=dict, repr=False)

    def _table(self, name):
        if name not in self._tables:
            p = os.path.join(self.path, name)
            self._tables[name] = read_table(p) if exists(p) else None
        return self._tables[name]

    @property
    def stress(self):
        """stress.csv: a row per stress window (None without a stretch)."""
        return self._table("stress.csv")

    @property
    def compression(self):
        """compress.tsv: a row per pressure window (None without a compression)."""
        return self._table("compress.tsv")

    @property
    def thermo(self):
        """thermo.tsv: energies, contacts, box, phi and the stress tensor every thermo_every steps."""
        return self._table("thermo.tsv")

    @property
    def tensile_strength(self):
        return self.summary.get("tensile_strength_Pa")

    @property
    def phi_init(self):
        return self.summary.get("phi_init")

    @property
    def material(self):
        """The run's material inputs, from its resolved config."""
        from .laws import Material

        m = self.config["material"]
        return Material(m["preset"], m["radius"], m["density"], m["surface_energy"], m["poisson_ratio"], m["youngs_modulus"],
                        m["rolling_critical"])

    def strain(self):
        """The stretch's strain (L_x - L_x0)/L_x0 at each window's end; phi L_x is constant."""
        s = self.stress
        return self.phi_init / s["phi"] - 1.0


def read_run(path):
    """A run folder: summary.json and config.toml (both required), tables on demand."""
    if not os.path.isdir(path):
        raise FileNotFoundError(f"{path}: not a folder")
    sp = os.path.join(path, "summary.json")
    if not os.path.exists(sp):
        raise FileNotFoundError(f"{path}: no summary.json (not a finished dustagg run)")
    with open(sp, encoding="utf-8") as f:
        summary = json.load(f)
    config = {}
    for name in ("config.toml", "config.in.toml"):
        if os.path.exists(os.path.join(path, name)):
            with open(os.path.join(path, name), "rb") as f:
                config = tomllib.load(f)
            break
    return Run(path, summary, config)


@dataclass
class Sweep:
    """A sweep's output folder (or a study's kept copy of one)."""

    path: str
    table: dict
    fit: list
    run_ids: list

    def run(self, run_id):
        return read_run(os.path.join(self.path, "runs", run_id))

    def runs(self):
        return [self.run(r) for r in self.run_ids]


def read_sweep(path):
    """table.csv (a row per grid point: mean and sd of P_max over seeds), fit.json (P0, beta, C
    per group) and the finished runs under runs/."""
    runs_dir = os.path.join(path, "runs")
    if not os.path.isdir(runs_dir):
        raise FileNotFoundError(f"{path}: no runs/ folder (not a dustagg sweep)")
    ids = sorted(d for d in os.listdir(runs_dir) if os.path.exists(os.path.join(runs_dir, d, "summary.json")))
    table = read_table(os.path.join(path, "table.csv")) if exists(os.path.join(path, "table.csv")) else {}
    fit = []
    if os.path.exists(os.path.join(path, "fit.json")):
        with open(os.path.join(path, "fit.json"), encoding="utf-8") as f:
            fit = json.load(f)
    return Sweep(path, table, fit, ids)


@dataclass
class State:
    """A state file (compressed.state, final.state, checkpoints' state part): every value exact."""

    step: int
    time_s: float
    box_m: np.ndarray            # L_x, L_y, L_z
    box_rate_m_s: np.ndarray     # dL/dt per axis
    x: np.ndarray                # (N, 3) positions, box centred on 0 [m]
    v: np.ndarray                # (N, 3) [m/s]
    omega: np.ndarray            # (N, 3) [rad/s]
    force: np.ndarray            # (N, 3) [N]
    torque: np.ndarray           # (N, 3) [N m]
    radius: np.ndarray           # (N,) [m]
    material: np.ndarray         # (N,) each monomer's material index (0: [material], 1: [mix])
    contacts: dict               # i, j, n1 (M,3), n2 (M,3), twist_rad, contact_radius_a0 (x = a/a0)


def _hex(w):
    return float.fromhex(w)


def read_state(path):
    """A dustagg-state file (version 1 to 4; 4 is a mix of materials). Contacts: the pairs (i < j) in contact, their
    contact pointers n1, n2 (unit vectors fixed in each monomer), twist angle and the contact
    radius in units of the equilibrium one (the JKR x = a/a0)."""
    with _open_text(path) as f:
        lines = f.read().split("\n")
    head = lines[0].split()
    if len(head) != 2 or head[0] != "dustagg-state" or head[1] not in ("1", "2", "3", "4"):
        raise ValueError(f"{path}:1: not a dustagg state file of version 1 to 4")
    mixed = head[1] == "4"  # each particle line ends with its material index
    values = {}
    k = 1
    while not lines[k].startswith("particles"):
        w = lines[k].split()
        values[w[0]] = [int(w[1])] if w[0] == "step" else [_hex(t) for t in w[1:]]
        k += 1
    n = int(lines[k].split()[1])
    rows = [lines[k + 1 + i].split() for i in range(n)]
    p = np.array([[_hex(t) for t in r[:16]] for r in rows]).reshape(n, 16)
    material = np.array([int(r[16]) for r in rows] if mixed else [0] * n, dtype=np.uint8)
    k += 1 + n
    m = int(lines[k].split()[1])
    c = [lines[k + 1 + i].split() for i in range(m)]
    ij = np.array([[int(r[0]), int(r[1])] for r in c], dtype=np.int64).reshape(m, 2)
    rest = np.array([[_hex(t) for t in r[2:]] for r in c]).reshape(m, 8)
    box = values["box"]
    return State(
        step=int(values["step"][0]), time_s=values["time"][0], box_m=np.array(box[:3]), box_rate_m_s=np.array(box[3:6]),
        x=p[:, 0:3], v=p[:, 3:6], omega=p[:, 6:9], force=p[:, 9:12], torque=p[:, 12:15], radius=p[:, 15], material=material,
        contacts={"i": ij[:, 0], "j": ij[:, 1], "n1": rest[:, 0:3], "n2": rest[:, 3:6], "twist_rad": rest[:, 6],
                  "contact_radius_a0": rest[:, 7]})


def read_extxyz(path):
    """An extended XYZ file as dustagg writes it: {"box_m", "origin_m", "x", "v", "omega",
    "radius", "material" (a mix's material indices, or None), "info"} (positions as in the file; `info` holds the header's other keys)."""
    import shlex

    with _open_text(path) as f:
        n = int(f.readline())
        header = f.readline()
        rows = [f.readline().split() for _ in range(n)]
    info = {}
    for tok in shlex.split(header):
        if "=" in tok:
            key, val = tok.split("=", 1)
            info[key] = val
    lattice = np.array(info.pop("Lattice").split(), dtype=float).reshape(3, 3)
    origin = np.array(info.pop("Origin", "0 0 0").split(), dtype=float)
    props = info.pop("Properties").split(":")
    cols, c = {}, 1  # column 0 is the species
    for name, kind, width in zip(props[0::3], props[1::3], props[2::3]):
        if name == "species":
            continue
        cols[name] = (c, int(width))
        c += int(width)
    data = np.array([r[1:] for r in rows], dtype=float).reshape(n, c - 1)

    def take(*names):
        for name in names:
            if name in cols:
                a, w = cols[name]
                out = data[:, a - 1:a - 1 + w]
                return out[:, 0] if w == 1 else out
        return None

    return {"box_m": np.diag(lattice), "origin_m": origin, "species": [r[0] for r in rows], "x": take("pos"),
            "v": take("velo", "velocities"), "omega": take("omega", "angular_velocities"), "radius": take("radius"),
            "material": None if take("material") is None else take("material").astype(np.uint8), "info": info}


def read_trajectory(path):
    """trajectory.gsd as a list of frames, each a dict of numpy arrays: step, time_s, phi,
    box_m, stress_Pa (xx yy zz xy xz yz, tension positive), position_m, velocity_m_s,
    angular_velocity_rad_s, radius_m (exact), and, where the run wrote the contact network,
    contacts: {pair, overlap_m, normal_force_N, sliding_m, rolling_m, twisting_rad, slipping}.
    Needs Debian's python3-gsd."""
    import gsd.fl

    frames = []
    with gsd.fl.open(path, "rb") as f:
        for k in range(f.nframes):
            def chunk(name, k=k):
                return f.read_chunk(k, name) if f.chunk_exists(k, name) else None

            fr = {key: chunk("log/dustagg/" + key) for key in ("step", "time_s", "phi", "box_m", "stress_Pa")}
            fr["step"] = int(fr["step"][0])
            fr["time_s"], fr["phi"] = float(fr["time_s"][0]), float(fr["phi"][0])
            for key in ("position_m", "velocity_m_s", "angular_velocity_rad_s", "radius_m"):
                fr[key] = chunk("log/particles/dustagg/" + key)
            pair = chunk("log/dustagg/contacts/pair")
            if f.chunk_exists(k, "log/dustagg/contacts/overlap_m") or pair is not None:
                fr["contacts"] = {key: chunk("log/dustagg/contacts/" + key) for key in
                                  ("pair", "overlap_m", "normal_force_N", "sliding_m", "rolling_m", "twisting_rad", "slipping")}
            frames.append(fr)
    return frames
