"""dustagg.stress_peaks on curves whose peak is known: a parabola read exactly, and a
parabola under an alternating noise, where the largest window rides on the noise and the
moving mean and the parabola's vertex do not."""
import unittest

import numpy as np

import dustagg


class Curve:
    """What stress_peaks reads of a run: its strain and its stress windows."""

    def __init__(self, strain, stress):
        self._strain = np.asarray(strain)
        self.stress = {"tensile_stress_x_Pa": np.asarray(stress)}

    def strain(self):
        return self._strain


def parabola(eps, top_Pa=1000.0, at=0.5, width=0.2):
    return top_Pa * (1.0 - ((eps - at) / width) ** 2)


class StressPeaks(unittest.TestCase):
    eps = np.arange(0.0, 1.0, 0.001)  # windows of 0.1% of strain, as the default's

    def test_a_parabola_is_read_exactly(self):
        q = dustagg.stress_peaks(Curve(self.eps, parabola(self.eps)))
        self.assertAlmostEqual(q.largest_window_Pa, 1000.0, delta=1e-9)
        self.assertAlmostEqual(q.parabola_peak_Pa, 1000.0, delta=1e-6)
        # The moving mean over +-0.5% (windows k = -5..5 about the top) lowers a parabola's top
        # by top * mean(k^2) * (0.001 / width)^2, mean(k^2) = 10: 0.25 Pa.
        self.assertAlmostEqual(q.moving_mean_peak_Pa, 1000.0 - 1000.0 * 10 * (0.001 / 0.2) ** 2, delta=1e-6)
        self.assertLess(q.scatter_over_peak, 1e-3)

    def test_the_largest_window_rides_on_the_noise(self):
        noise = 50.0 * np.where(np.arange(len(self.eps)) % 2 == 0, 1.0, -1.0)
        q = dustagg.stress_peaks(Curve(self.eps, parabola(self.eps) + noise))
        self.assertAlmostEqual(q.largest_window_Pa, 1050.0, delta=0.1)
        self.assertAlmostEqual(q.moving_mean_peak_Pa, 1000.0, delta=6.0)  # 11 windows: one +-50 left over
        self.assertAlmostEqual(q.parabola_peak_Pa, 1000.0, delta=2.0)
        self.assertAlmostEqual(q.scatter_over_peak, 0.05, delta=0.005)


if __name__ == "__main__":
    unittest.main()
