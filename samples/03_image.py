"""Sample 03: triangulate an image (samples/camera.png, or argv[1]) with an anisotropic Hessian
metric and a vertex budget; compare with an isotropic (gradient) metric at the same budget.
Writes 03_image.png (rendering of the anisotropic mesh) and 03_image.svg (its triangles).
Run: PYTHONPATH=<build>/tools/python /usr/bin/python3 samples/03_image.py
"""
import os
import sys

import riemesh

here = os.path.dirname(os.path.abspath(__file__))
image = riemesh.read_image(sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "camera.png"))
print(f"image {image.shape}, {image.dtype}")

for kind in ("gradient", "hessian"):
    r = riemesh.approximate_image(image, vertices=2000, metric=kind)
    print(f"{kind:9s}: {len(r['vertices'])} vertices, {len(r['triangles'])} triangles, "
          f"PSNR {r['psnr']:.2f} dB, SSIM {r['ssim']:.3f} ({r['seconds']:.2f} s)")

riemesh.write_image("03_image.png", r["rendering"])
riemesh.write_svg("03_image.svg", r["vertices"], r["triangles"], y_up=False)
print("wrote 03_image.png, 03_image.svg")
