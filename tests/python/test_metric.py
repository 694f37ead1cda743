"""Tests of riemesh.metric_*: metric design on meshes (Hessian, Lp metric, intersection,
gradation, implied metric, interpolation, files)."""
import os
import tempfile
import unittest

import numpy as np
import riemesh


def square_mesh(n, jitter=0.0, seed=1):
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    v = np.stack([x.ravel(), y.ravel()], axis=1)
    inside = (v > 0).all(axis=1) & (v < 1).all(axis=1)
    v[inside] += rng.uniform(-jitter, jitter, (inside.sum(), 2)) / n
    tris = []
    for i in range(n):
        for j in range(n):
            a = i * (n + 1) + j
            tris += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    return v, np.array(tris, dtype=np.int32)


class MetricDesignTest(unittest.TestCase):
    def test_hessian_of_a_quadratic_is_exact(self):
        v, t = square_mesh(6, 0.3)
        u = 1 + v[:, 0] - 2 * v[:, 1] + 1.5 * v[:, 0] ** 2 + 0.5 * v[:, 0] * v[:, 1] - v[:, 1] ** 2
        g, h = riemesh.metric_hessian(v, t, u)
        np.testing.assert_allclose(h, np.tile([3.0, 0.5, -2.0], (len(v), 1)), atol=1e-8)
        np.testing.assert_allclose(g[:, 0], 1 + 3 * v[:, 0] + 0.5 * v[:, 1], atol=1e-8)

    def test_lp_metric_hits_the_complexity_and_gradation_bounds_it(self):
        v, t = square_mesh(12, 0.3)
        u = np.tanh(10 * (v[:, 0] ** 2 + v[:, 1] ** 2 - 0.25))
        m = riemesh.metric_lp(v, t, u, vertices_target=800, p=2)
        self.assertAlmostEqual(riemesh.metric_complexity(v, t, m), 800 * np.sqrt(3) / 2, places=2)
        graded, info = riemesh.metric_gradation(v, t, m, beta=1.2)
        self.assertTrue(info["converged"])
        again, info2 = riemesh.metric_gradation(v, t, graded, beta=1.2)
        self.assertEqual(info2["changed"], 0)
        np.testing.assert_array_equal(again, graded)
        # Graded is finer: m11 and m22 (quadratic forms on the axes) do not decrease.
        self.assertTrue((graded[:, 0] >= m[:, 0] * (1 - 1e-9)).all())

    def test_intersection_implied_and_interpolation(self):
        a = np.array([[4.0, 0, 1], [2.0, 0.5, 3]])
        b = np.array([[1.0, 0, 9], [2.0, 0.5, 3]])
        np.testing.assert_allclose(riemesh.metric_intersect(a, b), [[4, 0, 9], [2, 0.5, 3]], atol=1e-12)
        np.testing.assert_allclose(riemesh.metric_intersect(a, b), riemesh.metric_intersect(b, a), atol=1e-12)
        v, t = square_mesh(4)
        implied = riemesh.metric_implied(v, t)
        e = v[t[0, 1]] - v[t[0, 0]]
        self.assertAlmostEqual(e @ np.array([[implied[0, 0], implied[0, 1]], [implied[0, 1], implied[0, 2]]]) @ e, 1)
        iso = np.tile([1.0, 0, 1.0], (len(v), 1))
        iso[1] = [1 / 16, 0, 1 / 16]  # size 4 at vertex 1 = (0.25, 0); size 1 at vertex 0
        mid = riemesh.metric_at(v, t, iso, [[0.125, 0.0]])
        np.testing.assert_allclose(mid, [[0.25, 0, 0.25]], atol=1e-12)  # size 2: geometric mean

    def test_files_round_trip_and_errors(self):
        v, t = square_mesh(3)
        m = np.tile([5.0, 1.0, 2.0], (len(v), 1))
        with tempfile.TemporaryDirectory() as d:
            for name in ("m.msh", "m.node"):
                riemesh.write_mesh_metric(os.path.join(d, name), v, t, m)
                v2, t2, m2 = riemesh.read_mesh_metric(os.path.join(d, name))
                np.testing.assert_array_equal(m2, m)
                np.testing.assert_array_equal(t2, t)
            riemesh.write_mesh_metric(os.path.join(d, "m.sol"), v, t, m)
            _, _, m3 = riemesh.read_mesh_metric(os.path.join(d, "m.sol"), os.path.join(d, "m.msh"))
            np.testing.assert_array_equal(m3, m)
            with open(os.path.join(d, "bad.sol"), "w") as f:
                f.write("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n16\n1 3\n1 2 1\n")
            with self.assertRaisesRegex(ValueError, "bad.sol:6: the tensor \\(1, 2, 1\\) at vertex 1"):
                riemesh.read_mesh_metric(os.path.join(d, "bad.sol"), os.path.join(d, "m.msh"))
        with self.assertRaisesRegex(ValueError, "3 tensors for 16 vertices"):
            riemesh.metric_gradation(v, t, m[:3])


if __name__ == "__main__":
    unittest.main()
