"""Sample 04: metric-based adaptation loop on u = tanh(50 (x^2 + y^2 - 0.25)) on the unit square.
For each target N: sample u at the vertices, riemesh.adapt (Lp-optimal metric for p = 2, graded
with beta = 1.5, unit mesh of it), repeat 3 times; then measure the L2 error of the linear interpolant against a uniform
mesh with as many vertices. Writes 04_adapt_mesh.svg (the mesh at the largest N),
04_adapt_error.svg (L2 error against N, log-log) and prints the table and the fitted slope.
Run: PYTHONPATH=<build>/tools/python /usr/bin/python3 samples/04_adapt.py [--full]
(--full: N = 1000 ... 16000; the default, N = 1000 and 2000, stays quick).
"""
import sys

import numpy as np
import riemesh


def u(p):
    return np.tanh(50 * (p[:, 0] ** 2 + p[:, 1] ** 2 - 0.25))


def uniform_mesh(n):
    """(n + 1)^2 vertices on the unit square, two triangles per cell."""
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    v = np.stack([x.ravel(), y.ravel()], axis=1)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    a = (i * (n + 1) + j).ravel()
    t = np.concatenate([np.stack([a, a + 1, a + n + 2], 1), np.stack([a, a + n + 2, a + n + 1], 1)])
    return v, t.astype(np.int32)


def l2_error(v, t, f, k=6):
    """L2 norm of f - (linear interpolant of f), by the centroid rule on k^2 sub-triangles."""
    pts = []
    for i in range(k):
        for j in range(k - i):
            pts.append(((i + 1 / 3) / k, (j + 1 / 3) / k))  # upward sub-triangles
            if i + j < k - 1:
                pts.append(((i + 2 / 3) / k, (j + 2 / 3) / k))  # downward ones
    b = np.array([(1 - s - r, s, r) for s, r in pts])  # (Q, 3) barycentric weights
    a, bb, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    area = 0.5 * np.abs((bb[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (bb[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    x = np.einsum("qk,tkd->tqd", b, np.stack([a, bb, c], axis=1))  # (T, Q, 2)
    exact = f(x.reshape(-1, 2)).reshape(len(t), len(b))
    interp = np.einsum("qk,tk->tq", b, f(v)[t])
    return np.sqrt(np.sum(area[:, None] / len(b) * (exact - interp) ** 2))


def adapt_to(n, iterations=3, start=24):
    v, t = uniform_mesh(start)
    info = {}
    for _ in range(iterations):
        v, t, info = riemesh.adapt(v, t, u(v), vertices_target=n, p=2.0, gradation=1.5)
    return v, t, info


def log_log_svg(path, series, width=480, height=360):
    """A minimal log-log plot: series = [(label, colour, xs, ys)]."""
    xs = np.concatenate([s[2] for s in series])
    ys = np.concatenate([s[3] for s in series])
    lx0, lx1 = np.log10(xs.min()) - 0.1, np.log10(xs.max()) + 0.1
    ly0, ly1 = np.log10(ys.min()) - 0.2, np.log10(ys.max()) + 0.2
    px = lambda x: 60 + (np.log10(x) - lx0) / (lx1 - lx0) * (width - 80)
    py = lambda y: height - 40 - (np.log10(y) - ly0) / (ly1 - ly0) * (height - 60)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" '
           'font-size="12"><rect width="100%" height="100%" fill="white"/>',
           f'<line x1="60" y1="{height - 40}" x2="{width - 20}" y2="{height - 40}" stroke="black"/>',
           f'<line x1="60" y1="20" x2="60" y2="{height - 40}" stroke="black"/>',
           f'<text x="{width / 2}" y="{height - 10}">vertices N (log)</text>',
           f'<text x="5" y="15">L2 error (log)</text>']
    for e in range(int(np.floor(ly0)), int(np.ceil(ly1)) + 1):
        if ly0 <= e <= ly1:
            out.append(f'<text x="20" y="{py(10.0 ** e) + 4:.1f}">1e{e}</text>')
    for k, (label, colour, x, y) in enumerate(series):
        pts = " ".join(f"{px(a):.1f},{py(b):.1f}" for a, b in zip(x, y))
        out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="2"/>')
        out += [f'<circle cx="{px(a):.1f}" cy="{py(b):.1f}" r="3" fill="{colour}"/>' for a, b in zip(x, y)]
        out.append(f'<text x="{width - 200}" y="{40 + 16 * k}" fill="{colour}">{label}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out))


def main():
    targets = [1000, 2000, 4000, 8000, 16000] if "--full" in sys.argv else [1000, 2000]
    rows = []
    for n in targets:
        v, t, info = adapt_to(n)
        m = max(2, int(round(np.sqrt(len(v)))) - 1)
        uv, ut = uniform_mesh(m)
        rows.append((n, len(v), l2_error(v, t, u), len(uv), l2_error(uv, ut, u), info))
        print(f"N {n:6d}: adapted {len(v):6d} vertices (predicted {info['predicted_vertices']:.0f}), "
              f"L2 error {rows[-1][2]:.3e}; uniform {len(uv):6d} vertices, L2 error {rows[-1][4]:.3e}; "
              f"unit edges {100 * info['unit_edge_share']:.1f} %, mean q {info['mean_quality']:.3f}")
    nv = np.array([r[1] for r in rows], float)
    err = np.array([r[2] for r in rows])
    slope = np.polyfit(np.log(nv), np.log(err), 1)[0]
    print(f"fitted slope of the adapted L2 error: {slope:.3f} (second order: -1)")
    riemesh.write_svg("04_adapt_mesh.svg", v, t)
    log_log_svg("04_adapt_error.svg", [("adapted (Lp, p = 2)", "#c2410c", nv, err),
                                       ("uniform", "#1d4ed8", np.array([r[3] for r in rows], float),
                                        np.array([r[4] for r in rows]))])


if __name__ == "__main__":
    main()
