# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""orsa_fundamental: the IPOL reference data, outputs, and every failure."""
import math
import os
import random

from testlib import (committed_pair_matches, DEMO_DATA, apply_h, assert_error, kv, read_matches,
                     read_matrix, run, shared, tmpdir, write_png)

PROG = "orsa_fundamental"


def blank(d, name, w, h):
    """A PNG of the given size (orsa_fundamental reads only the header)."""
    p = os.path.join(d, name)
    write_png(p, w, h, [0] * (w * h))
    return p


def write_matches(path, m):
    with open(path, "w") as f:
        for x in m:
            f.write("%.6f %.6f %.6f %.6f\n" % tuple(x))


def test_carcassonne_reference():
    allm = shared("ipol-orsa", "carcassonne_all.txt")
    ref = shared("ipol-orsa", "carcassonne_inliers.txt")
    d = tmpdir()
    im0, im1 = blank(d, "a.png", 657, 427), blank(d, "b.png", 657, 427)
    F, inl = os.path.join(d, "F.txt"), os.path.join(d, "inl.txt")
    p = run(PROG, im0, im1, allm, F, inl, check=0)
    k = kv(p.stdout)
    mine = [l for l in open(inl).read().splitlines() if l.strip()]
    pub = set(l for l in open(ref).read().splitlines() if l.strip())
    assert 300 <= len(mine) <= 325, len(mine)
    assert int(k["inliers"]) == len(mine) and int(k["matches"]) == 330
    inter = sum(1 for l in mine if l in pub)
    assert inter >= 0.97 * len(mine), (inter, len(mine))
    assert 0.5 < float(k["precision_px"]) < 1.5, k
    assert float(k["log10_nfa"]) < -100
    # inliers.txt keeps the input order and the lines verbatim
    lines = [l for l in open(allm).read().splitlines() if l.strip()]
    pos = [lines.index(l) for l in mine]
    assert pos == sorted(pos)
    # F: unit Frobenius norm, rank 2, the inliers near their epipolar lines
    Fm = read_matrix(F)
    assert abs(sum(v * v for r in Fm for v in r) - 1) < 1e-9
    det = (Fm[0][0] * (Fm[1][1] * Fm[2][2] - Fm[1][2] * Fm[2][1])
           - Fm[0][1] * (Fm[1][0] * Fm[2][2] - Fm[1][2] * Fm[2][0])
           + Fm[0][2] * (Fm[1][0] * Fm[2][1] - Fm[1][1] * Fm[2][0]))
    assert abs(det) < 1e-12
    worst = 0
    for x0, y0, x1, y1 in read_matches(inl):
        l = [Fm[i][0] * x0 + Fm[i][1] * y0 + Fm[i][2] for i in range(3)]
        worst = max(worst, abs(l[0] * x1 + l[1] * y1 + l[2]) / math.hypot(l[0], l[1]))
    assert worst < 2.0, worst
    assert abs(float(k["max_error_px"]) - worst) < 0.3 or worst <= float(k["max_error_px"])
    # epipoles printed as points (carcassonne: far to the right)
    assert len(k["epipole0"].split()) == 2


def test_reproducible_and_ransac():
    d = tmpdir()
    (im0, im1), allm, _ = committed_pair_matches(d)
    n = len(open(allm).read().splitlines())
    outs = []
    for i in range(2):
        F, inl = os.path.join(d, "F%d.txt" % i), os.path.join(d, "i%d.txt" % i)
        run(PROG, im0, im1, allm, F, inl, check=0)
        outs.append(open(F).read() + open(inl).read())
    assert outs[0] == outs[1]
    F, inl = os.path.join(d, "Fr.txt"), os.path.join(d, "ir.txt")
    p = run(PROG, "--ransac", "1.5", im0, im1, allm, F, inl, check=0)
    assert 0.4 * n < int(kv(p.stdout)["inliers"]) <= n
    p = run(PROG, "--refine", im0, im1, allm, F, inl, check=0)
    assert 0.4 * n < int(kv(p.stdout)["inliers"]) <= n


