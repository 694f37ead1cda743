"""Tests of riemesh's fast-marching bindings: exact distances on a constant metric, labels,
zero-copy outputs, local updates, geodesic paths, Voronoi extraction."""
import unittest

import numpy as np
import riemesh


def grid(n, lo=-1.0, hi=1.0):
    return dict(origin=(lo, lo), spacing=(hi - lo) / (n - 1))


class DistanceTest(unittest.TestCase):
    def test_exact_on_constant_anisotropic_metric(self):
        n = 129
        t = np.array([3.0, 1.2, 2.0])  # SPD: det = 4.56
        m = riemesh.Metric.constant(n, n, t, **grid(n))
        d, lab = riemesh.distance(m, [0.0, 0.0])
        self.assertEqual(d.shape, (n, n))
        self.assertEqual(d.dtype, np.float64)
        self.assertEqual(lab.dtype, np.int32)
        p = m.positions()
        M = np.array([[t[0], t[1]], [t[1], t[2]]])
        exact = np.sqrt(np.einsum("...i,ij,...j->...", p, M, p))
        inner = (np.abs(p[..., 0]) <= 0.75) & (np.abs(p[..., 1]) <= 0.75) & (exact > 0.1)
        rel = np.abs(d[inner] - exact[inner]) / exact[inner]
        self.assertLess(rel.mean(), 0.02, "mean relative error %.4f" % rel.mean())
        self.assertTrue((lab == 0).all())

    def test_labels_two_sources(self):
        n = 101
        m = riemesh.Metric.constant(n, n, (1.0, 0.0, 1.0), **grid(n))
        s = np.array([[-0.5, 0.1], [0.5, -0.2]])
        d, lab = riemesh.distance(m, s, labels=[7, 3])
        p = m.positions()
        d0 = np.linalg.norm(p - s[0], axis=-1)
        d1 = np.linalg.norm(p - s[1], axis=-1)
        away = np.abs(d0 - d1) > 0.05  # away from the bisector
        expect = np.where(d0 < d1, 7, 3)
        np.testing.assert_array_equal(lab[away], expect[away])
        np.testing.assert_allclose(d[away], np.minimum(d0, d1)[away], rtol=0.05, atol=0.01)

    def test_mask_and_outputs_own_their_buffers(self):
        n = 40
        m = riemesh.Metric(np.ones((n, n)), scalar="cost")
        mask = np.ones((n, n), bool)
        mask[:, 20] = False  # a wall: the right half is unreachable
        d, lab = riemesh.distance(m, [5.0, 5.0], mask=mask)
        self.assertTrue(np.isinf(d[:, 21:]).all())
        self.assertTrue((lab[:, 21:] == -1).all())
        self.assertTrue(d.flags.owndata is False and d.base is not None)  # capsule-owned C++ buffer
        self.assertTrue(d.flags.c_contiguous and d.flags.writeable)
        with self.assertRaisesRegex(ValueError, "outside"):
            riemesh.distance(m, [500.0, 5.0])
        with self.assertRaisesRegex(ValueError, "stencil"):
            riemesh.distance(m, [5.0, 5.0], stencil="four")
        with self.assertRaisesRegex(ValueError, "mask"):
            riemesh.distance(m, [5.0, 5.0], mask=np.ones((3, 3)))

    def test_speed_scales_distance(self):
        n = 65
        slow = riemesh.Metric(np.full((n, n), 0.5), scalar="speed", **grid(n))
        fast = riemesh.Metric(np.full((n, n), 2.0), scalar="speed", **grid(n))
        ds, _ = riemesh.distance(slow, [0, 0])
        df, _ = riemesh.distance(fast, [0, 0])
        np.testing.assert_allclose(ds, 4.0 * df, rtol=1e-9)


class MarcherTest(unittest.TestCase):
    def test_local_update_matches_one_shot(self):
        n = 81
        m = riemesh.Metric.from_sizes(n, n, 1.0, 0.25, 0.4, **grid(n))
        fm = riemesh.FastMarcher(m)
        fm.add_source((-0.5, -0.5))
        self.assertEqual(fm.run(), "exhausted")
        touched = fm.insert((0.6, 0.4))
        self.assertGreater(touched, 0)
        self.assertLess(touched, n * n)
        d, lab = riemesh.distance(m, [[-0.5, -0.5], [0.6, 0.4]])
        np.testing.assert_allclose(fm.distance, d, rtol=1e-6, atol=1e-9)
        self.assertGreater((fm.labels == lab).mean(), 0.995)
        self.assertFalse(fm.distance.flags.writeable)
        np.testing.assert_allclose(fm.sources, [[-0.5, -0.5], [0.6, 0.4]])

    def test_marcher_keeps_metric_alive(self):
        fm = riemesh.FastMarcher(riemesh.Metric.constant(30, 30))
        fm.add_source((10.0, 10.0))
        fm.run()
        self.assertAlmostEqual(float(fm.distance[10, 20]), 10.0, delta=0.05)

    def test_geodesic_path_straight_on_constant_metric(self):
        n = 101
        m = riemesh.Metric.constant(n, n, (2.0, 0.5, 1.0), **grid(n))
        src = np.array([[0.0, 0.0]])
        d, lab = riemesh.distance(m, src)
        path = riemesh.geodesic_path(m, d, lab, src, (0.7, -0.6))
        self.assertEqual(path.stop, "reached_source")
        np.testing.assert_allclose(path.points[0], (0.7, -0.6))
        np.testing.assert_allclose(path.points[-1], (0.0, 0.0), atol=1e-12)
        v = np.array([0.7, -0.6])
        exact = np.sqrt(v @ np.array([[2.0, 0.5], [0.5, 1.0]]) @ v)
        self.assertLess(abs(path.length - exact) / exact, 0.02)


class VoronoiTest(unittest.TestCase):
    def test_three_sites_one_triple_point(self):
        n = 121
        m = riemesh.Metric.constant(n, n, **grid(n))
        s = np.array([[-0.5, -0.4], [0.5, -0.4], [0.0, 0.5]])
        d, lab = riemesh.distance(m, s)
        v = riemesh.voronoi(m, d, lab, s)
        np.testing.assert_array_equal(v.edges, [[0, 1], [0, 2], [1, 2]])
        self.assertEqual(v.triples.shape, (1, 3))
        self.assertEqual(sorted(v.triples[0]), [0, 1, 2])
        # circumcentre of the three sites: x = 0, |c - s0| = |c - s2|
        c = v.triple_points[0]
        r = np.linalg.norm(s - c, axis=1)
        self.assertLess(r.max() - r.min(), 0.03)
        self.assertAlmostEqual(v.triple_distance[0], r.mean(), delta=0.03)
        # double point of (0, 1): midpoint of the two sites
        np.testing.assert_allclose(v.double_points[0], (0.0, -0.4), atol=0.02)
        self.assertEqual(v.cell_nodes.sum() + v.outer_nodes, n * n)


if __name__ == "__main__":
    unittest.main()
