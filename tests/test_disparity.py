# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""disparity: a synthetic rectified pair with a known disparity plane,
recovered by the matcher and carried back to the original images through
the rectifying homographies; the search range follows the inliers (not a
typed number); bad inputs."""
import math
import os
import random

from testlib import (assert_error, kv, read_png, run, tmpdir, write_matrix,
                     write_png)

W, H = 240, 180
PLANE = (6.0, 0.02, -0.01)   # d = a + b x + c y, rectified pixels


def texture(path, seed=3):
    """A band-limited random texture (random values every 3 px, bilinear)."""
    rnd = random.Random(seed)
    gw, gh = W // 3 + 2, H // 3 + 2
    g = [[rnd.randint(0, 255) for _ in range(gw)] for _ in range(gh)]
    px = []
    for y in range(H):
        for x in range(W):
            u, v = x / 3.0, y / 3.0
            i, j = int(u), int(v)
            fu, fv = u - i, v - j
            val = ((1 - fu) * (1 - fv) * g[j][i] + fu * (1 - fv) * g[j][i + 1] +
                   (1 - fu) * fv * g[j + 1][i] + fu * fv * g[j + 1][i + 1])
            px.append(int(val + 0.5))
    write_png(path, W, H, px)


def plane(x, y):
    a, b, c = PLANE
    return a + b * x + c * y


def h_apply(M, x, y):
    w = M[2][0] * x + M[2][1] * y + M[2][2]
    return ((M[0][0] * x + M[0][1] * y + M[0][2]) / w,
            (M[1][0] * x + M[1][1] * y + M[1][2]) / w)


def inv3(M):
    (a, b, c), (d, e, f), (g, h, i) = M
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return [[(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det],
            [(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [(d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det]]


def make_pair(d):
    """r0 (texture), r1 (r0 moved by the plane's disparity), their paths."""
    r0, r1 = os.path.join(d, "r0.png"), os.path.join(d, "r1.png")
    texture(r0)
    a, b, c = PLANE
    Hp = [1 + b, c, a, 0, 1, 0, 0, 0, 1]   # p in r0 shows at Hp p in r1
    run("tool_warp", r0, r1, W, H, *Hp, check=0)
    return r0, r1


def write_inliers(path, A0, A1, spread=1.0):
    """Matches of a grid of rectified points, in the original images of the
    rectifications H0 = A0^-1, H1 = A1^-1; 'spread' scales the disparities
    about the plane's (to move the search range)."""
    with open(path, "w") as f:
        for y in range(20, H - 20, 20):
            for x in range(20, W - 30, 20):
                dd = plane(x, y) * spread
                f.write("%.6f %.6f %.6f %.6f\n" % (*h_apply(A0, x, y), *h_apply(A1, x + dd, y)))


def decode_disp(path):
    w, h, c, v = read_png(path)
    assert c == 1
    return w, h, [None if s == 0 else (s - 32768) / 16.0 for s in v]


def test_plane_recovered_and_mapped_back():
    d = tmpdir()
    r0, r1 = make_pair(d)
    # rectifications of two "original" views: A_k maps rectified to original
    t = math.radians(3)
    A0 = [[math.cos(t), -math.sin(t), 12], [math.sin(t), math.cos(t), -5], [1e-5, 0, 1]]
    A1 = [[1.01, 0.02, -7], [-0.01, 0.99, 4], [0, 2e-5, 1]]
    H0, H1 = inv3(A0), inv3(A1)
    f = lambda n: os.path.join(d, n)  # noqa: E731
    write_matrix(f("H0.txt"), H0)
    write_matrix(f("H1.txt"), H1)
    write_inliers(f("inl.txt"), A0, A1)
    p = run("disparity", "--preview", f("prev.png"), "--flow", f("flow.png"), "--size0", W, H,
            "--size1", W, H, r0, r1, f("H0.txt"), f("H1.txt"), f("inl.txt"), f("disp.png"),
            check=0)
    k = kv(p.stdout)
    lo, hi = map(int, k["search_range"].split())
    # the plane's disparities over the inliers' grid: 20..210 x 20..160
    assert lo <= 6 + 0.02 * 20 - 0.01 * 160 and hi >= 6 + 0.02 * 200 - 0.01 * 20, k
    assert hi - lo < 16, k
    w, h, disp = decode_disp(f("disp.png"))
    assert (w, h) == (W, H)
    err = sorted(abs(disp[y * W + x] - plane(x, y)) for y in range(H) for x in range(W)
                 if disp[y * W + x] is not None)
    assert len(err) > 0.6 * W * H, (len(err), k)
    assert abs(float(k["valid_fraction"]) - len(err) / (W * H)) < 1e-3, k
    assert err[len(err) // 2] < 0.25 and err[int(0.9 * len(err))] < 0.5, (
        err[len(err) // 2], err[int(0.9 * len(err))])
    # the preview: the image and its legend below it
    pw, ph, pc, _ = read_png(f("prev.png"))
    assert pw == W and ph > H and pc == 3
    # back in the original images: p1 = A1 (H0 p0 + (d, 0)), KITTI's flow
    fw, fh, fc, fl = read_png(f("flow.png"))
    assert (fw, fh, fc) == (W, H, 3)
    errs = []
    for y in range(0, H, 3):
        for x in range(0, W, 3):
            i = 3 * (y * W + x)
            if fl[i + 2] != 1:
                continue
            u, v = (fl[i] - 32768) / 64.0, (fl[i + 1] - 32768) / 64.0
            qx, qy = h_apply(H0, x, y)
            tx, ty = h_apply(A1, qx + plane(qx, qy), qy)
            errs.append(math.hypot(x + u - tx, y + v - ty))
    errs.sort()
    assert len(errs) > 0.5 * (W // 3) * (H // 3), len(errs)
    assert errs[len(errs) // 2] < 0.25, errs[len(errs) // 2]
    assert abs(float(k["flow_fraction"]) - 1) < 0.5, k


def test_range_follows_the_inliers():
    """The search range comes from the inliers through H0, H1: inliers of
    twice the disparities move it (a range typed in the program would not)."""
    d = tmpdir()
    r0, r1 = make_pair(d)
    f = lambda n: os.path.join(d, n)  # noqa: E731
    I3 = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    write_matrix(f("H0.txt"), I3)
    write_matrix(f("H1.txt"), I3)
    ranges = []
    for spread in (1.0, 2.0):
        write_inliers(f("inl.txt"), I3, I3, spread)
        k = kv(run("disparity", r0, r1, f("H0.txt"), f("H1.txt"), f("inl.txt"), f("disp.png"),
                   check=0).stdout)
        ranges.append(list(map(int, k["search_range"].split())))
    (a0, b0), (a1, b1) = ranges
    assert a1 > a0 and b1 > b0 + 8, ranges
    # and the same range as the rectifiers' own figure (rectify_metrics)
    km = kv(run("rectify_metrics", r0, r1, f("H0.txt"), f("H1.txt"), f("inl.txt"),
                check=0).stdout)
    assert a1 == math.floor(float(km["disparity_min"])) - 1, (ranges, km)
    assert b1 == math.ceil(float(km["disparity_max"])) + 1, (ranges, km)


def identity_pair():
    """The plane pair already rectified: H = I in H.txt, inliers in inl.txt;
    (folder, r0, r1, path maker)."""
    d = tmpdir()
    r0, r1 = make_pair(d)
    f = lambda n: os.path.join(d, n)  # noqa: E731
    I3 = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    write_matrix(f("H.txt"), I3)
    write_inliers(f("inl.txt"), I3, I3)
    return d, r0, r1, f


def test_bad_inputs():
    d, r0, r1, f = identity_pair()
    small = f("small.png")
    write_png(small, 100, 80, [128] * 8000)
    with open(f("wide.txt"), "w") as fh:   # disparities from 0 to 200 px
        for i in range(40):
            fh.write("%d 50 %d 50\n" % (10 + i, 10 + i + 5 * i))
    with open(f("notpng.png"), "w") as fh:
        fh.write("not an image\n")
    out = f("disp.png")
    cases = [
        ((small, r1, f("H.txt"), f("H.txt"), f("inl.txt"), out), "differ in size"),
        ((r0, r1, f("H.txt"), f("H.txt"), f("wide.txt"), out), "wider than half"),
        ((r0, f("missing.png"), f("H.txt"), f("H.txt"), f("inl.txt"), out), "cannot open"),
        ((f("notpng.png"), r1, f("H.txt"), f("H.txt"), f("inl.txt"), out), "not a PNG"),
        ((r0, r1, f("missing.txt"), f("H.txt"), f("inl.txt"), out), "cannot open"),
    ]
    for args, part in cases:
        p = run("disparity", *args)
        assert_error(p, "disparity", 1, part)
        assert not os.path.exists(out), part
    p = run("disparity", "--flow", f("fl.png"), r0, r1, f("H.txt"), f("H.txt"), f("inl.txt"), out)
    assert p.returncode != 0 and "--size0" in p.stderr, p.stderr
    assert not os.path.exists(out) and not os.path.exists(f("fl.png"))


def test_reduced_matching():
    """--max-pixels below the pair's size: both images reduced (the same
    size), the disparity at the reduced size and still in rectified pixels
    (the plane within 0.5 px at the median)."""
    d, r0, r1, f = identity_pair()
    k = kv(run("disparity", "--max-pixels", 20000, r0, r1, f("H.txt"), f("H.txt"), f("inl.txt"),
               f("disp.png"), check=0).stdout)
    w, h, disp = decode_disp(f("disp.png"))
    assert (w, h) == tuple(map(int, k["matched_size"].split())) and w < W, k
    sc = float(k["scale"])
    err = sorted(abs(disp[y * w + x] - plane((x + 0.5) * sc - 0.5, (y + 0.5) * sc - 0.5))
                 for y in range(h) for x in range(w) if disp[y * w + x] is not None)
    assert len(err) > 0.5 * w * h and err[len(err) // 2] < 0.5, (len(err), err[len(err) // 2])


def test_reduced_copies_of_the_rectified_pair():
    """warp_epipolar --plain-max-pixels writes a grey reduced copy, and
    disparity --rectified-size reads it as such: the plane in rectified
    pixels, as from the full-size pair."""
    d, r0, r1, f = identity_pair()
    for k, r in enumerate((r0, r1)):
        run("warp_epipolar", "--plain", f("p%d.png" % k), "--plain-max-pixels", 15000, r,
            f("H.txt"), f("w%d.png" % k), check=0)
    pw, ph, pc, _ = read_png(f("p0.png"))
    assert pw * ph <= 15000 and pc == 1, (pw, ph, pc)
    k = kv(run("disparity", "--rectified-size", W, H, f("p0.png"), f("p1.png"), f("H.txt"),
               f("H.txt"), f("inl.txt"), f("disp.png"), check=0).stdout)
    w, h, disp = decode_disp(f("disp.png"))
    sc = float(k["scale"])
    assert abs(sc - W / float(pw)) < 1e-3, k
    err = sorted(abs(disp[y * w + x] - plane((x + 0.5) * sc - 0.5, (y + 0.5) * sc - 0.5))
                 for y in range(h) for x in range(w) if disp[y * w + x] is not None)
    assert len(err) > 0.5 * w * h and err[len(err) // 2] < 0.5, (len(err), err[len(err) // 2])
