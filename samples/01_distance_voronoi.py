"""Sample 01: design a metric in NumPy, compute its distance map and Riemannian Voronoi cells.

The metric turns around the centre: travel along circles (e1 = tangent) is 4x cheaper than
across them, so the cells stretch along the circles. Writes 01_distance_voronoi.png.
Run: PYTHONPATH=<build>/tools/python /usr/bin/python3 samples/01_distance_voronoi.py
"""
import numpy as np
import riemesh

n = 256
y, x = np.mgrid[-1:1:n * 1j, -1:1:n * 1j]          # node (row i, col j) at (x, y)
a = np.arctan2(y, x) + np.pi / 2                    # cheap direction e1: the tangent
l1, l2 = 1.0, 16.0                                  # eigenvalues: anisotropy ratio sqrt(l2/l1) = 4
c, s = np.cos(a), np.sin(a)
tensors = np.stack([l1 * c * c + l2 * s * s, (l1 - l2) * c * s, l1 * s * s + l2 * c * c], axis=-1)
metric = riemesh.Metric(tensors, origin=(-1, -1), spacing=2 / (n - 1))

k = np.arange(10)
r = np.where(k < 5, 0.35, 0.75)
ang = 2 * np.pi * k / 5 + np.where(k < 5, 0, 0.6)
sites = np.stack([r * np.cos(ang), r * np.sin(ang)], axis=1)   # (10, 2) physical

fm = riemesh.FastMarcher(metric)
for p in sites:
    fm.insert(p)                                    # local updates, one site at a time
vor = fm.voronoi()
print(f"{len(vor.sites)} cells, {len(vor.edges)} Delaunay edges, {len(vor.triples)} triple points")
paths = [fm.geodesic_path(p).points for p in [(0.95, 0.9), (-0.9, -0.2)]]

pic = riemesh.render_field(fm.distance, fm.labels, paths=paths, points=sites,
                           origin=metric.origin, spacing=metric.spacing)
riemesh.write_image("01_distance_voronoi.png", pic)
print("wrote 01_distance_voronoi.png")
