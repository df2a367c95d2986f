# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The rectifier executables: default pair, framing modes, the epipole inside
(polarect), dense ground truth (gt-warped), bad input."""
import math
import os

from testlib import (DEMO_DATA, apply_h, assert_error, kv, read_matches,
                     read_matrix, read_png, run, shared, tmpdir, write_matrix)

METHODS = ["rectify_hartley", "rectify_loop_zhang", "rectify_gluckman"]
LEFT = os.path.join(DEMO_DATA, "books", "left.png")
RIGHT = os.path.join(DEMO_DATA, "books", "right.png")


def chain(d, im0, im1, ratio="0.8"):
    m, F, inl = (os.path.join(d, n) for n in ("m.txt", "F.txt", "inl.txt"))
    run("sift_match", "--ratio", ratio, im0, im1, m, check=0)
    p = run("orsa_fundamental", im0, im1, m, F, inl)
    return m, F, inl, p


def test_default_pair_all_methods():
    d = tmpdir()
    _, F, inl, p = chain(d, LEFT, RIGHT)
    assert p.returncode == 0, p.stderr
    for meth in METHODS:
        H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
        k = kv(run(meth, LEFT, RIGHT, F, inl, H0, H1, check=0).stdout)
        W, H = (int(v) for v in k["output_size"].split())
        assert 0 < W * H <= 4 * 612 * 459, k
        assert float(k["rect_error_rms_px"]) < 1.0, (meth, k)
        assert float(k["condition_residual"]) < 1e-9, (meth, k)
        # the printed error is that of the written homographies
        A, B = read_matrix(H0), read_matrix(H1)
        errs = [abs(apply_h(A, x0, y0)[1] - apply_h(B, x1, y1)[1])
                for x0, y0, x1, y1 in read_matches(inl)]
        assert abs(max(errs) - float(k["rect_error_max_px"])) < 1e-4
        km = kv(run("rectify_metrics", LEFT, RIGHT, H0, H1, inl, check=0).stdout)
        assert abs(float(km["rect_error_rms_px"]) - float(k["rect_error_rms_px"])) < 1e-6
        if meth == "rectify_loop_zhang":
            assert all(abs(float(v) - 90) < 1e-3 for v in km["orthogonality_deg"].split())


def test_framing_modes():
    d = tmpdir()
    _, F, inl, _ = chain(d, LEFT, RIGHT)
    sizes, keys = {}, {}
    for mode in ("full", "valid", "input"):
        H0, H1 = os.path.join(d, mode + "0.txt"), os.path.join(d, mode + "1.txt")
        k = kv(run("rectify_loop_zhang", "--frame", mode, LEFT, RIGHT, F, inl, H0, H1,
                   check=0).stdout)
        sizes[mode] = tuple(int(v) for v in k["output_size"].split())
        keys[mode] = k
        assert k["inliers_outside"] == "0", (mode, k)
        # same rows: the framing keeps the rectification
        assert float(k["rect_error_rms_px"]) < 1.0
    assert sizes["input"] == (612, 459)
    assert sizes["valid"][0] * sizes["valid"][1] < sizes["full"][0] * sizes["full"][1]
    # valid: the printed valid fractions are what the warps cover (1: no black
    # border; below 1 only when no rectangle inside both images holds every
    # inlier - the books pair, whose right-hand book reaches image 1's edge)
    vf = [float(v) for v in keys["valid"]["valid_fraction"].split()]
    for side, im in ((0, LEFT), (1, RIGHT)):
        H = os.path.join(d, "valid%d.txt" % side)
        out, mask = os.path.join(d, "o.png"), os.path.join(d, "mask%d.png" % side)
        run("warp_epipolar", "--size", *sizes["valid"], "--mask", mask, im, H, out, check=0)
        w, h, c, px = read_png(mask)
        covered = sum(1 for v in px if v == 255) / len(px)
        assert abs(covered - vf[side]) < 0.01, (side, covered, vf)
        assert covered > 0.85, (side, covered)
    # full: every pixel of each image lands inside the output
    for side, im in ((0, LEFT), (1, RIGHT)):
        H = read_matrix(os.path.join(d, "full%d.txt" % side))
        for x, y in ((0, 0), (611, 0), (611, 458), (0, 458), (300, 200)):
            u, v = apply_h(H, x, y)
            assert -1 <= u <= sizes["full"][0] and -1 <= v <= sizes["full"][1], (side, u, v)


def test_epipole_inside_refused():
    c0, c1 = shared("polarect", "corridor0.jpg"), shared("polarect", "corridor1.jpg")
    d = tmpdir()
    png0, png1 = os.path.join(d, "c0.png"), os.path.join(d, "c1.png")
    run("to_png", c0, png0, check=0)
    run("to_png", c1, png1, check=0)
    _, F, inl, p = chain(d, png0, png1)
    assert p.returncode == 0, p.stderr
    for meth in METHODS:
        H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
        p = run(meth, png0, png1, F, inl, H0, H1)
        assert_error(p, meth, 1, "epipole inside image")
        assert "cannot be rectified by a homography" in p.stderr
        assert not os.path.exists(H0) and not os.path.exists(H1)


def test_gt_warped_dense_vertical_error():
    for name in ("cones_dev", "moto_dev"):
        im0 = shared("gt-warped", name, "im0.png")
        im1 = shared("gt-warped", name, "im1.png")
        gt = read_matches(shared("gt-warped", name, "gt_matches.txt"))
        d = tmpdir()
        _, F, inl, p = chain(d, im0, im1)
        assert p.returncode == 0, p.stderr
        for meth in METHODS:
            H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
            run(meth, im0, im1, F, inl, H0, H1, check=0)
            A, B = read_matrix(H0), read_matrix(H1)
            rms = math.sqrt(sum((apply_h(A, a, b)[1] - apply_h(B, c, e)[1]) ** 2
                                for a, b, c, e in gt) / len(gt))
            assert rms < 0.3, (name, meth, rms)
            if meth == "rectify_loop_zhang":
                k = kv(run("rectify_metrics", im0, im1, H0, H1, inl, check=0).stdout)
                assert all(abs(float(v) - 90) < 1 for v in k["orthogonality_deg"].split()), k
                assert all(abs(float(v) - 1) < 0.03 for v in k["aspect_ratio"].split()), k


def test_bad_input():
    d = tmpdir()
    _, F, inl, _ = chain(d, LEFT, RIGHT)
    H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
    rank3 = os.path.join(d, "F3.txt")
    write_matrix(rank3, [[1, 0, 0], [0, 2, 0], [0, 0, 3]])
    few = os.path.join(d, "few.txt")
    with open(few, "w") as f:
        f.write("".join(open(inl).readlines()[:5]))
    outside = os.path.join(d, "out.txt")
    with open(outside, "w") as f:
        f.write(open(inl).read() + "1000 10 10 10\n")
    for meth in METHODS:
        for args, part in (
                ((LEFT, RIGHT, rank3, inl, H0, H1), "not a fundamental matrix"),
                ((LEFT, RIGHT, F, few, H0, H1), "at least 8"),
                ((LEFT, RIGHT, F, outside, H0, H1), "outside"),
                ((LEFT, os.path.join(d, "nope.png"), F, inl, H0, H1), "cannot open"),
                ((LEFT, RIGHT, F, inl, "/nonexistent/H0.txt", H1), "cannot write"),
                ((LEFT, RIGHT, F, inl, H0, "/nonexistent/H1.txt"), "cannot write")):
            p = run(meth, *args)
            assert_error(p, meth, 1, part)
            assert not os.path.exists(H0) and not os.path.exists(H1), (meth, part)
        p = run(meth, "--frame", "cropped", LEFT, RIGHT, F, inl, H0, H1)
        assert p.returncode == 2 and "usage:" in p.stderr
