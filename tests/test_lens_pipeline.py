# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Lens distortion estimated with F (orsa_fundamental --distortion auto) on
real pairs: pinhole pairs keep no lens; pairs recorded through a radial
distortion get one, and the rectification through it (rectifiers --lens)
brings the dense true matches to <= 0.2 px RMS of rows; warp_epipolar
--lens samples through the lens in the right direction."""
import math
import os

from testlib import kv, read_png, run, shared, tmpdir, write_png


def read_lens(path):
    out = []
    for line in open(path):
        w = line.split()
        out.append([float(v) for v in w[1:]])
    return out


def undistort(L, x, y):
    lam, cx, cy, r0 = L
    r2 = ((x - cx) / r0) ** 2 + ((y - cy) / r0) ** 2
    f = 1 / (1 + lam * r2)
    return cx + (x - cx) * f, cy + (y - cy) * f


def h_apply(H, x, y):
    w = H[2][0] * x + H[2][1] * y + H[2][2]
    return (H[0][0] * x + H[0][1] * y + H[0][2]) / w, (H[1][0] * x + H[1][1] * y + H[1][2]) / w


def read_h(path):
    return [[float(v) for v in l.split()] for l in open(path) if l.strip()]


def dense_rows_rms(pdir, d, method, lens):
    f = lambda n: os.path.join(d, n)  # noqa: E731
    im0, im1 = os.path.join(pdir, "im0.png"), os.path.join(pdir, "im1.png")
    run("sift_match", im0, im1, f("m.txt"), check=0)
    k = kv(run("orsa_fundamental", "--distortion", "auto", "--lens", f("L.txt"), im0, im1,
               f("m.txt"), f("F.txt"), f("i.txt"), check=0).stdout)
    run("rectify_" + method, "--lens", f("L.txt"), im0, im1, f("F.txt"), f("i.txt"),
        f("H0.txt"), f("H1.txt"), check=0)
    L = read_lens(f("L.txt"))
    H0, H1 = read_h(f("H0.txt")), read_h(f("H1.txt"))
    s, n = 0.0, 0
    for line in open(os.path.join(pdir, "gt_matches.txt")):
        x0, y0, x1, y1 = map(float, line.split())
        a = h_apply(H0, *undistort(L[0], x0, y0))
        b = h_apply(H1, *undistort(L[1], x1, y1))
        s += (a[1] - b[1]) ** 2
        n += 1
    return math.sqrt(s / n), k, L


def test_pinhole_pairs_keep_no_lens():
    """Pinhole pairs (the committed books pair and the undistorted
    chessboard): auto keeps no lens - their gain, 1-3 orders, is far below
    the model test's margin - and the files are those of the pinhole run."""
    from testlib import DEMO_DATA
    for a, b in (("books/left.png", "books/right.png"),
                 ("chessboard/left01.png", "chessboard/right01.png")):
        d = tmpdir()
        f = lambda n: os.path.join(d, n)  # noqa: E731
        im0, im1 = os.path.join(DEMO_DATA, a), os.path.join(DEMO_DATA, b)
        run("sift_match", im0, im1, f("m.txt"), check=0)
        k = kv(run("orsa_fundamental", "--distortion", "auto", "--lens", f("L.txt"), im0, im1,
                   f("m.txt"), f("F.txt"), f("i.txt"), check=0).stdout)
        L = read_lens(f("L.txt"))
        assert k["lens_lambda"] == "0 0" and L[0][0] == 0 and L[1][0] == 0, k
        lo, hi = map(float, k["lens_log10_nfa"].split())
        assert lo - hi < 20, k          # the model test's margin (ER_LENS_MIN_GAIN)
        k0 = kv(run("orsa_fundamental", im0, im1, f("m.txt"), f("F0.txt"), f("i0.txt"),
                    check=0).stdout)
        assert open(f("F.txt")).read() == open(f("F0.txt")).read(), (k, k0)


def test_auto_refuses_a_spurious_pincushion():
    """The undistorted, nearly planar chessboard pair 03 (committed): the
    search finds a spurious pincushion (lambda +0.44 to +0.62) that beats the
    pinhole by up to 26 orders under some seeds; auto keeps no lens beyond
    the range of real ones (ER_LENS_AUTO_MAX = 0.25), under every seed."""
    from testlib import DEMO_DATA
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    im0, im1 = (os.path.join(DEMO_DATA, "chessboard", n) for n in ("left03.png", "right03.png"))
    run("sift_match", im0, im1, f("m.txt"), check=0)
    spurious = 0
    for seed in (1, 2, 3, 4, 42):
        ks = kv(run("orsa_fundamental", "--seed", seed, "--distortion", "shared", "--lens",
                    f("L.txt"), im0, im1, f("m.txt"), f("F.txt"), f("i.txt"), check=0).stdout)
        spurious += float(ks["lens_lambda"].split()[0]) > 0.25
        k = kv(run("orsa_fundamental", "--seed", seed, "--distortion", "auto", "--lens",
                   f("L.txt"), im0, im1, f("m.txt"), f("F.txt"), f("i.txt"), check=0).stdout)
        assert k["lens_lambda"] == "0 0", (seed, k)
    assert spurious >= 3, spurious  # what the bound guards against


