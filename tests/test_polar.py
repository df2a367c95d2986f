# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Polar rectification: a synthetic forward motion along a textured
corridor (the inside of a box, rendered here from two camera positions,
the epipole inside both images; exact correspondences from the 3-D
geometry), with the true F and with ORSA's; the real corridor of
../shared/data/polarect; the books pair (epipole near); the map files;
refusals."""
import math
import os

from testlib import assert_error, fit_pair, kv, read_matches, run, shared, tmpdir, write_png

W = H = 256
FOCAL = 220.0
BOX = (-2.0, 2.0, -1.5, 1.5, 14.0)   # x range, y range, far wall z


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, 0, s], [0, 1, 0], [-s, 0, c]]


# camera 1: moved forward (and a little sideways), turned by 2 degrees
C1 = (0.15, 0.08, 1.2)
R1 = rot_y(math.radians(2.0))


def noise(u, v):
    """Smooth value noise, two octaves: a texture SIFT can match."""
    def lattice(i, j):
        h = (i * 374761393 + j * 668265263) & 0xffffffff
        h = ((h ^ (h >> 13)) * 1274126177) & 0xffffffff
        return (h & 0xffff) / 65535.0

    def octave(x, y):
        i, j = math.floor(x), math.floor(y)
        fx, fy = x - i, y - j
        fx, fy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)
        a, b = lattice(i, j), lattice(i + 1, j)
        c, d = lattice(i, j + 1), lattice(i + 1, j + 1)
        return (a + (b - a) * fx) + ((c + (d - c) * fx) - (a + (b - a) * fx)) * fy
    return 0.65 * octave(2.5 * u, 2.5 * v) + 0.35 * octave(7 * u + 11, 7 * v + 5)


def hit(o, d):
    """The first point of the box's walls on the ray o + t d (o inside)."""
    x0, x1, y0, y1, zf = BOX
    best, face = None, None
    for axis, val, name in ((0, x0, "left"), (0, x1, "right"), (1, y0, "top"),
                            (1, y1, "bottom"), (2, zf, "far")):
        if abs(d[axis]) < 1e-12:
            continue
        t = (val - o[axis]) / d[axis]
        if t > 1e-9 and (best is None or t < best):
            best, face = t, name
    p = [o[k] + best * d[k] for k in range(3)]
    return p, face


def shade(p, face):
    u, v = {"left": (p[2], p[1]), "right": (p[2], p[1]), "top": (p[0], p[2]),
            "bottom": (p[0], p[2]), "far": (p[0], p[1])}[face]
    base = {"left": 60, "right": 90, "top": 120, "bottom": 40, "far": 150}[face]
    return max(0, min(255, int(base + 150 * noise(u + 3 * len(face), v))))


def project(p, cam):
    """Pixel of the 3-D point p in camera 0 (cam 0) or 1."""
    q = list(p)
    if cam == 1:
        q = [p[k] - C1[k] for k in range(3)]
        q = [sum(R1[j][k] * q[j] for j in range(3)) for k in range(3)]  # R1^T (p - C1)
    if q[2] <= 1e-9:
        return None
    return (FOCAL * q[0] / q[2] + (W - 1) / 2.0, FOCAL * q[1] / q[2] + (H - 1) / 2.0)


def ray(cam, x, y):
    d = [(x - (W - 1) / 2.0) / FOCAL, (y - (H - 1) / 2.0) / FOCAL, 1.0]
    if cam == 0:
        return (0.0, 0.0, 0.0), d
    return C1, [sum(R1[j][k] * d[k] for k in range(3)) for j in range(3)]


_scene = {}


