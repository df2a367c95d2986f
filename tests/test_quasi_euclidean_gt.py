# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Quasi-Euclidean rectification inside and just outside its model, on the
dense ground truth of ../shared/data/gt-warped: the rectified Middlebury
correspondences (G^-1 of each gt match, equal rows) are seen again by two
cameras rotated about their centres, x0 = K R0 K^-1 r0, x1 = K1 R1 K^-1 r1,
K = [f 0 cx; 0 f cy] at the image centre: one focal (K1 = K, the seed's
model) and a zoom between the shots (K1 = 1.1 K).  300 of the matches with
0.3 px of noise are the inliers, F is the true one; the dense vertical error
is measured over all of them.  And the real nearly rectified rig of
chess-raw, where an unconstrained focal ran away to 17,000 px."""
import json
import math
import os
import random

from testlib import fit_pair, kv, run, shared, tmpdir, write_png


def mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def inv(M):
    a, b, c = M[0]
    d, e, f = M[1]
    g, h, i = M[2]
    A, B, C = e * i - f * h, -(d * i - f * g), d * h - e * g
    det = a * A + b * B + c * C
    adj = [[A, -(b * i - c * h), b * f - c * e], [B, a * i - c * g, -(a * f - c * d)],
           [C, -(a * h - b * g), a * e - b * d]]
    return [[adj[r][s] / det for s in range(3)] for r in range(3)]


def tr(M):
    return [list(r) for r in zip(*M)]


def ap(H, x, y):
    z = H[2][0] * x + H[2][1] * y + H[2][2]
    return ((H[0][0] * x + H[0][1] * y + H[0][2]) / z, (H[1][0] * x + H[1][1] * y + H[1][2]) / z)


def rot(a, b, c):
    """Rz(c) Ry(b) Rx(a), radians."""
    ca, sa, cb, sb, cc, sc = (math.cos(a), math.sin(a), math.cos(b), math.sin(b),
                              math.cos(c), math.sin(c))
    Rx = [[1, 0, 0], [0, ca, -sa], [0, sa, ca]]
    Ry = [[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]]
    Rz = [[cc, -sc, 0], [sc, cc, 0], [0, 0, 1]]
    return mul(Rz, mul(Ry, Rx))


def make_pair(pair, zoom, d):
    """(im0, im1, F.txt, inliers.txt, dense matches) of a synthetic rotated pair."""
    pdir = shared("gt-warped", pair)
    t = json.load(open(os.path.join(pdir, "truth.json")))
    w, h = t["w"], t["h"]
    G0i, G1i = inv(t["G0"]), inv(t["G1"])
    f = float(w + h)
    K = [[f, 0, (w - 1) / 2.0], [0, f, (h - 1) / 2.0], [0, 0, 1]]
    K1 = [[zoom * f, 0, (w - 1) / 2.0], [0, zoom * f, (h - 1) / 2.0], [0, 0, 1]]
    A0 = mul(K, mul(rot(0.03, 0.06, 0.02), inv(K)))
    A1 = mul(K1, mul(rot(-0.02, -0.05, -0.03), inv(K)))
    dense = []
    for line in open(os.path.join(pdir, "gt_matches.txt")):
        x0, y0, x1, y1 = map(float, line.split())
        r0, r1 = ap(G0i, x0, y0), ap(G1i, x1, y1)
        r1 = (r1[0], r0[1])       # rectified: exactly the same row
        u0, u1 = ap(A0, *r0), ap(A1, *r1)
        if all(0 <= u[0] <= w - 1 and 0 <= u[1] <= h - 1 for u in (u0, u1)):
            dense.append(u0 + u1)
    # the true F: x1^T F x0 = 0 with F = A1^-T [i]x A0^-1
    X = [[0, 0, 0], [0, 0, -1], [0, 1, 0]]
    F = mul(tr(inv(A1)), mul(X, inv(A0)))
    rng = random.Random(5)
    inl = [tuple(v + rng.gauss(0, 0.3) for v in m) for m in rng.sample(dense, 300)]
    paths = [os.path.join(d, n) for n in ("im0.png", "im1.png", "F.txt", "inl.txt")]
    for p in paths[:2]:
        write_png(p, w, h, [0] * (w * h))
    with open(paths[2], "w") as fh:
        fh.write("\n".join(" ".join("%.17g" % v for v in r) for r in F) + "\n")
    with open(paths[3], "w") as fh:
        fh.write("\n".join("%.6f %.6f %.6f %.6f" % m for m in inl) + "\n")
    return paths, dense


def dense_vertical(H0, H1, dense):
    s = 0
    for x0, y0, x1, y1 in dense:
        s += (ap(H0, x0, y0)[1] - ap(H1, x1, y1)[1]) ** 2
    return math.sqrt(s / len(dense))


def read3(p):
    return [[float(v) for v in l.split()] for l in open(p) if l.strip()]


def rectify(paths, d):
    H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
    p = run("rectify_quasi_euclidean", *paths, H0, H1, check=0)
    return kv(p.stdout), read3(H0), read3(H1)


def test_one_focal_and_zoom_pairs():
    for pair in ("cones_dev", "moto_dev"):
        for zoom, limit, model in ((1.0, 0.2, "one_focal"), (1.1, 0.3, "two_focals")):
            d = tmpdir()
            paths, dense = make_pair(pair, zoom, d)
            k, H0, H1 = rectify(paths, d)
            dv = dense_vertical(H0, H1, dense)
            assert dv <= limit, (pair, zoom, dv, k)
            assert k["model"] == model, (pair, zoom, k)
            assert k["solver_stop"] == "converged", k
            assert "warning" not in k, k
            f = [float(v) for v in k["focals_px"].split()]
            if zoom != 1.0:   # the ratio of the focals is recovered
                assert abs(f[1] / f[0] - zoom) < 0.02, (pair, f)


def test_chess_raw_stays_euclidean():
    """A real rig, nearly rectified (epipoles at 9,000 and -29,000 px), raw
    lens distortion: the focal is bounded, the images are not squashed, the
    canvas stays near the input's size, the row error near Loop-Zhang's."""
    d = tmpdir()
    # SIFT's keypoints: with the sub-pixel matches ORSA's threshold (0.33 px)
    # fits a pinhole F to the centre of this distorted rig, and the focals
    # follow it (squash 1.14, warned): the rig needs a distortion model
    ims, m, F, inl = fit_pair(d, shared("chess-raw", "left06.jpg"),
                              shared("chess-raw", "right06.jpg"), subpixel="none")
    out = {}
    for meth in ("quasi_euclidean", "loop_zhang"):
        H0, H1 = os.path.join(d, meth + "0.txt"), os.path.join(d, meth + "1.txt")
        k = kv(run("rectify_" + meth, ims[0], ims[1], F, inl, H0, H1, check=0).stdout)
        km = kv(run("rectify_metrics", ims[0], ims[1], H0, H1, inl, check=0).stdout)
        out[meth] = (k, km)
    k, km = out["quasi_euclidean"]
    assert k["solver_stop"] == "converged", k
    focal = float(k["focal_px"])
    assert 1120 / 3 <= focal <= 3 * 1120, focal          # the seed's bounds
    # the pinhole F of this distorted rig moves with the inlier set (the
    # epipoles from 9,500 to -8,600 px between ORSA's local optima of nearly
    # equal NFA), and the focals with it: a squash above 3% must be warned
    for r in km["midline_length_ratio"].split():
        assert abs(float(r) - 1) < 0.03 or "squashed" in k.get("warning", ""), (km, k)
        assert abs(float(r) - 1) < 0.2, km
    W, H = map(int, k["output_size"].split())
    assert W * H <= 1.5 * 640 * 480, k["output_size"]
    lz = float(out["loop_zhang"][1]["rect_error_rms_px"])
    assert float(km["rect_error_rms_px"]) <= lz + 0.25, (km, lz)