def test_duplicates_removed():
    d = tmpdir()
    (im0, im1), allm, _ = committed_pair_matches(d)
    lines = open(allm).read().splitlines()
    n = len(lines)
    dup = os.path.join(d, "dup.txt")
    with open(dup, "w") as f:
        f.write("\n".join(lines + lines[:50] * 4) + "\n")
    F, inl = os.path.join(d, "F.txt"), os.path.join(d, "i.txt")
    p = run(PROG, im0, im1, dup, F, inl, check=0)
    k = kv(p.stdout)
    assert int(k["matches"]) == n + 200 and int(k["distinct_matches"]) == n, (k, n)
    assert int(k["inliers"]) <= n


def synthetic_pair(n=80, seed=1, planar=False, rotation=False):
    """Matches of a random 3-D scene seen by two cameras (or a plane, or a
    pure rotation), 640x480, exact."""
    rnd = random.Random(seed)
    f, cx, cy = 700.0, 320.0, 240.0
    a = 0.2
    R = [[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]]
    t = [0, 0, 0] if rotation else [-1.0, 0.1, 0.05]
    out = []
    while len(out) < n:
        x, y = rnd.uniform(0, 639), rnd.uniform(0, 479)
        z = 6.0 if planar else rnd.uniform(4, 10)
        X = [(x - cx) * z / f, (y - cy) * z / f, z]
        Y = [sum(R[i][j] * X[j] for j in range(3)) + t[i] for i in range(3)]
        u, v = f * Y[0] / Y[2] + cx, f * Y[1] / Y[2] + cy
        if 0 <= u <= 639 and 0 <= v <= 479:
            out.append((x, y, u, v))
    return out


def test_failures():
    d = tmpdir()
    im = blank(d, "a.png", 640, 480)
    F, inl = os.path.join(d, "F.txt"), os.path.join(d, "i.txt")

    def fails(matches_text, part, args=()):
        mp = os.path.join(d, "m.txt")
        with open(mp, "w") as f:
            f.write(matches_text)
        p = run(PROG, *args, im, im, mp, F, inl)
        assert_error(p, PROG, 1, part)
        assert not os.path.exists(F) and not os.path.exists(inl), part

    good = synthetic_pair()
    txt = lambda m: "".join("%.6f %.6f %.6f %.6f\n" % tuple(x) for x in m)
    fails(txt(good[:7]), "at least 8")
    # more matches than ORSA takes (random ones: 100,000 took 100 s): refused
    # at once, whatever they are
    import time
    rng = random.Random(3)
    t = time.time()
    fails("".join("%d %d %d %d\n" % (rng.randrange(640), rng.randrange(480), rng.randrange(640),
                                      rng.randrange(480)) for _ in range(100000)),
          "more than 20000")
    assert time.time() - t < 5
    fails(txt(good[:6] + good[:6]), "distinct")
    fails(txt(good[:20]) + "1 2 nan 4\n", "m.txt:21")
    fails(txt(good[:20]) + "1 2 3\n", "m.txt:21")
    fails(txt(good[:20]) + "700 2 3 4\n", "outside the images")
    fails(txt(good[:20]) + "-3 2 3 4\n", "m.txt:21: match outside")
    rnd = random.Random(5)
    noise = [(rnd.uniform(0, 639), rnd.uniform(0, 479), rnd.uniform(0, 639),
              rnd.uniform(0, 479)) for _ in range(100)]
    fails(txt(noise), "no meaningful fundamental matrix (best log10 NFA =")
    same = [(x, y, x, y) for x, y, _, _ in good]
    fails(txt(same), "degenerate configuration")
    line = [(10 + 5 * i, 20 + 3 * i, 30 + 4 * i, 40 + 2 * i) for i in range(40)]
    fails(txt(line), "on a line")
    fails(txt(synthetic_pair(planar=True)), "planar scene or pure rotation")
    fails(txt(synthetic_pair(rotation=True)), "planar scene or pure rotation")
    # the same non-degenerate data passes
    mp = os.path.join(d, "ok.txt")
    with open(mp, "w") as f:
        f.write(txt(good))
    p = run(PROG, im, im, mp, F, inl, check=0)
    assert int(kv(p.stdout)["inliers"]) >= 76
    os.remove(F)
    os.remove(inl)
    # bad images, unwritable outputs
    p = run(PROG, os.path.join(d, "missing.png"), im, mp, F, inl)
    assert_error(p, PROG, 1, "cannot open")
    p = run(PROG, im, im, mp, "/nonexistent/F.txt", inl)
    assert_error(p, PROG, 1, "cannot write")
    assert not os.path.exists(inl)
    p = run(PROG, im, im, mp, F, "/nonexistent/i.txt")
    assert_error(p, PROG, 1, "cannot write")
    assert not os.path.exists(F)
    p = run(PROG, "--iterations", "0", im, im, mp, F, inl)
    assert p.returncode == 2 and "usage:" in p.stderr


