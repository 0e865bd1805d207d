#!/usr/bin/env python3
"""bench/mpi_scaling_model.py (docs/performance.md, "Strong scaling to 64
ranks: a model") against hand values: the ghost band of the hard anchor,
the regions' 3-diameter rule and the model's sums."""
import importlib.util
import math
import os
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
spec = importlib.util.spec_from_file_location("model", os.path.join(ROOT, "bench", "mpi_scaling_model.py"))
model = importlib.util.module_from_spec(spec)
spec.loader.exec_module(model)


class Args:
    # the script's defaults for the hard anchor itself (N = 15 465)
    particles = 15465
    ref_particles = 15465
    ref_outer_radius = 0.075
    ref_height = 0.0225
    diameter = 3e-3
    ghost_band = 3.568e-3
    ns_per_particle_step = 50.0
    ghost_cost = 1.0
    bytes_per_ghost = 72.0
    steps_per_rebuild = 280.0
    sort_every = 20.0
    sort_ns_per_key = 100.0
    collect_every = 800.0
    gather_bytes_per_particle = 700.0
    collect_ns_per_particle = 2000.0
    latency = 2e-6
    bandwidth = 10e9


class Model(unittest.TestCase):
    def test_sector_ghosts_are_two_bands_of_the_faces(self):
        a = Args()
        R, H, n = model.geometry(a)
        self.assertAlmostEqual(R, 0.075)
        # two faces of R_o x H, each with a band delta deep: 2 delta R H n = 2 delta R N / (pi R^2)
        want = 2 * a.ghost_band * a.particles / (math.pi * R)
        for K in (2, 4, 8):
            self.assertAlmostEqual(model.grid_ghosts(a, R, H, n, K, 1), want, places=6)
        # the anchor measured 472-485 per rank on 2-8 sectors (docs/performance.md)
        self.assertTrue(460 < want < 490, want)

    def test_regions_thinner_than_three_diameters_are_refused(self):
        a = Args()
        R, H, n = model.geometry(a)
        # sectors at the mean radius 2R/3 = 50 mm: 2 pi 50 / K >= 9 mm up to K = 34
        self.assertIsNotNone(model.grid_ghosts(a, R, H, n, 34, 1))
        self.assertIsNone(model.grid_ghosts(a, R, H, n, 35, 1))
        # rings of equal count: the outermost of 8 is R (1 - sqrt(7/8)) = 4.8 mm thick < 9 mm
        self.assertIsNone(model.grid_ghosts(a, R, H, n, 1, 8))

    def test_step_time_adds_its_parts(self):
        a = Args()
        R, H, n = model.geometry(a)
        one = model.step_time(a, 1, None, True)
        self.assertAlmostEqual(one["compute"], 50e-9 * 15465)
        self.assertEqual(sum(one.values()), one["compute"])
        g = (2, 1, model.grid_ghosts(a, R, H, n, 2, 1))
        dec, today = model.step_time(a, 2, g, False), model.step_time(a, 2, g, True)
        self.assertAlmostEqual(dec["compute"], 50e-9 * (15465 / 2 + g[2]))
        self.assertEqual(dec["gather"], 0.0)
        # today adds the gathers to rank 0: the other ranks' bytes into its link plus
        # its assembly, once per collect_every steps
        self.assertAlmostEqual(today["gather"], (15465 * 700 * 0.5 / 10e9 + 15465 * 2000e-9) / 800)


if __name__ == "__main__":
    unittest.main()
