# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""warp_epipolar: sub-pixel accuracy, round trip, overlays, bad input."""
import math
import os

from testlib import (BIN, DEMO_DATA, assert_error, kv, read_png, run, tmpdir,
                     write_matrix, write_png, write_png16)
import epirect  # noqa: E402  (testlib puts demo/ on the path)

PROG = "warp_epipolar"
W, H = 96, 72


def smooth(x, y):
    """A smooth test image on the 8-bit scale."""
    return (128 + 50 * math.sin(2 * math.pi * x / 31 + 0.3) *
            math.cos(2 * math.pi * y / 23) + 20 * math.cos(2 * math.pi * (x + y) / 41))


def make_smooth(d):
    p = os.path.join(d, "smooth.png")
    write_png16(p, W, H, [round(smooth(x, y) * 257) for y in range(H) for x in range(W)])
    return p


def test_subpixel_translation():
    d = tmpdir()
    src = make_smooth(d)
    Hm = os.path.join(d, "T.txt")
    write_matrix(Hm, [[1, 0, 0.5], [0, 1, 0.25], [0, 0, 1]])
    for interp in ("bicubic", "spline"):
        out = os.path.join(d, interp + ".png")
        run(PROG, "--interp", interp, src, Hm, out, check=0)
        w, h, c, px = read_png(out)
        assert (w, h, c) == (W, H, 1)
        worst = 0
        for y in range(6, H - 6):
            for x in range(6, W - 6):
                # output pixel (x, y) shows the input at (x - 0.5, y - 0.25)
                worst = max(worst, abs(px[y * W + x] - smooth(x - 0.5, y - 0.25)))
        assert worst <= 1.0, (interp, worst)
    # bilinear is the paper's method: close, not within 1 grey level here
    out = os.path.join(d, "bl.png")
    run(PROG, "--interp", "bilinear", src, Hm, out, check=0)
    _, _, _, px = read_png(out)
    worst = max(abs(px[y * W + x] - smooth(x - 0.5, y - 0.25))
                for y in range(6, H - 6) for x in range(6, W - 6))
    assert worst < 6, worst


def test_round_trip():
    """Warp by H then by H^-1: the interior comes back within 2 grey levels."""
    d = tmpdir()
    src = make_smooth(d)
    Hf = [[1.02, 0.05, 3.2], [-0.04, 0.99, 2.1], [1e-4, -5e-5, 1]]
    # inverse by the adjugate
    a = Hf
    inv = [[a[1][1] * a[2][2] - a[1][2] * a[2][1], a[0][2] * a[2][1] - a[0][1] * a[2][2],
            a[0][1] * a[1][2] - a[0][2] * a[1][1]],
           [a[1][2] * a[2][0] - a[1][0] * a[2][2], a[0][0] * a[2][2] - a[0][2] * a[2][0],
            a[0][2] * a[1][0] - a[0][0] * a[1][2]],
           [a[1][0] * a[2][1] - a[1][1] * a[2][0], a[0][1] * a[2][0] - a[0][0] * a[2][1],
            a[0][0] * a[1][1] - a[0][1] * a[1][0]]]
    p1, p2 = os.path.join(d, "H.txt"), os.path.join(d, "Hi.txt")
    write_matrix(p1, Hf)
    write_matrix(p2, inv)
    mid, back = os.path.join(d, "mid.png"), os.path.join(d, "back.png")
    run(PROG, "--interp", "spline", src, p1, mid, check=0)
    run(PROG, "--interp", "spline", mid, p2, back, check=0)
    _, _, _, px = read_png(back)
    worst = max(abs(px[y * W + x] - smooth(x, y))
                for y in range(12, H - 12) for x in range(12, W - 12))
    assert worst <= 2.0, worst