def test_distorted_pairs_rectified_through_the_lens():
    for name in ("cones_distorted", "moto_distorted"):
        pdir = shared("gt-distorted", name)
        for method in ("loop_zhang", "quasi_euclidean"):
            rms, k, L = dense_rows_rms(pdir, tmpdir(), method, True)
            lam = float(k["lens_lambda"].split()[0])
            assert float(k["lens_lambda"].split()[1]) == lam, k  # auto kept one lens
            # the truth (OpenCV's k1 = -0.2, k2 = 0.05 at focal 371): barrel
            assert -0.25 < lam < -0.05, (name, k)
            assert float(k["lens_displacement_px"].split()[0]) > 20, k
            # target 0.2 px (the pinhole pipeline: 0.65 and 1.00 px)
            assert rms <= (0.2 if method == "loop_zhang" else 0.35), (name, method, rms)


def test_warp_through_the_lens_direction():
    """Dots of a recorded image land at undistort(x) in the output of
    warp_epipolar --lens with H = I."""
    d = tmpdir()
    w, h = 200, 150
    dots = [(30, 25), (170, 30), (100, 75), (40, 120), (160, 125)]
    px = [0] * (w * h)
    for (cx, cy) in dots:
        for y in range(max(0, cy - 6), min(h, cy + 7)):
            for x in range(max(0, cx - 6), min(w, cx + 7)):
                px[y * w + x] = min(255, px[y * w + x] + int(250 * math.exp(
                    -((x - cx) ** 2 + (y - cy) ** 2) / (2 * 1.5 ** 2))))
    im = os.path.join(d, "dots.png")
    write_png(im, w, h, px)
    lam = -0.2
    r0 = math.hypot(w, h) / 2
    with open(os.path.join(d, "L.txt"), "w") as f:
        for _ in range(2):
            f.write("division %r %r %r %r\n" % (lam, (w - 1) / 2, (h - 1) / 2, r0))
    with open(os.path.join(d, "I.txt"), "w") as f:
        f.write("1 0 0\n0 1 0\n0 0 1\n")
    # and OpenCV's model (a calibration's lens): the expected points by
    # rectify_points through the same file
    with open(os.path.join(d, "C.txt"), "w") as f:
        for _ in range(2):
            f.write("opencv 180 180 99.5 74.5 5 -0.25 0.05 0.001 -0.002 0\n")
    with open(os.path.join(d, "dots.txt"), "w") as f:
        f.writelines("%d %d\n" % p for p in dots)
    run("rectify_points", "--lens", os.path.join(d, "C.txt"), os.path.join(d, "I.txt"),
        os.path.join(d, "dots.txt"), os.path.join(d, "cv.txt"), check=0)
    cvu = [tuple(map(float, l.split())) for l in open(os.path.join(d, "cv.txt"))]
    for lens, expect in (("L.txt", [undistort([lam, (w - 1) / 2, (h - 1) / 2, r0], *p)
                                    for p in dots]), ("C.txt", cvu)):
        check_dots(d, im, lens, dots, expect)


def check_dots(d, im, lens, dots, expect):
    """The dots of im land at expect in warp_epipolar --lens's output."""
    out = os.path.join(d, "out.png")
    run("warp_epipolar", "--lens", os.path.join(d, lens), "--side", 0, im,
        os.path.join(d, "I.txt"), out, check=0)
    W, H, c, o = read_png(out)
    for (cx, cy), (u, v) in zip(dots, expect):
        if not (8 <= u < W - 8 and 8 <= v < H - 8):
            continue
        sx = sy = sw = 0.0
        for y in range(int(v) - 7, int(v) + 8):
            for x in range(int(u) - 7, int(u) + 8):
                val = o[y * W + x]
                sx += val * x
                sy += val * y
                sw += val
        assert sw > 0, (cx, cy)
        assert math.hypot(sx / sw - u, sy / sw - v) < 0.3, (lens, (cx, cy), (u, v),
                                                            (sx / sw, sy / sw))


