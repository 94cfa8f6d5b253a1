#!/usr/bin/env python3
"""Renumber the monomers of an aggregate along a Z-order (Morton) curve of their positions in
the box, so that monomers close in space are close in index; writes the same aggregate
otherwise unchanged. Reads and writes either extended XYZ (IN ends in .xyz) or a LAMMPS data
file (atom style sphere: the Atoms lines are reordered and their ids renumbered 1..N). Both
formats use the same key (1024 bins per axis from the box's lower corner), so the XYZ and the
data file of one network come out in the same order.

LAMMPS sorts its atoms spatially by itself (atom_modify sort, on by default); dustagg keeps
the order of its input, which for its own BCCA generator is already local (a sub-cluster's
monomers are contiguous: 85% of the contacts of a compressed N = 1024 BCCA join monomers
less than 16 apart in index, against 6% in the benchmark networks' generator order).
Usage: sort_network.py IN OUT"""
import re
import sys


def morton3(ix, iy, iz, bits=10):
    code = 0
    for b in range(bits):
        code |= ((ix >> b) & 1) << (3 * b) | ((iy >> b) & 1) << (3 * b + 1) | ((iz >> b) & 1) << (3 * b + 2)
    return code


def morton_key(pos, origin, L):
    q = [min(1023, max(0, int((pos[a] - origin[a]) / L[a] * 1024) % 1024)) for a in range(3)]
    return morton3(*q)


def sort_xyz(lines):
    n = int(lines[0])
    header = lines[1]
    lat = [float(v) for v in re.search(r'Lattice="([^"]*)"', header).group(1).split()]
    org = re.search(r'Origin="([^"]*)"', header)
    origin = [float(v) for v in org.group(1).split()] if org else [0.0, 0.0, 0.0]
    L = (lat[0], lat[4], lat[8])
    rows = lines[2:2 + n]
    rows.sort(key=lambda row: morton_key([float(v) for v in row.split()[1:4]], origin, L))
    return [f"{n}", f"{header} sorted=morton"] + rows


def sort_lammps_data(lines):
    lo, hi = [0.0] * 3, [0.0] * 3
    for line in lines:
        w = line.split()
        for a, name in enumerate(("xlo", "ylo", "zlo")):
            if len(w) >= 4 and w[2] == name:
                lo[a], hi[a] = float(w[0]), float(w[1])
    L = [hi[a] - lo[a] for a in range(3)]
    start = next(k for k, line in enumerate(lines) if line.startswith("Atoms")) + 2  # a blank line follows
    end = start
    while end < len(lines) and lines[end].strip():
        end += 1
    # atom style sphere: id type diameter density x y z [ix iy iz]
    atoms = [line.split() for line in lines[start:end]]
    atoms.sort(key=lambda w: morton_key([float(v) for v in w[4:7]], lo, L))
    renumbered = [" ".join([str(k + 1)] + w[1:]) for k, w in enumerate(atoms)]
    rest = lines[end:]
    if any(line.strip() and line.split()[0][0].isalpha() for line in rest):
        sys.exit("sort_network.py: sections after Atoms (Velocities, Bonds, ...) are not supported")
    return [lines[0] + " sorted=morton"] + lines[1:start] + renumbered + rest


def main():
    src, out = sys.argv[1], sys.argv[2]
    lines = open(src).read().splitlines()
    result = sort_xyz(lines) if src.endswith(".xyz") else sort_lammps_data(lines)
    with open(out, "w") as f:
        f.write("\n".join(result) + "\n")


if __name__ == "__main__":
    main()
