"""Sample 02: mesh a .poly domain (samples/key.poly, or argv[1]) with the domain mesher (anisotropic
Delaunay refinement + geodesic Lloyd), once isotropic and once with a designed anisotropic metric.
Writes 02_mesh_poly.svg (isotropic) and 02_mesh_poly_aniso.svg.
Run: PYTHONPATH=<build>/tools/python /usr/bin/python3 samples/02_mesh_poly.py
"""
import os
import sys

import numpy as np
import riemesh

here = os.path.dirname(os.path.abspath(__file__))
domain = riemesh.read_poly(sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "key.poly"))

mesh = riemesh.mesh_domain(domain, min_angle_deg=28.0, target_edge=0.8, lloyd_iterations=3)
v, t = mesh
q = riemesh.quality(v, t)["summary"]
print(f"isotropic: {len(v)} vertices, {len(t)} triangles, stop: {mesh.info['stop']}, "
      f"min angle {q['min_angle_deg']['min']:.1f} deg, mean q {q['q']['mean']:.3f}")
riemesh.write_svg("02_mesh_poly.svg", v, t)

# A designed metric over the bounding box: edges 3x longer along x than along y.
x0, y0, x1, y1 = domain.bounds
n = 129
spacing = max(x1 - x0, y1 - y0) / (n - 1)
metric = riemesh.Metric.from_sizes(n, n, 0.9, 0.3, 0.0, origin=(x0, y0), spacing=spacing)
mesh = riemesh.mesh_domain(domain, metric, min_angle_deg=25.0, target_edge=1.0)
v, t = mesh
q = riemesh.quality(v, t, metric)["summary"]
print(f"anisotropic: {len(v)} vertices, {len(t)} triangles, stop: {mesh.info['stop']}, "
      f"min angle in the metric {q['min_angle_deg']['min']:.1f} deg, mean q {q['q']['mean']:.3f}")
riemesh.write_svg("02_mesh_poly_aniso.svg", v, t)
print("wrote 02_mesh_poly.svg, 02_mesh_poly_aniso.svg")