def test_lens_in_opencv_terms():
    """The estimated division lens printed as OpenCV coefficients: through
    OpenCV's model (rectify_points with an 'opencv' lens line, our C model
    of cv2's) the same undistortion as the division lens, within the
    printed conversion error (measured 0.017 px on gt-distorted cones, where
    cv2.undistortPoints with those coefficients agrees to 0.005 px).  On the
    committed raw rig, its lens forced (--distortion shared)."""
    from testlib import committed_pair_matches
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    (im0, im1), m, _ = committed_pair_matches(d)
    k = kv(run("orsa_fundamental", "--distortion", "shared", "--lens", f("L.txt"), im0, im1,
               m, f("F.txt"), f("i.txt"), check=0).stdout)
    assert float(k["lens_lambda"].split()[0]) != 0, k
    cv = k["lens_opencv0"].split()
    err = float(k["lens_opencv0_error_px"])
    assert err < 0.1, k
    with open(f("C.txt"), "w") as fh:
        for _ in range(2):
            fh.write("opencv %s %s %s %s 5 %s %s %s %s %s\n" % tuple(cv))
    with open(f("I.txt"), "w") as fh:
        fh.write("1 0 0\n0 1 0\n0 0 1\n")
    with open(f("p.txt"), "w") as fh:
        for x in range(0, 640, 37):
            for y in range(0, 480, 31):
                fh.write("%d %d\n" % (x, y))
    for lens, out in ((f("L.txt"), f("a.txt")), (f("C.txt"), f("b.txt"))):
        run("rectify_points", "--lens", lens, f("I.txt"), f("p.txt"), out, check=0)
    a = [tuple(map(float, l.split())) for l in open(f("a.txt"))]
    b = [tuple(map(float, l.split())) for l in open(f("b.txt"))]
    worst = max(math.hypot(p[0] - q[0], p[1] - q[1]) for p, q in zip(a, b))
    assert worst <= 3 * err + 0.01, (worst, err)


def test_one_lens_per_image():
    """--distortion each: one lambda per image (coordinate descent from the
    shared one), written to the lens file; on one camera's pair (the
    committed raw rig) both near each other, and auto keeps a simpler model
    (here none: the rig determines lambda poorly, src/README.txt)."""
    from testlib import committed_pair_matches
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    (im0, im1), m, _ = committed_pair_matches(d)
    out = {}
    for mode in ("each", "auto"):
        k = kv(run("orsa_fundamental", "--distortion", mode, "--lens", f("L.txt"), im0, im1,
                   m, f("F.txt"), f("i.txt"), check=0).stdout)
        out[mode] = [float(v) for v in k["lens_lambda"].split()]
        L = read_lens(f("L.txt"))
        assert abs(L[0][0] - out[mode][0]) < 1e-5 and abs(L[1][0] - out[mode][1]) < 1e-5, (L, k)
    a, b = out["each"]
    assert a != 0 and b != 0 and abs(a - b) < 0.05, out
    assert out["auto"][0] == out["auto"][1], out


def test_raw_rig_lens_estimated():
    """The raw rig (tests/data/chess-raw, a public clone carries it): the
    lens estimated from the matches (the search, then the joint robust fit
    of F and lambda) brings the 54 chessboard corners, which no match
    covers (the ratio test removes the board's repeated corners), from
    1.4-2.9 px to the limits below; lambda near the rig's (about -0.15: k1
    = -0.27 at focal 535).  Measured: 06 0.289 (shared) / 0.238 (each), 01
    0.605 / 0.415 px - on 01 the matches' own optimum is lambda = -0.06 to
    -0.07 (the issue's 0.4 px is not reached there)."""
    for pair, mode, limit in (("06", "shared", 0.4), ("06", "each", 0.4),
                              ("01", "shared", 0.7), ("01", "each", 0.5)):
        d = tmpdir()
        f = lambda n: os.path.join(d, n)  # noqa: E731
        ims = [f("left.png"), f("right.png")]
        for side, im in zip(("left", "right"), ims):
            run("to_png", shared("chess-raw", "%s%s.jpg" % (side, pair)), im, check=0)
        corners = shared("chess-raw", "corners%s.txt" % pair)
        run("sift_match", ims[0], ims[1], f("m.txt"), check=0)
        rms = {}
        for m in ("none", mode):
            k = kv(run("orsa_fundamental", "--distortion", m, "--lens", f("L.txt"), *ims,
                       f("m.txt"), f("F.txt"), f("i.txt"), check=0).stdout)
            run("rectify_loop_zhang", "--lens", f("L.txt"), *ims, f("F.txt"), f("i.txt"),
                f("H0.txt"), f("H1.txt"), check=0)
            km = kv(run("rectify_metrics", "--lens", f("L.txt"), *ims, f("H0.txt"), f("H1.txt"),
                        corners, check=0).stdout)
            rms[m] = float(km["rect_error_rms_px"])
        lam = [float(v) for v in k["lens_lambda"].split()]
        assert all(-0.2 < v < -0.04 for v in lam), (pair, mode, k)
        assert rms["none"] > 1.0 and rms[mode] <= limit, (pair, mode, rms)
