"""The peak of a stretch's stress curve read three ways, for comparing aggregates of different
sizes: the largest window (the run's P_max), the largest of the windows' moving mean, and the
vertex of a parabola fitted to the windows about that. The largest window rides on the
windows' scatter about the curve, which is larger in smaller aggregates
(studies/parameters/README.md)."""
from dataclasses import dataclass

SMOOTH_STRAIN = 0.005  # the moving mean's half-width in strain
FIT_STRAIN = 0.04      # the parabola's half-width in strain
SCATTER_STRAIN = 0.025  # the scatter is measured within this of the moving mean's maximum


@dataclass
class StressPeaks:
    largest_window_Pa: float   # the run's P_max
    moving_mean_peak_Pa: float  # the largest moving mean over +-SMOOTH_STRAIN
    parabola_peak_Pa: float     # the vertex of a parabola over +-FIT_STRAIN of that maximum
    scatter_over_peak: float    # the windows' sd about the moving mean near it, over its maximum


def stress_peaks(run, smooth_strain=SMOOTH_STRAIN, fit_strain=FIT_STRAIN):
    """StressPeaks of a finished run (dustagg.read_run) with a stretch."""
    import numpy as np

    eps = np.asarray(run.strain(), float)
    p = np.asarray(run.stress["tensile_stress_x_Pa"], float)
    # The windows are even in strain: the moving mean over those within +-smooth_strain, where
    # the whole span lies inside the curve.
    half = max(1, int(round(smooth_strain / np.median(np.diff(eps)))))
    mean = np.full_like(p, np.nan)
    mean[half:len(p) - half] = np.convolve(p, np.ones(2 * half + 1) / (2 * half + 1), mode="valid")
    i = int(np.nanargmax(mean))
    near = np.abs(eps - eps[i]) <= SCATTER_STRAIN
    fit = np.abs(eps - eps[i]) <= fit_strain
    c = np.polyfit(eps[fit], p[fit], 2)
    top = -c[1] / (2 * c[0]) if c[0] < 0 else eps[i]  # a parabola that opens upwards has no top: the moving mean's
    top = min(max(top, eps[fit].min()), eps[fit].max())
    return StressPeaks(float(p.max()), float(mean[i]), float(np.polyval(c, top)),
                       float(np.nanstd((p - mean)[near]) / mean[i]))