def test_timing_flag():
    """--timing adds resample_seconds= (positive, finite), the output unchanged."""
    d = tmpdir()
    src = make_smooth(d)
    Hp = os.path.join(d, "H.txt")
    write_matrix(Hp, [[0.5, 0.1, 3], [0, 0.6, 2], [1e-4, 0, 1]])
    outs = [os.path.join(d, n) for n in ("a.png", "b.png")]
    plain = kv(run(PROG, src, Hp, outs[0], check=0).stdout)
    timed = kv(run(PROG, "--timing", src, Hp, outs[1], check=0).stdout)
    assert "resample_seconds" not in plain
    t = float(timed.pop("resample_seconds"))
    assert 0 < t < 60 and timed == plain, (t, timed, plain)
    assert read_png(outs[0]) == read_png(outs[1])


def test_overlays_and_mask():
    d = tmpdir()
    left = os.path.join(DEMO_DATA, "books", "left.png")
    Hm = os.path.join(d, "H.txt")
    write_matrix(Hm, [[0.9, 0.1, 20], [-0.05, 0.95, 10], [2e-4, 1e-4, 1]])
    m = os.path.join(d, "m.txt")
    with open(m, "w") as f:
        f.write("100 100 0 0\n200 150 0 0\n")
    inl = os.path.join(d, "i.txt")
    with open(inl, "w") as f:
        f.write("100 100 0 0\n")
    out, mask, orig = (os.path.join(d, n) for n in ("o.png", "mask.png", "orig.png"))
    p = run(PROG, "--lines", "8", "--matches", m, "--inliers", inl, "--mask", mask,
            "--original", orig, "--size", "700", "500", left, Hm, out, check=0)
    k = kv(p.stdout)
    assert k["output_size"] == "700 500"
    assert 0.5 < float(k["valid_fraction"]) < 1.0
    w, h, c, px = read_png(out)
    assert (w, h, c) == (700, 500, 3)
    # line 0 at y = 0.5 * 500 / 8 = 31.25, cyan, drawn over rows 31 and 32
    y = 31
    cyanish = sum(1 for x in range(w) if px[3 * (y * w + x)] < 100 and
                  px[3 * (y * w + x) + 2] > 150)
    assert cyanish > 0.8 * w, cyanish
    # the inlier cross (green) at H (100, 100)
    z = 2e-4 * 100 + 1e-4 * 100 + 1
    u, v = (0.9 * 100 + 0.1 * 100 + 20) / z, (-0.05 * 100 + 0.95 * 100 + 10) / z
    g = px[3 * (round(v) * w + round(u)):3 * (round(v) * w + round(u)) + 3]
    assert g[1] > 200 and g[0] < 80, g
    z = 2e-4 * 200 + 1e-4 * 150 + 1
    u, v = (0.9 * 200 + 0.1 * 150 + 20) / z, (-0.05 * 200 + 0.95 * 150 + 10) / z
    r = px[3 * (round(v) * w + round(u)):3 * (round(v) * w + round(u)) + 3]
    assert r[0] > 200 and r[1] < 80, r
    mw, mh, mc, mp = read_png(mask)
    assert (mw, mh, mc) == (700, 500, 1) and set(mp) <= {0, 255}
    assert mp[0] == 0 and mp[250 * 700 + 300] == 255
    assert mp[499 * 700 + 699] == 0
    ow, oh, oc, op = read_png(orig)
    assert (ow, oh, oc) == (612, 459, 3)
    g = op[3 * (100 * 612 + 100):3 * (100 * 612 + 100) + 3]
    assert g[1] > 200 and g[0] < 80, g


