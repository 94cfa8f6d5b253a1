"""The compiled module (dustagg_native) through dustagg's Python API: an aggregate generated in
Python is the CLI's for the same seed, a configuration given as a dict runs and returns what
its files say, a state reads the same through the engine and through the pure-Python reader."""
import os
import subprocess
import tempfile
import unittest

import numpy as np

import dustagg

BINARY = os.environ["DUSTAGG_BINARY"]
# The build says whether it made the extension (a sanitizer build does not: the interpreter
# would need the sanitizer runtime preloaded); where it did, these tests must run.
NATIVE_BUILT = os.environ.get("DUSTAGG_NATIVE_BUILT", "ON") == "ON"


@unittest.skipUnless(NATIVE_BUILT, "this build has no dustagg_native (DUSTAGG_PYTHON_MODULE=OFF)")
class Native(unittest.TestCase):
    def test_generate_equals_the_cli(self):
        agg = dustagg.generate("bcca", 64, seed=7)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "a.xyz")
            subprocess.run([BINARY, "generate", "bcca", "-n", "64", "--seed", "7", "-o", path], check=True, capture_output=True)
            xyz = dustagg.read_extxyz(path)
        np.testing.assert_array_equal(agg["x"], xyz["x"])
        self.assertEqual(agg["x"].shape, (64, 3))

    def test_a_dict_config_runs_and_returns_its_files(self):
        cfg = {"generate": {"n": 32, "seed": 2}, "compress": {"target_filling_factor": 0.12},
               "stretch": {"stop_phi_fraction": 0.8}, "output": {"thermo_every": 100000}}
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "out")
            run = dustagg.run(cfg, out, log=os.path.join(d, "log.txt"))
            self.assertEqual(run.summary["N"], 32)
            self.assertGreater(run.tensile_strength, 0)
            self.assertEqual(run.tensile_strength, dustagg.read_run(out).tensile_strength)
            exact = dustagg.engine.read_state_exact(os.path.join(out, "final.state"))
            st = dustagg.read_state(os.path.join(out, "final.state"))
            np.testing.assert_array_equal(exact["x"], st.x)
            np.testing.assert_array_equal(exact["contacts"]["i"], st.contacts["i"])
            np.testing.assert_array_equal(exact["contacts"]["n1"], st.contacts["n1"])
            with open(os.path.join(d, "log.txt")) as f:
                self.assertIn("stretch: tensile strength", f.read())
            # The folder's rules hold here too: a finished run is not overwritten.
            with self.assertRaises(ValueError):
                dustagg.run(cfg, out)
            self.assertIn('protocol = "converged"', dustagg.resolve_config(cfg))

    def test_a_mix_reads_the_same_through_both_readers_and_ase(self):
        # Ice with a quarter of its monomers silicate of the same radius: the material index
        # per monomer in the state (version 4) and the snapshots, and ASE's species.
        cfg = {"generate": {"n": 32, "seed": 3}, "mix": {"preset": "silicate", "radius": 1e-7, "number_fraction": 0.25},
               "dynamics": {"steps": 50}, "output": {"thermo_every": 100000}}
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "out")
            dustagg.run(cfg, out)
            exact = dustagg.engine.read_state_exact(os.path.join(out, "final.state"))
            st = dustagg.read_state(os.path.join(out, "final.state"))
            np.testing.assert_array_equal(exact["material"], st.material)
            self.assertEqual(int(st.material.sum()), 8)
            xyz = dustagg.read_extxyz(os.path.join(out, "final.xyz"))
            np.testing.assert_array_equal(xyz["material"], st.material)
            self.assertEqual(sorted(set(xyz["species"])), ["O", "Si"])
            self.assertEqual([s == "Si" for s in xyz["species"]], [bool(k) for k in st.material])
            try:
                from ase.io import read
            except ImportError:
                return
            atoms = read(os.path.join(out, "final.xyz"))
            self.assertEqual(atoms.get_chemical_symbols(), list(xyz["species"]))

    def test_pair_constants_equal_the_laws(self):
        c = dustagg.pair_constants("ice")
        self.assertAlmostEqual(c["F_c"] / dustagg.laws.ICE.pull_off_force_N, 1.0, places=13)
        self.assertAlmostEqual(dustagg.pair_constants("ice", surface_energy=0.2)["F_c"] / c["F_c"], 2.0, places=13)
        with self.assertRaises(ValueError):
            dustagg.pair_constants("ice", radius=-1.0)

    def test_the_laws_contact_constants_equal_the_engines(self):
        # laws.py's closed forms for a0, delta_c, E_break and E_roll (the dimensionless numbers
        # the universality study tabulates) against the engine's, both materials and a variant.
        cases = [("ice", dustagg.laws.ICE, {}), ("silicate", dustagg.laws.SILICATE, {}),
                 ("silicate", dustagg.laws.SILICATE.with_(youngs_modulus_Pa=7e9, poisson_ratio=0.25),
                  {"youngs_modulus": 7e9, "poisson_ratio": 0.25})]
        for name, mat, overrides in cases:
            c = dustagg.pair_constants(name, **overrides)
            for key, value in (("a0", mat.contact_radius_m), ("delta_c", mat.critical_separation_m),
                               ("E_break", mat.breaking_energy_J), ("E_roll", mat.rolling_energy_J())):
                self.assertAlmostEqual(value / c[key], 1.0, places=4, msg=f"{name} {overrides} {key}")


if __name__ == "__main__":
    unittest.main()