def test_books_default_pair():
    """The embedded pair: two planes (books), F weakly determined."""
    d = tmpdir()
    l, r = (os.path.join(DEMO_DATA, "books", n) for n in ("left.png", "right.png"))
    m = os.path.join(d, "m.txt")
    run("sift_match", "--ratio", "0.8", l, r, m, check=0)
    F, inl = os.path.join(d, "F.txt"), os.path.join(d, "i.txt")
    p = run(PROG, l, r, m, F, inl, check=0)
    k = kv(p.stdout)
    assert int(k["inliers"]) >= 80, k
    assert float(k["homography_fraction"]) < 0.9
    # epipoles outside the images (right of image 0, left of image 1)
    e0 = [float(v) for v in k["epipole0"].split()]
    e1 = [float(v) for v in k["epipole1"].split()]
    assert e0[0] > 612 and e1[0] < 0, k
    # the demo's answer does not depend on the seed: with its settings (the
    # lens search), at least 95% of seeds keep epipole 1 outside image 1, so
    # that the homography methods run (measured: 200 of seeds 1-200)
    outside = 0
    for seed in range(1, 41):
        k = kv(run(PROG, "--seed", seed, "--distortion", "auto", "--lens",
                   os.path.join(d, "lens.txt"), l, r, m, F, inl,
                   check=0).stdout)
        x, y = (float(v) for v in k["epipole1"].split())
        outside += not (-0.5 <= x <= 611.5 and -0.5 <= y <= 458.5)
    assert outside >= 38, outside


def test_gt_warped_seeds_svd_converges():
    """The one-sided Jacobi SVD of the 8-point refit once cycled forever at
    rounding level on ordinary data (moto_dev, default seed; moto at ratio
    0.8 seed 17; cones at 0.8 seed 40): "SVD did not converge"."""
    d = tmpdir()
    for pair, ratio, seeds in (("moto_dev", 0.6, [None, 1, 2]), ("moto_dev", 0.8, [17]),
                               ("cones_dev", 0.8, [40])):
        im0, im1 = shared("gt-warped", pair, "im0.png"), shared("gt-warped", pair, "im1.png")
        m = os.path.join(d, "m.txt")
        run("sift_match", "--ratio", ratio, im0, im1, m, check=0)
        for seed in seeds:
            opt = [] if seed is None else ["--seed", seed]
            p = run("orsa_fundamental", *opt, im0, im1, m, os.path.join(d, "F.txt"),
                    os.path.join(d, "i.txt"))
            assert p.returncode == 0, (pair, ratio, seed, p.stderr)
            assert int(kv(p.stdout)["inliers"]) > 100, (pair, ratio, seed, p.stdout)


def test_final_local_optimisation_never_worse():
    """The run ends on the best model its inliers reach: over seeds 1-8 on a
    real pair (chess-raw 06, committed), log10_nfa (after the final local
    optimisation) <= sampled_log10_nfa (when the sampling ended), strictly
    lower for some seed, and the median over the seeds no worse than the
    exhaustive schedule's minus two orders of magnitude."""
    d = tmpdir()
    (im0, im1), allm, _ = committed_pair_matches(d)
    n = len(open(allm).read().splitlines())
    F, inl = os.path.join(d, "F.txt"), os.path.join(d, "inl.txt")
    after, exh, improved = [], [], 0
    for seed in range(1, 9):
        k = kv(run(PROG, "--seed", seed, im0, im1, allm, F, inl, check=0).stdout)
        a, b = float(k["log10_nfa"]), float(k["sampled_log10_nfa"])
        assert a <= b, (seed, a, b)
        improved += a < b
        after.append(a)
        k = kv(run(PROG, "--schedule", "exhaustive", "--seed", seed, im0, im1, allm, F, inl,
                   check=0).stdout)
        exh.append(float(k["log10_nfa"]))
        assert int(k["inliers"]) >= 0.4 * n, k
    assert improved >= 1, after
    after.sort()
    exh.sort()
    assert after[4] <= exh[4] + 2, (after, exh)


