# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.truth - how true the ground truth of ../shared/data/gt-warped is
(standard library only; for the benchmarks and the tests).

gt-warped's pairs are rectified Middlebury pairs (Cones 2003, Motorcycle
2014) warped by two known homographies G0, G1; the truth assumes that the
rectified pair is exact, a point at row v of one image at row v of the
other.  It is not: the source pairs are vertically misaligned by 0.05-0.08
px (measured below; SIFT's sub-pixel matches on scikit-image's original
Motorcycle pair see the same: median y1 - y0 = -0.057 px).  Every estimate
of F from the images inherits that misalignment, so the dense rows error
measured against the uncorrected truth has a floor of about 0.07 px.

source_field() measures the misalignment as the affine field
    y1 = y0 + c(u, v),   c = c0 + cx (u / w - 1/2) + cy (v / h - 1/2)
(u, v: the rectified coordinates of image 1's point, w x h the image size)
by Gauss-Newton on the intensity difference of im0 at x0 and im1 at
G1 (u, v + c) over the textured true matches (Lucas-Kanade, bicubic
sampling); corrected() moves the true matches' x1 by it.
"""
import math

from .formats import apply_h, read_png


def grey(path):
    """(w, h, values) of a PNG, RGB averaged."""
    w, h, c, s = read_png(path)
    if c == 1:
        return w, h, list(s)
    return w, h, [(s[i] + s[i + 1] + s[i + 2]) / 3.0 for i in range(0, len(s), 3)]


def _keys(t):
    """Keys' cubic convolution weights (a = -1/2) at the offset t in [0, 1)."""
    def k(x):
        x = abs(x)
        if x < 1:
            return 1.5 * x ** 3 - 2.5 * x ** 2 + 1
        return -0.5 * x ** 3 + 2.5 * x ** 2 - 4 * x + 2 if x < 2 else 0.0
    return (k(1 + t), k(t), k(1 - t), k(2 - t))


def sample(img, x, y):
    """Bicubic value of img = (w, h, values) at (x, y), pixel centres at
    integers; None within 2 px of the border."""
    w, h, v = img
    i, j = int(math.floor(x)), int(math.floor(y))
    if i < 1 or j < 1 or i + 2 >= w or j + 2 >= h:
        return None
    wx, wy = _keys(x - i), _keys(y - j)
    s = 0.0
    for b in range(4):
        row = (j - 1 + b) * w + i - 1
        s += wy[b] * (wx[0] * v[row] + wx[1] * v[row + 1] + wx[2] * v[row + 2] +
                      wx[3] * v[row + 3])
    return s


def _inv3(M):
    a, b, c = M[0]
    d, e, f = M[1]
    g, h, i = M[2]
    A, B, C = e * i - f * h, f * g - d * i, d * h - e * g
    det = a * A + b * B + c * C
    return [[A / det, (c * h - b * i) / det, (b * f - c * e) / det],
            [B / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [C / det, (b * g - a * h) / det, (a * e - b * d) / det]]


def _solve3(A, b):
    Ai = _inv3(A)
    return [sum(Ai[r][k] * b[k] for k in range(3)) for r in range(3)]


def source_field(im0, im1, gt, G1, max_points=3000, iterations=10):
    """(c0, cx, cy) in rectified pixels: the vertical misalignment of the
    source pair under the true matches gt (rows x0 y0 x1 y1) of the PNGs
    im0, im1, G1 mapping rectified pixels to image 1's."""
    L, R = grey(im0), grey(im1)
    w, h = L[0], L[1]
    G1i = _inv3(G1)
    pts = []
    for x0, y0, x1, y1 in gt:
        a, up, dn = sample(L, x0, y0), sample(L, x0, y0 + 1), sample(L, x0, y0 - 1)
        if a is None or up is None or dn is None or abs(up - dn) < 4:
            continue  # no vertical texture: a vertical shift is invisible there
        u, v = apply_h(G1i, x1, y1)
        pts.append((a, u, v, (1.0, u / w - 0.5, v / h - 0.5)))
    pts = pts[::max(1, -(-len(pts) // max_points))]  # evenly, over the whole image
    c = [0.0, 0.0, 0.0]
    for _ in range(iterations):
        rows = []
        for a, u, v, basis in pts:
            dv = sum(ci * bi for ci, bi in zip(c, basis))
            b = sample(R, *apply_h(G1, u, v + dv))
            b2 = sample(R, *apply_h(G1, u, v + dv + 0.05))
            if b is not None and b2 is not None:
                rows.append((b - a, (b2 - b) / 0.05, basis))
        med = sorted(abs(r[0]) for r in rows)[len(rows) // 2]
        N = [[0.0] * 3 for _ in range(3)]
        g = [0.0] * 3
        for r, d, basis in rows:
            if abs(r) > 3 * med + 1:
                continue  # occlusions, specularities: left out
            for p in range(3):
                g[p] -= r * d * basis[p]
                for q in range(3):
                    N[p][q] += d * d * basis[p] * basis[q]
        dc = _solve3(N, g)
        c = [ci + di for ci, di in zip(c, dc)]
        if max(abs(x) for x in dc) < 1e-4:
            break
    return tuple(c)


def corrected(gt, G1, c, w, h):
    """The true matches with x1 moved by the field c = (c0, cx, cy)."""
    G1i = _inv3(G1)
    out = []
    for x0, y0, x1, y1 in gt:
        u, v = apply_h(G1i, x1, y1)
        dv = c[0] + c[1] * (u / w - 0.5) + c[2] * (v / h - 0.5)
        out.append((x0, y0) + tuple(apply_h(G1, u, v + dv)))
    return out