def test_bad_input():
    d = tmpdir()
    left = os.path.join(DEMO_DATA, "books", "left.png")
    out = os.path.join(d, "o.png")
    cases = [
        ([[1, 2, 3], [2, 4, 6], [0, 0, 1]], "singular"),
        ([[1, 0, 1e6], [0, 1, 0], [0, 0, 1]], "outside"),
    ]
    for M, part in cases:
        Hm = os.path.join(d, "H.txt")
        write_matrix(Hm, M)
        p = run(PROG, left, Hm, out)
        assert_error(p, PROG, 1, part)
        assert not os.path.exists(out)
    Hm = os.path.join(d, "bad.txt")
    with open(Hm, "w") as f:
        f.write("1 0 0\n0 nan 0\n0 0 1\n")
    assert_error(run(PROG, left, Hm, out), PROG, 1, "bad.txt:2")
    write_matrix(Hm, [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    assert_error(run(PROG, "--size", "20000", "20000", left, Hm, out), PROG, 1, "too large")
    badm = os.path.join(d, "m.txt")
    with open(badm, "w") as f:
        f.write("1 2 3 4\n5 6 7\n")
    assert_error(run(PROG, "--matches", badm, left, Hm, out), PROG, 1, "m.txt:2")
    assert_error(run(PROG, left, Hm, "/nonexistent/o.png"), PROG, 1, "cannot write")
    p = run(PROG, left, Hm, out, "--mask", "/nonexistent/m.png")
    assert_error(p, PROG, 1, "cannot write")
    assert not os.path.exists(out)
    assert not os.path.exists(out)
    p = run(PROG, "--interp", "nearest", left, Hm, out)
    assert p.returncode == 2 and "usage:" in p.stderr


def stripes(d):
    """A 120 x 60 image of 1-pixel vertical stripes and H shrinking it by 2.7:
    (w, h, image path, H path)."""
    w, h = 120, 60
    src = os.path.join(d, "stripes.png")
    write_png(src, w, h, [255 * (x % 2) for y in range(h) for x in range(w)])
    Hm = os.path.join(d, "S.txt")
    write_matrix(Hm, [[1 / 2.7, 0, 0.3], [0, 1 / 2.7, 0.1], [0, 0, 1]])
    return w, h, src, Hm


def test_antialiasing():
    """Shrinking a 1-pixel stripe pattern by 2.7: with the anti-aliasing (the
    prefiltered levels, or the n x n supersampling) the result is nearly
    uniform grey; without it, the stripes alias."""
    d = tmpdir()
    w, h, src, Hm = stripes(d)
    outs = {}
    for name, flag in (("levels", []), ("supersample", ["--supersample"]),
                       ("none", ["--no-antialias"])):
        out = os.path.join(d, name + ".png")
        k = kv(run(PROG, "--size", 40, 20, "--interp", "bilinear", *flag, src, Hm, out,
                   check=0).stdout)
        _, _, _, px = read_png(out)
        vals = [px[y * 40 + x] for y in range(3, 17) for x in range(3, 37)]
        mean = sum(vals) / len(vals)
        outs[name] = (float(k["antialias_samples"]),
                      math.sqrt(sum((v - mean) ** 2 for v in vals) / len(vals)))
    assert outs["levels"][0] == 1, outs        # a uniform zoom-out: one level
    assert outs["supersample"][0] == 10, outs  # n = ceil(2 x 1.96 sqrt(2.7^2 - 1))
    assert outs["none"][0] == 1
    assert outs["levels"][1] < 3 and outs["supersample"][1] < 3, outs   # filtered: grey
    assert outs["none"][1] > 30, outs          # aliased stripes


def test_antialiasing_quality():
    """Against the analytic answer - a sum of sinusoids (up to 0.47 cycles per
    pixel) shrunk by s after the Gaussian of IPOL's rule, sigma = 0.8
    sqrt(s^2 - 1), i.e. each wave attenuated by exp(-2 pi^2 sigma^2 |f|^2) -
    the prefiltered levels are at least as close as the n x n supersampling
    (PSNR, dB), at every scale; without anti-aliasing, far from it."""
    d = tmpdir()
    w, h = 420, 300
    waves = [(0.05, 0.02, 40, 0.3), (0.13, -0.07, 30, 1.1), (0.27, 0.11, 25, 2.0),
             (0.41, 0.23, 20, 0.7), (-0.2, 0.33, 25, 1.7)]

    def val(x, y, sig):
        v = 128.0
        for fx, fy, a, ph in waves:
            att = math.exp(-2 * math.pi ** 2 * sig * sig * (fx * fx + fy * fy))
            v += a * att * math.cos(2 * math.pi * (fx * x + fy * y) + ph)
        return v
    src = os.path.join(d, "waves.png")
    write_png(src, w, h, [max(0, min(255, int(round(val(x, y, 0)))))
                          for y in range(h) for x in range(w)])
    # uniform zoom-outs (one level), then a projective map whose local scale
    # runs from 1.4 to 7.5 across the output (the pyramid, two levels blended)
    cases = [("s = %.1f" % s, [[1 / s, 0, 0], [0, 1 / s, 0], [0, 0, 1]],
              int(w / s) - 2, int(h / s) - 2) for s in (1.3, 2.0, 3.1, 5.0)]
    p = 0.005
    cases.append(("projective", [[1 / 1.3, 0, 0], [0, 1 / 1.3, 0], [p / 1.3, 0, 1]], 120, 110))
    for label, Hf, W, Hh in cases:
        Hm = os.path.join(d, "H.txt")
        write_matrix(Hm, Hf)
        # the inverse map and its local scale (largest singular value)
        a, c = Hf[0][0], Hf[2][0]  # Hf = [[a, 0, 0], [0, a, 0], [c, 0, 1]]

        def inv(x, y):
            z = a - c * x           # H^-1 = [[1, 0, 0], [0, 1, 0], [-c, 0, a]] / a
            return x / z, y / z

        def scale(x, y):
            e = 1e-3
            u0, v0 = inv(x, y)
            u1, v1 = inv(x + e, y)
            u2, v2 = inv(x, y + e)
            J = [[(u1 - u0) / e, (u2 - u0) / e], [(v1 - v0) / e, (v2 - v0) / e]]
            t = sum(q * q for r in J for q in r)
            det = J[0][0] * J[1][1] - J[0][1] * J[1][0]
            return math.sqrt(0.5 * t + math.sqrt(max(0.0, 0.25 * t * t - det * det)))
        ref, scales = [], []
        for y in range(Hh):
            for x in range(W):
                u, v = inv(x, y)
                ls = scale(x, y)
                ref.append(val(u, v, 0.8 * math.sqrt(max(0.0, ls * ls - 1))))
                if 8 <= x < W - 8 and 8 <= y < Hh - 8:
                    scales.append(ls)
        if label == "projective":
            label = "s = %.1f to %.1f" % (min(scales), max(scales))
        psnr, samples = {}, {}
        for name, flag in (("levels", []), ("supersample", ["--supersample"]),
                           ("none", ["--no-antialias"])):
            out = os.path.join(d, "o.png")
            k = kv(run(PROG, "--size", W, Hh, *flag, src, Hm, out, check=0).stdout)
            samples[name] = int(k["antialias_samples"])
            _, _, _, o = read_png(out)
            err = [(o[i] - ref[i]) ** 2 for i in range(len(ref))
                   if 8 <= i % W < W - 8 and 8 <= i // W < Hh - 8]
            psnr[name] = 10 * math.log10(255 ** 2 / (sum(err) / len(err)))
        print("     %s: PSNR levels %.1f (%d sample%s), supersampling %.1f, none %.1f dB" % (
            label, psnr["levels"], samples["levels"], "s" if samples["levels"] > 1 else "",
            psnr["supersample"], psnr["none"]))
        assert samples["levels"] == (2 if "to" in label else 1), (label, samples)
        assert psnr["levels"] >= psnr["supersample"] - 0.1, (label, psnr)
        assert psnr["levels"] > 40 and psnr["none"] < 30, (label, psnr)


def test_extreme_shrink_bounded():
    """H = diag(s, s, 1) with s down to 1e-6: the anti-aliasing blur is
    capped by the image's size (it took 11 s at 1e-4 and hung at 1e-6): the
    run ends, its output is valid, well inside a generous limit."""
    d = tmpdir()
    for s in (1e-4, 1e-6):
        H = os.path.join(d, "H.txt")
        with open(H, "w") as f:
            f.write("%g 0 0\n0 %g 0\n0 0 1\n" % (s, s))
        out = os.path.join(d, "o.png")
        p = epirect.spawn([os.path.join(BIN, "warp_epipolar"),
                           os.path.join(DEMO_DATA, "books", "left.png"), H, out], timeout=60)
        assert p.returncode == 0, p.stderr
        assert os.path.getsize(out) > 0


def test_reduced_output_and_reduced_source():
    """--max-pixels resamples once at the reduced size (S^-1 H, pixel centres);
    --source-size reads a reduced copy (to_png --max-pixels) as the full image
    through H R; the crosses (full-size coordinates) land where they belong."""
    d = tmpdir()
    src = make_smooth(d)
    Hm = os.path.join(d, "T.txt")
    write_matrix(Hm, [[1, 0, 0.5], [0, 1, 0.25], [0, 0, 1]])
    pts = os.path.join(d, "inl.txt")
    with open(pts, "w") as f:
        f.write("60 40 60 40\n")
    out = os.path.join(d, "small.png")
    k = kv(run(PROG, "--max-pixels", str(W * H // 4), src, Hm, out, check=0).stdout)
    assert k["output_size"] == "48 36", k
    w, h, c, px = read_png(out)
    assert (w, h, c) == (48, 36, 1)
    # the same as the full output reduced afterwards (to_png --max-pixels:
    # the same Gaussian prefilter and pixel centres); half a pixel off would
    # be 5 grey levels on this image
    full, ref = os.path.join(d, "full.png"), os.path.join(d, "ref.png")
    run(PROG, src, Hm, full, check=0)
    run("to_png", "--max-pixels", str(W * H // 4), full, ref, check=0)
    _, _, _, r = read_png(ref)
    worst = max(abs(px[y * w + x] - r[y * w + x]) for y in range(3, h - 3)
                for x in range(3, w - 3))
    assert worst <= 2, worst
    # the cross of (60, 40): full output (60.5, 40.25), reduced (30, 19.9)
    run(PROG, "--max-pixels", str(W * H // 4), "--inliers", pts, src, Hm, out, check=0)
    w, h, c, px = read_png(out)
    assert c == 3 and px[3 * (20 * w + 30) + 1] > 200 and px[3 * (20 * w + 30)] < 80
    # a reduced copy read as the full image: close to the warp of the full one
    copy = os.path.join(d, "copy.png")
    k = kv(run("to_png", "--max-pixels", str(W * H // 4), src, copy, check=0).stdout)
    assert (k["width"], k["height"], k["source_size"]) == ("48", "36", "%d %d" % (W, H))
    viacopy = os.path.join(d, "viacopy.png")
    k = kv(run(PROG, "--source-size", str(W), str(H), "--inliers", pts, copy, Hm, viacopy,
               check=0).stdout)
    assert k["output_size"] == "%d %d" % (W, H)
    w, h, c, b = read_png(viacopy)
    assert (w, h, c) == (W, H, 3)
    # the same as the copy warped by T R, R its pixels to the full image's
    # written out by hand: x = 2 (x' + 1/2) - 1/2 = 2 x' + 1/2
    TR = os.path.join(d, "TR.txt")
    write_matrix(TR, [[2, 0, 0.5 + 0.5], [0, 2, 0.5 + 0.25], [0, 0, 1]])
    byhand = os.path.join(d, "byhand.png")
    run(PROG, "--size", str(W), str(H), copy, TR, byhand, check=0)
    _, _, _, a = read_png(byhand)
    worst = max(abs(a[y * W + x] - b[3 * (y * W + x)]) for y in range(H) for x in range(W)
                if abs(x - 60) > 8 or abs(y - 40) > 8)
    assert worst <= 1, worst
    assert b[3 * (40 * W + 60) + 1] > 200 and b[3 * (40 * W + 60)] < 80  # the cross
    # --original-max-pixels: the original reduced as to_png reduces it, its
    # crosses and lines drawn at that size where they belong
    orig, ref2 = os.path.join(d, "orig.png"), os.path.join(d, "ref2.png")
    run(PROG, "--original", orig, "--original-max-pixels", W * H // 4, src, Hm,
        os.path.join(d, "o.png"), check=0)
    run("to_png", "--max-pixels", W * H // 4, src, ref2, check=0)
    w, h, c, a = read_png(orig)
    _, _, _, b = read_png(ref2)
    assert (w, h) == (48, 36) and all(a[3 * i] == b[i] for i in range(w * h))
    run(PROG, "--original", orig, "--original-max-pixels", W * H // 4, "--inliers", pts,
        "--lines", 1, src, Hm, os.path.join(d, "o.png"), check=0)
    w, h, c, a = read_png(orig)
    # the cross of (60, 40): (30.25, 20.25) in the reduced original
    assert a[3 * (20 * w + 30) + 1] > 200 and a[3 * (20 * w + 30)] < 80
    # the line: output row 36 (H / 2), input row 35.75, reduced row 17.6
    col = [a[3 * (18 * w + x):3 * (18 * w + x) + 3] for x in range(2, 20)]
    assert sum(1 for p in col if p[0] < 80 and p[1] > 170 and p[2] > 170) >= 10, col
    # refused: a copy larger than the size it claims, and a lens with a copy
    assert_error(run(PROG, "--source-size", "20", "20", copy, Hm, viacopy), PROG, 1,
                 "smaller than")
    # a lens with a copy: the full image's lens taken to the copy's pixels
    # (x' = x / 2 - 1/4: centre and radius scaled) and H S, written by hand,
    # give the same image
    lens, lens_c = os.path.join(d, "lens.txt"), os.path.join(d, "lens_c.txt")
    with open(lens, "w") as f:
        f.write("division -0.2 47.5 35.5 60\ndivision -0.2 47.5 35.5 60\n")
    with open(lens_c, "w") as f:
        f.write("division -0.2 23.5 17.5 30\ndivision -0.2 23.5 17.5 30\n")
    run(PROG, "--source-size", str(W), str(H), "--lens", lens, copy, Hm, viacopy, check=0)
    run(PROG, "--size", str(W), str(H), "--lens", lens_c, copy, TR, byhand, check=0)
    _, _, _, a = read_png(viacopy)
    _, _, _, b = read_png(byhand)
    assert max(abs(x - y) for x, y in zip(a, b)) <= 1
    for n in ("small.png", "copy.png", "full.png", "ref.png", "viacopy.png", "byhand.png",
              "orig.png", "ref2.png", "o.png", "lens.txt", "lens_c.txt"):
        os.remove(os.path.join(d, n))


def test_lens_antialiasing():
    """Through a lens (--lens), shrinking the 1-pixel stripes by 2.7: the
    levels at the local scale of distort(H^-1 q) give a nearly uniform grey,
    the same map without anti-aliasing aliases them; the lens is applied
    (the output differs from the pinhole warp's)."""
    d = tmpdir()
    w, h, src, Hm = stripes(d)
    lens = os.path.join(d, "lens.txt")
    with open(lens, "w") as f:
        r0 = math.hypot(w, h) / 2
        f.write("division -0.1 %.1f %.1f %.6f\n" % ((w - 1) / 2, (h - 1) / 2, r0) * 2)
    std = {}
    for name, flag in (("levels", ["--lens", lens]), ("none", ["--lens", lens, "--no-antialias"]),
                       ("pinhole", ["--no-antialias"])):
        out = os.path.join(d, name + ".png")
        run(PROG, "--size", 40, 20, "--interp", "bilinear", *flag, src, Hm, out, check=0)
        _, _, _, px = read_png(out)
        vals = [px[y * 40 + x] for y in range(3, 17) for x in range(3, 37)]
        mean = sum(vals) / len(vals)
        std[name] = (math.sqrt(sum((v - mean) ** 2 for v in vals) / len(vals)), bytes(px))
    assert std["levels"][0] < 4, std["levels"][0]   # filtered: grey
    assert std["none"][0] > 30, std["none"][0]      # aliased stripes
    assert std["none"][1] != std["pinhole"][1]      # the lens is applied