def test_uncertainty_against_the_corrected_truth():
    """rows_uncertainty_px (the first-order covariance of F, er_fund_robust.h)
    within a factor 2 of the dense rows error after Loop-Zhang, on both
    gt-warped pairs, seeds 1-4, the demo's settings.  The truth is corrected
    first: its source pairs are vertically misaligned (scripts/truth.py
    measures the affine field photometrically; measured c0 = -0.084 / -0.057
    px), an error of the truth larger than F's own on cones, which the
    uncorrected error would attribute to F (cones / moto: raw 0.074-0.078 /
    0.048-0.051 px, corrected 0.023-0.027 / 0.047-0.057; predicted
    0.022-0.027 / 0.035-0.039)."""
    import json
    from epirect import truth

    def rows_rms(H0, H1, g):
        return math.sqrt(sum((apply_h(H0, a, b)[1] - apply_h(H1, c, e)[1]) ** 2
                             for a, b, c, e in g) / len(g))
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    for pair in ("cones_dev", "moto_dev"):
        T = json.load(open(shared("gt-warped", pair, "truth.json")))
        gt = read_matches(shared("gt-warped", pair, "gt_matches.txt"))
        im0, im1 = shared("gt-warped", pair, "im0.png"), shared("gt-warped", pair, "im1.png")
        c = truth.source_field(im0, im1, gt, T["G1"], max_points=len(gt))
        assert abs(c[0]) > 0.03, (pair, c)  # the truth's own error, the reason to correct
        gc = truth.corrected(gt, T["G1"], c, T["w"], T["h"])
        run("sift_match", im0, im1, f("m.txt"))
        for seed in (1, 2, 3, 4):
            k = kv(run(PROG, "--distortion", "auto", "--lens", f("l.txt"), "--seed", seed, im0, im1,
                       f("m.txt"), f("F.txt"), f("i.txt")).stdout)
            run("rectify_loop_zhang", im0, im1, f("F.txt"), f("i.txt"), f("H0.txt"), f("H1.txt"))
            H0, H1 = read_matrix(f("H0.txt")), read_matrix(f("H1.txt"))
            raw, e = rows_rms(H0, H1, gt), rows_rms(H0, H1, gc)
            u = float(k["rows_uncertainty_px"])
            assert 0.5 < u / e < 2, (pair, seed, "predicted", u, "measured", e, "raw", raw)


def test_continued_schedule_escapes_a_wrong_basin():
    """The published schedule samples only among the inliers of its first
    meaningful model: on chess-raw 01 (committed; ratio 0.8) seeds 1, 3 and
    42 end on a chessboard-plane basin (log10 NFA -251 to -263, epipole
    inside image 0) where the other seeds and the exhaustive schedule reach
    -332 to -345 (epipoles far outside, the rig being nearly rectified).
    The continued schedule (the default) escapes it: every seed within 15
    orders of the exhaustive run, epipole 0 outside image 0, at most 4000
    samples."""
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    png = []
    for side in ("left", "right"):
        png.append(f(side + ".png"))
        run("to_png", shared("chess-raw", side + "01.jpg"), png[-1])
    run("sift_match", "--ratio", 0.8, *png, f("m.txt"))
    nfa = lambda k: float(k["log10_nfa"])  # noqa: E731
    exh = nfa(kv(run(PROG, "--schedule", "exhaustive", *png, f("m.txt"), f("F.txt"),
                     f("i.txt")).stdout))
    trapped = 0
    for seed in (1, 3, 42):
        k = kv(run(PROG, "--schedule", "ipol", "--seed", seed, *png, f("m.txt"), f("F.txt"),
                   f("i.txt")).stdout)
        trapped += nfa(k) > exh + 50
        k = kv(run(PROG, "--seed", seed, *png, f("m.txt"), f("F.txt"), f("i.txt")).stdout)
        assert nfa(k) <= exh + 15, (seed, k["log10_nfa"], exh)
        assert int(k["iterations"]) <= 4000, k["iterations"]
        x, y = (float(v) for v in k["epipole0"].split())
        assert not (0 <= x <= 640 and 0 <= y <= 480), (seed, x, y)
    assert trapped >= 1, "the published schedule no longer shows the trap: update the test"
