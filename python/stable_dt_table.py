#!/usr/bin/python3
"""The stretch's time step against its predicted stability bound, seed by seed: the bound
2/omega_max of the contacts at the start and at the end of a stretch (summary.json's
stable_dt_tc and stable_dt_tc_final, written by dustagg run), and for each time step whether
the stretch ran (with its energy balance's drift, in units of the boundary work) or blew up
(its log kept in unstable/ beside the runs, as scripts/stretch_dt_check_N1024.sh and
scripts/dense_stretch_dt_check_N1024.sh keep them), or was refused at the start (a log in
unstable/ with dustagg's refusal: not counted).

  /usr/bin/python3 python/stable_dt_table.py RUN_PATTERN "DT..." SEED... [--bound BOUND_PATTERN]

RUN_PATTERN names a run folder with {seed} and {dt} in place of the seed and the time step
(in t_c), e.g. results/dense_stretch_dt_check_N1024/phi0.5_s{seed}_dt{dt}; the bound is read
from the first run of the seed whose summary.json has it, or from BOUND_PATTERN (with {seed}).
"""
import json
import os
import sys

from compare_stretches import energy_drift


def bounds(folder):
    path = os.path.join(folder, "summary.json")
    if not os.path.exists(path):
        return None
    st = json.load(open(path)).get("stretch", {})
    if "stable_dt_tc" not in st:
        return None
    return st["stable_dt_tc"], st.get("stable_dt_tc_final")


def main(argv):
    args = argv[1:]
    bound_pattern = None
    if "--bound" in args:
        k = args.index("--bound")
        bound_pattern = args[k + 1]
        del args[k:k + 2]
    if len(args) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    pattern, dts, seeds = args[0], args[1].split(), args[2:]
    print("seed\tstable dt [t_c] at start\tat end\t" + "\t".join("dt %s" % dt for dt in dts))
    agree, disagree = 0, 0
    for s in seeds:
        found = None
        if bound_pattern:
            found = bounds(bound_pattern.format(seed=s))
        for dt in dts:
            if found is None:
                found = bounds(pattern.format(seed=s, dt=dt))
        cells = []
        for dt in dts:
            folder = pattern.format(seed=s, dt=dt)
            log = os.path.join(os.path.dirname(folder), "unstable", os.path.basename(folder) + ".log")
            if os.path.exists(os.path.join(folder, "summary.json")):
                drift = energy_drift(folder)
                cells.append("ran" + (" (drift %.1e)" % drift if drift is not None else ""))
                ran = True
            elif os.path.exists(log):
                # dustagg run refuses a stretch at or above the bound before its first step.
                refused = "largest stable time step" in open(log).read()
                cells.append("refused" if refused else "blew up")
                if refused:
                    continue
                ran = False
            else:
                cells.append("-")
                continue
            if found is not None:
                if ran == (float(dt) < found[0]):
                    agree += 1
                else:
                    disagree += 1
        start = "%.4f" % found[0] if found else "-"
        end = "%.4f" % found[1] if found and found[1] is not None else "-"
        print("%s\t%s\t%s\t%s" % (s, start, end, "\t".join(cells)))
    print("runs that ran below the bound or blew up at or above it: %d; the others: %d" % (agree, disagree))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