def scene():
    """Both images (PNG paths), the exact correspondences, the true F."""
    if _scene:
        return _scene
    d = tmpdir()
    for cam in (0, 1):
        px = []
        for y in range(H):
            for x in range(W):
                o, dr = ray(cam, x, y)
                px.append(shade(*hit(o, dr)))
        write_png(os.path.join(d, "im%d.png" % cam), W, H, px)
    dense = []
    for y in range(2, H - 2, 6):
        for x in range(2, W - 2, 6):
            p, _ = hit(*ray(0, x, y))
            q = project(p, 1)
            if q and 0 <= q[0] <= W - 1 and 0 <= q[1] <= H - 1:
                dense.append((x, y, q[0], q[1]))
    # F = K^-T [t]x R K^-1 for x1 = K R1^T (X - C1): with X = K^-1 x0 depth-free,
    # x1 ~ K R1^T (K^-1 x0 z - C1): E = R1^T [C1]x (x1^T E x0 = 0 in normalized coords)
    C = C1
    Cx = [[0, -C[2], C[1]], [C[2], 0, -C[0]], [-C[1], C[0], 0]]
    Rt = [[R1[j][i] for j in range(3)] for i in range(3)]
    E = [[sum(Rt[i][k] * Cx[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    Ki = [[1 / FOCAL, 0, -(W - 1) / 2.0 / FOCAL], [0, 1 / FOCAL, -(H - 1) / 2.0 / FOCAL],
          [0, 0, 1]]
    KiT = [[Ki[j][i] for j in range(3)] for i in range(3)]
    F = [[sum(KiT[i][a] * sum(E[a][b] * Ki[b][j] for b in range(3)) for a in range(3))
          for j in range(3)] for i in range(3)]
    Fp = os.path.join(d, "F_true.txt")
    with open(Fp, "w") as f:
        f.write("\n".join(" ".join("%.17g" % v for v in r) for r in F) + "\n")
    Dp = os.path.join(d, "dense.txt")
    with open(Dp, "w") as f:
        f.write("\n".join("%.9f %.9f %.9f %.9f" % m for m in dense) + "\n")
    _scene.update(dir=d, im0=os.path.join(d, "im0.png"), im1=os.path.join(d, "im1.png"),
                  F=Fp, dense=Dp, n=len(dense))
    return _scene


def polar(im0, im1, F, inl, d, *extra):
    o0, o1 = os.path.join(d, "p0.png"), os.path.join(d, "p1.png")
    return kv(run("rectify_polar", *extra, im0, im1, F, inl, o0, o1, check=0).stdout)


def test_true_F_is_exact():
    s = scene()
    # the true F fits the exact correspondences (the rig is as built)
    for x0, y0, x1, y1 in read_matches(s["dense"])[:50]:
        F = [[float(v) for v in l.split()] for l in open(s["F"])]
        l = [F[i][0] * x0 + F[i][1] * y0 + F[i][2] for i in range(3)]
        assert abs(x1 * l[0] + y1 * l[1] + l[2]) / math.hypot(l[0], l[1]) < 1e-6
    k = polar(s["im0"], s["im1"], s["F"], s["dense"], tmpdir())
    e0 = [float(v) for v in k["epipole0"].split()]
    assert 0 <= e0[0] < W and 0 <= e0[1] < H, "the epipole must be inside image 0: %s" % e0
    assert int(k["inliers_located"]) >= 0.98 * s["n"], k
    assert int(k["orientation_conflicts"]) == 0, k
    assert float(k["rect_error_rms_px"]) <= 0.2, k           # dense, output rows
    assert float(k["rect_error_input_rms_px"]) <= 0.2, k
    assert float(k["min_local_scale"]) >= 1 - 1e-9, k
    w, h = (int(v) for v in k["output_size0"].split())
    assert w * h <= 4 * W * H, k


LAMBDA = -0.15  # a barrel lens (er_lens.h's division model), about 8 px at the corners


def lens_undistort(x, y):
    c, r0 = (W - 1) / 2.0, math.hypot(W, H) / 2
    q = 1 + LAMBDA * ((x - c) ** 2 + (y - c) ** 2) / r0 ** 2
    return c + (x - c) / q, c + (y - c) / q


def lens_distort(u, v):
    c, r0 = (W - 1) / 2.0, math.hypot(W, H) / 2
    s = math.hypot(u - c, v - c) / r0
    if s == 0:
        return u, v
    r = 2 * s / (1 + math.sqrt(1 - 4 * LAMBDA * s * s))
    return c + (u - c) * r / s, c + (v - c) * r / s


def test_true_F_through_a_lens():
    """The scene recorded through a lens: each pixel x sees the ray of
    undistort(x).  With the true F (of the undistorted pixels) and --lens,
    the dense correspondences (recorded pixels) fall on the same rows as in
    the pinhole case, exactly; the same F without the lens misses them.
    The epipoles are printed in undistorted pixels (the pinhole ones)."""
    s = scene()
    d = tmpdir()
    for cam in (0, 1):
        px = []
        for y in range(H):
            for x in range(W):
                o, dr = ray(cam, *lens_undistort(x, y))
                px.append(shade(*hit(o, dr)))
        write_png(os.path.join(d, "im%d.png" % cam), W, H, px)
    dense = []
    for x0, y0, x1, y1 in read_matches(s["dense"]):
        a, b = lens_distort(x0, y0), lens_distort(x1, y1)
        if all(-0.5 <= v <= W - 0.5 for v in a + b):
            dense.append(a + b)
    Dp, Lp = os.path.join(d, "dense.txt"), os.path.join(d, "lens.txt")
    with open(Dp, "w") as f:
        f.write("\n".join("%.9f %.9f %.9f %.9f" % m for m in dense) + "\n")
    with open(Lp, "w") as f:
        f.write("division %g %.1f %.1f %.9f\n" % (LAMBDA, (W - 1) / 2.0, (H - 1) / 2.0,
                                                  math.hypot(W, H) / 2) * 2)
    ims = [os.path.join(d, "im%d.png" % k) for k in (0, 1)]
    pin = polar(ims[0], ims[1], s["F"], s["dense"], d)
    k = polar(ims[0], ims[1], s["F"], Dp, d, "--lens", Lp)
    assert int(k["inliers_located"]) >= 0.98 * len(dense), k
    assert int(k["orientation_conflicts"]) == 0, k
    # exact: the true F, exact correspondences (measured: 3e-6 rows)
    assert float(k["rect_error_max_px"]) <= 1e-3, k
    assert float(k["rect_error_input_rms_px"]) <= 1e-3, k
    assert k["epipole0"] == pin["epipole0"] and k["epipole1"] == pin["epipole1"], (k, pin)
    # the lens ignored: the epipole near the centre, the radial displacement
    # mostly along the epipolar lines, yet rows off by up to 2.8 (measured)
    blind = polar(ims[0], ims[1], s["F"], Dp, d)
    assert float(blind["rect_error_max_px"]) > 1, blind


def test_reduced_copies():
    """--source-size0/1: the polar rectification of reduced copies (to_png
    --max-pixels), F and the matches given in the full images' pixels: the
    true F stays exact (F' = S1^T F S0), the epipole and the sizes scale by the
    reduction, the input-pixel error is in the full images' pixels."""
    s = scene()
    d = tmpdir()
    copies = []
    for k in (0, 1):
        copies.append(os.path.join(d, "c%d.png" % k))
        run("to_png", "--max-pixels", W * H // 4, s["im%d" % k], copies[-1], check=0)
    full = polar(s["im0"], s["im1"], s["F"], s["dense"], d)
    k = polar(copies[0], copies[1], s["F"], s["dense"], d, "--source-size0", W, H,
              "--source-size1", W, H)
    assert int(k["inliers_located"]) >= 0.98 * s["n"], k
    assert int(k["orientation_conflicts"]) == 0, k
    assert float(k["rect_error_input_rms_px"]) <= 0.2, k
    # the epipole in the copy's pixels: (e + 1/2) / 2 - 1/2
    e, ec = ([float(v) for v in x["epipole0"].split()] for x in (full, k))
    assert all(abs((e[i] + 0.5) / 2 - 0.5 - ec[i]) < 1e-3 for i in (0, 1)), (e, ec)
    w, h = (int(v) for v in full["output_size0"].split())
    wc, hc = (int(v) for v in k["output_size0"].split())
    assert abs(wc - w / 2) <= 2 and abs(hc - h / 2) <= 0.05 * h, (w, h, wc, hc)
    # without the options the copies do not fit F: refused or far off
    p = run("rectify_polar", copies[0], copies[1], s["F"], s["dense"],
            os.path.join(d, "p0.png"), os.path.join(d, "p1.png"))
    assert p.returncode != 0 or float(kv(p.stdout)["rect_error_input_rms_px"]) > 1, p.stdout
    assert_error(run("rectify_polar", "--source-size0", 10, 10, copies[0], copies[1], s["F"],
                     s["dense"], os.path.join(d, "p0.png"), os.path.join(d, "p1.png")),
                 "rectify_polar", 1, "smaller than")


def test_orsa_F_on_rendered_pair():
    s = scene()
    d = tmpdir()
    m, F, inl = (os.path.join(d, n) for n in ("m.txt", "F.txt", "i.txt"))
    run("sift_match", "--ratio", 0.8, s["im0"], s["im1"], m, check=0)
    p = run("orsa_fundamental", s["im0"], s["im1"], m, F, inl)
    assert p.returncode == 0, p.stderr
    k = polar(s["im0"], s["im1"], F, s["dense"], d)   # dense ground truth as the test set
    assert float(k["rect_error_input_rms_px"]) <= 0.3, k
    assert int(k["inliers_located"]) >= 0.95 * s["n"], k


def test_corridor_and_books_and_maps():
    d = tmpdir()
    ims, m, F, inl = fit_pair(d, shared("polarect", "corridor0.jpg"),
                              shared("polarect", "corridor1.jpg"))
    maps = [os.path.join(d, "map%d.txt" % k) for k in (0, 1)]
    k = polar(ims[0], ims[1], F, inl, d, "--lines", 8)
    k = kv(run("rectify_polar", ims[0], ims[1], F, inl, os.path.join(d, "p0.png"),
               os.path.join(d, "p1.png"), *maps, check=0).stdout)
    w, h = (int(v) for v in k["output_size0"].split())
    assert float(k["min_local_scale"]) >= 1 - 1e-9 and w * h <= 4 * 512 * 512, k
    assert int(k["inliers_located"]) == len(read_matches(inl)), k
    # the inliers' own epipolar error (ORSA's ~1.2 px RMS) is what remains
    assert float(k["rect_error_input_rms_px"]) <= 1.5, k
    # the map: output pixel (i, j) <- e + (r0_i + j) (cos theta_i, sin theta_i)
    lines = [l for l in open(maps[0]) if not l.startswith("#")]
    e = [float(v) for v in lines[0].split()[1:]]
    assert int(lines[1].split()[1]) == h and len(lines) == 3 + h
    th, r0 = (float(v) for v in lines[3 + h // 2].split())
    assert math.hypot(e[0] - float(k["epipole0"].split()[0]), 0) < 1e-3
    x, y = e[0] + (r0 + 10) * math.cos(th), e[1] + (r0 + 10) * math.sin(th)
    assert -0.5 <= x <= 511.5 and -0.5 <= y <= 511.5
    # books: epipole near image 0; every inlier kept, canvases mostly image
    from testlib import DEMO_DATA
    L, R = (os.path.join(DEMO_DATA, "books", n) for n in ("left.png", "right.png"))
    _, m, F, inl = fit_pair(d, L, R)
    k = polar(L, R, F, inl, d)
    assert int(k["inliers_located"]) == len(read_matches(inl)), k
    assert min(float(v) for v in k["valid_fraction"].split()) >= 0.4, k


def test_composite_in_memory():
    """rectify_polar --composite: compose_pair's composite of its outputs, byte
    for byte, made without writing and decoding them again (reduced or not)."""
    from testlib import DEMO_DATA
    d = tmpdir()
    L, R = (os.path.join(DEMO_DATA, "books", n) for n in ("left.png", "right.png"))
    _, m, F, inl = fit_pair(d, L, R)
    o0, o1, c, ref = (os.path.join(d, n) for n in ("o0.png", "o1.png", "c.png", "ref.png"))
    for budget in (0, 150000):
        k = kv(run("rectify_polar", "--lines", 7, "--composite", c, "--composite-max-pixels",
                   budget, L, R, F, inl, o0, o1, check=0).stdout)
        kc = kv(run("compose_pair", "--lines", 7, "--max-pixels", budget, o0, o1, ref,
                    check=0).stdout)
        assert k["composite_size"] == kc["output_size"], (k, kc)
        w, h = (int(v) for v in k["composite_size"].split())
        assert budget == 0 or w * h <= budget, (w, h)
        assert open(c, "rb").read() == open(ref, "rb").read(), budget


def _mat(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def _apply(G, x, y):
    u = [G[i][0] * x + G[i][1] * y + G[i][2] for i in range(3)]
    return u[0] / u[2], u[1] / u[2]


def _inv(M):
    a, b, c = M[0]
    d, e, f = M[1]
    g, h, i = M[2]
    A = [[e * i - f * h, c * h - b * i, b * f - c * e], [f * g - d * i, a * i - c * g, c * d - a * f],
         [d * h - e * g, b * g - a * h, a * e - b * d]]
    det = a * A[0][0] + b * A[1][0] + c * A[2][0]
    return [[v / det for v in r] for r in A]


def test_epipoles_on_opposite_sides():
    for side in (1, -1):
        _opposite_sides(side)


def _opposite_sides(side):
    """A rectified pair seen through two homographies that send its epipole
    (at infinity along x) far to the left of image 0 and far to the right of
    image 1, as ../shared's gt-warped cones: the wedge of image 0 begins at a
    corner, where the first half-line only grazes image 0, and its partner
    misses image 1.  (The row step taken there was one radian: no common
    region was found, on cones and chess-raw too.)"""
    d = tmpdir()
    w, h = 450, 375
    # e0 = G0 (1, 0, 0) at x ~ -3930 side, e1 at x ~ +3274 side (side -1: the
    # other way round, where image 0's radii run along -x), rows moved up
    G0 = [[1, 0, 3], [0, 1, -2], [-side / 3928.0, 0, 1]]
    G1 = [[1, -0.01, 1], [0.02, 1, -20], [side / 3274.0, 0, 1]]
    X = [[0, 0, 0], [0, 0, -1], [0, 1, 0]]                     # [i]_x: rows of the rectified pair
    F = _mat(_mat([list(r) for r in zip(*_inv(G1))], X), _inv(G0))  # G1^-T [i]_x G0^-1
    Fp = os.path.join(d, "F.txt")
    with open(Fp, "w") as f:
        for r in F:
            f.write(" ".join("%.17g" % v for v in r) + "\n")
    G0i = _inv(G0)
    inl = os.path.join(d, "i.txt")
    n = 0
    with open(inl, "w") as f:
        for k in range(400):
            x0, y0 = 20 + (k * 37) % 410, 20 + (k * 53) % 335
            px, py = _apply(G0i, x0, y0)               # the rectified point
            x1, y1 = _apply(G1, px - 15 - (k % 7), py)  # seen on the same row
            if 0 <= x1 <= w - 1 and 0 <= y1 <= h - 1:
                f.write("%.12g %.12g %.12g %.12g\n" % (x0, y0, x1, y1))
                n += 1
    ims = []
    for k in range(2):
        ims.append(os.path.join(d, "im%d.png" % k))
        write_png(ims[-1], w, h, [(x * 7 + y * 3) % 256 for y in range(h) for x in range(w)])
    maps = [os.path.join(d, "map%d.txt" % j) for j in (0, 1)]
    k = kv(run("rectify_polar", ims[0], ims[1], Fp, inl, os.path.join(d, "p0.png"),
               os.path.join(d, "p1.png"), *maps, check=0).stdout)
    e0, e1 = ([float(v) for v in k[n].split()] for n in ("epipole0", "epipole1"))
    assert side * e0[0] < -3000 and side * e1[0] > 3000, (e0, e1)
    assert int(k["inliers_located"]) == n and n > 300, (k, n)
    assert float(k["rect_error_rms_px"]) < 0.05, k
    assert min(float(v) for v in k["valid_fraction"].split()) > 0.8, k
    # presented as the input: in both outputs column 0 is on the left of the
    # image and row 0 at its top (not mirrored, not upside down), so the
    # disparities (column of image 1 minus image 0) spread over a fraction of
    # the width (the two radial scales differ; image 1's columns running the
    # other way would spread them over about twice the width)
    for j, mp in enumerate(maps):
        lines = [l.split() for l in open(mp) if not l.startswith("#")]
        ex, ey = float(lines[0][1]), float(lines[0][2])
        cols = int(lines[2][1])
        rows = [(float(a), float(b)) for a, b in lines[3:]]
        pt = lambda r, c: (ex + (rows[r][1] + c) * math.cos(rows[r][0]),  # noqa: E731
                           ey + (rows[r][1] + c) * math.sin(rows[r][0]))
        mid = len(rows) // 2
        (xa, _), (xb, _) = pt(mid, 0), pt(mid, cols - 1)           # along the middle row
        (_, ya), (_, yb) = pt(0, cols // 2), pt(len(rows) - 1, cols // 2)  # down a column
        assert xa < xb - 200 and ya < yb - 200, (side, j, (xa, xb), (ya, yb))
    dmin, dmax = float(k["disparity_min"]), float(k["disparity_max"])
    assert dmax - dmin < 0.3 * w, (dmin, dmax)


def test_refusals():
    d = tmpdir()
    im = os.path.join(d, "a.png")
    write_png(im, 40, 30, [100] * 1200)
    inl = os.path.join(d, "i.txt")
    open(inl, "w").write("")
    F = os.path.join(d, "F.txt")
    open(F, "w").write("0 0 0\n0 0 -1\n0 1 0\n")   # rectified already: epipoles at infinity
    p = run("rectify_polar", im, im, F, inl, os.path.join(d, "o0.png"),
            os.path.join(d, "o1.png"))
    assert_error(p, "rectify_polar", part="at infinity")
    assert not os.path.exists(os.path.join(d, "o0.png"))
    # a rank-1 matrix is not a fundamental matrix (it was "does not fit")
    open(F, "w").write("1 0 0\n0 0 0\n0 0 0\n")
    p = run("rectify_polar", im, im, F, inl, os.path.join(d, "o0.png"),
            os.path.join(d, "o1.png"))
    assert_error(p, "rectify_polar", part="not a fundamental matrix (rank 1")
    # a lens file that is missing, or not a lens: one line, no output
    for bad in (os.path.join(d, "absent.txt"), F):
        p = run("rectify_polar", "--lens", bad, im, im, F, inl, os.path.join(d, "o0.png"),
                os.path.join(d, "o1.png"))
        assert_error(p, "rectify_polar")
        assert not os.path.exists(os.path.join(d, "o0.png"))


def test_polar_disparity_and_flow():
    """The matcher along the polar rows of the corridor (forward motion, no
    homography can rectify it): a disparity over the rows, its range from the
    inliers' columns, and the flow back to the originals that sends the
    inliers to their matches (median 0.68 px measured, 86% within 2 px)."""
    import math
    from testlib import kv, read_png
    c0, c1 = shared("polarect", "corridor0.jpg"), shared("polarect", "corridor1.jpg")
    d = tmpdir()
    ims, m, F, inl = fit_pair(d, c0, c1)
    f = lambda n: os.path.join(d, n)  # noqa: E731
    k = kv(run("rectify_polar", "--disparity", f("d.png"), "--disparity-preview", f("dp.png"),
               "--disparity-flow", f("fl.png"), ims[0], ims[1], F, inl, f("o0.png"),
               f("o1.png"), check=0).stdout)
    lo, hi = map(int, k["disparity_search_range"].split())
    assert lo <= float(k["disparity_raw_min"]) + 1 and hi >= float(k["disparity_min"]), k
    assert float(k["disparity_valid_fraction"]) > 0.1, k
    w, h, c, fl = read_png(f("fl.png"))
    errs = []
    for line in open(inl):
        x0, y0, x1, y1 = map(float, line.split())
        i = 3 * (int(round(y0)) * w + int(round(x0)))
        if fl[i + 2] != 1:
            continue
        u, v = (fl[i] - 32768) / 64.0, (fl[i + 1] - 32768) / 64.0
        errs.append(math.hypot(x0 + u - x1, y0 + v - y1))
    errs.sort()
    n = len(open(inl).read().splitlines())
    assert len(errs) >= 0.6 * n, (len(errs), n)
    assert errs[len(errs) // 2] < 1.5 and sum(e < 2 for e in errs) >= 0.7 * len(errs), errs
    # matched on reduced copies (--disparity-max-pixels): the grid shrinks, d
    # stays in output columns, and the flow still sends the inliers home
    ws, hs = (int(v) for v in k["disparity_size"].split())
    k2 = kv(run("rectify_polar", "--disparity", f("d.png"), "--disparity-flow", f("fl.png"),
                "--disparity-max-pixels", ws * hs // 4, ims[0], ims[1], F, inl, f("o0.png"),
                f("o1.png"), check=0).stdout)
    wr, hr = (int(v) for v in k2["disparity_size"].split())
    assert wr * hr <= ws * hs // 4 and wr < ws, k2
    lo2, hi2 = (float(v) for v in k2["disparity_legend"].split()[:2])
    lo1, hi1 = (float(v) for v in k["disparity_legend"].split()[:2])
    assert abs(lo2 - lo1) <= 4 and abs(hi2 - hi1) <= 4, (k["disparity_legend"], k2)
    w, h, c, fl = read_png(f("fl.png"))
    errs = []
    for line in open(inl):
        x0, y0, x1, y1 = map(float, line.split())
        i = 3 * (int(round(y0)) * w + int(round(x0)))
        if fl[i + 2] == 1:
            u, v = (fl[i] - 32768) / 64.0, (fl[i + 1] - 32768) / 64.0
            errs.append(math.hypot(x0 + u - x1, y0 + v - y1))
    errs.sort()
    print("reduced: %d inliers with a flow, median error %.2f px" % (len(errs),
                                                                   errs[len(errs) // 2]))
    assert len(errs) >= 0.5 * n and errs[len(errs) // 2] < 3, errs
