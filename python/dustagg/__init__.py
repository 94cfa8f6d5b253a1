"""dustagg's Python side: readers for every file a run or a sweep writes, the strength laws,
and the plots of one run or one sweep. Pure Python on numpy and matplotlib (Debian's
python3-numpy and python3-matplotlib; run with /usr/bin/python3).

    import dustagg
    run = dustagg.read_run("out/t")           # summary, config, stress, compression, thermo
    run.stress["tensile_stress_x_Pa"], run.tensile_strength
    sweep = dustagg.read_sweep("out/sweep")   # table.csv, fit.json and every run
    state = dustagg.read_state("out/t/final.state")   # positions, velocities, contacts
    dustagg.laws.tensile_strength(dustagg.laws.ICE, 0.1)
    dustagg.run({"generate": {"n": 256}, "compress": {"target_filling_factor": 0.1},
                 "stretch": {}}, "out/nb")    # the engine itself (the dustagg_native module)
"""
from . import laws
from .engine import generate, pair_constants, resolve_config, run
from .io import Run, State, Sweep, analysis_arguments, read_extxyz, read_run, read_state, read_sweep, read_table, read_trajectory, write_csv
from .stress_peaks import StressPeaks, stress_peaks

__all__ = ["analysis_arguments", "laws", "generate", "pair_constants", "resolve_config", "run", "Run", "State", "Sweep", "read_extxyz", "read_run", "read_state", "read_sweep", "read_table", "read_trajectory", "stress_peaks", "StressPeaks", "write_csv"]
