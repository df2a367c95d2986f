# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""sift_match: accuracy on a synthetic pair with a known homography, the
default pair, determinism, and every bad input."""
import filecmp
import math
import os

from testlib import (DEMO_DATA, apply_h, assert_error, kv, read_matches, run,
                     tmpdir, write_png)

LEFT = os.path.join(DEMO_DATA, "books", "left.png")
RIGHT = os.path.join(DEMO_DATA, "books", "right.png")


def similarity(angle_deg, scale, cx, cy, tx, ty):
    """Rotation by angle and scale about (cx, cy), then translation."""
    a = math.radians(angle_deg)
    c, s = scale * math.cos(a), scale * math.sin(a)
    return [[c, -s, cx + tx - c * cx + s * cy],
            [s, c, cy + ty - s * cx - c * cy],
            [0.0, 0.0, 1.0]]


def agreement(m, H, tol):
    """Matches within tol px of H (count), and the median shift of those."""
    good, dx, dy = 0, [], []
    for x0, y0, x1, y1 in m:
        u, v = apply_h(H, x0, y0)
        if math.hypot(u - x1, v - y1) <= tol:
            good += 1
            dx.append(x1 - u)
            dy.append(y1 - v)
    return good, sorted(dx)[len(dx) // 2], sorted(dy)[len(dy) // 2]


def test_synthetic_homography():
    d = tmpdir()
    H = similarity(10, 0.9, 306, 229.5, 3.3, -2.7)
    warped = os.path.join(d, "warped.png")
    run("tool_warp", LEFT, warped, 612, 459, *[v for r in H for v in r], check=0)
    out = os.path.join(d, "m.txt")
    p = run("sift_match", LEFT, warped, out, check=0)
    m = read_matches(out)
    assert int(kv(p.stdout)["matches"]) == len(m)
    assert len(m) >= 50, "only %d matches" % len(m)
    good, mx, my = agreement(m, H, 1.0)
    assert good >= 0.95 * len(m), "%d of %d within 1 px" % (good, len(m))
    # the pixel-centre convention: no systematic shift (a half-pixel slip
    # between OpenCV's keypoints and the warp would show here)
    assert abs(mx) < 0.15 and abs(my) < 0.15, (mx, my)


def test_keypoints_about_pixel_centres():
    """SIFT's keypoints (--subpixel none) where the features are: OpenCV
    before 4.8 doubles the image by resize(INTER_LINEAR), whose pixel u
    samples u/2 - 1/4, and reports u/2, so every keypoint of both images
    lies 0.25 px right of and below its feature.  Under a translation the
    shift cancels; under a scale change A it leaves x1 - H x0 = (I - A) d,
    a rows bias that F absorbs (0.03-0.04 px of dense error on gt-warped).
    The common shift d, solved from the median residual under scales 1.3 and
    0.8 (measured: 0.245 px before the correction, under 0.01 after)."""
    d = tmpdir()
    for angle, scale in ((30, 1.3), (-50, 0.8)):
        H = similarity(angle, scale, 306, 229.5, 1.7, -0.6)
        warped = os.path.join(d, "warped.png")
        run("tool_warp", LEFT, warped, 612, 459, *[v for r in H for v in r], check=0)
        out = os.path.join(d, "m.txt")
        run("sift_match", "--ratio", "0.8", "--subpixel", "none", LEFT, warped, out, check=0)
        _, ex, ey = agreement(read_matches(out), H, 1.5)
        # (I - A) d = e, A = H's linear part
        a, b, c, e = 1 - H[0][0], -H[0][1], -H[1][0], 1 - H[1][1]
        det = a * e - b * c
        dx, dy = (e * ex - b * ey) / det, (a * ey - c * ex) / det
        assert abs(dx) < 0.08 and abs(dy) < 0.08, (angle, scale, dx, dy)


def median_error(m, H):
    """Median distance of x1 to H x0 over the matches (those within 3 px)."""
    e = sorted(math.hypot(u - x1, v - y1) for (u, v), x1, y1 in
               ((apply_h(H, r[0], r[1]), r[2], r[3]) for r in m))
    e = [x for x in e if x < 3]
    return e[len(e) // 2], len(e)


def test_subpixel_refinement_closer_to_truth():
    """--subpixel affine (the default) brings x1 closer to the true
    correspondence than SIFT's keypoint: rotations of both signs (the frame
    of OpenCV's angles) and a scale change, measured against the homography
    (medians: 0.151 px against 0.051 at 30 degrees, scale 1.3; 0.113 against
    0.052 at -50 degrees, scale 0.8)."""
    d = tmpdir()
    for angle, scale in ((30, 1.3), (-50, 0.8)):
        H = similarity(angle, scale, 306, 229.5, 1.7, -0.6)
        warped = os.path.join(d, "warped.png")
        run("tool_warp", LEFT, warped, 612, 459, *[v for r in H for v in r], check=0)
        err = {}
        for mode in ("none", "affine"):
            out = os.path.join(d, "m_%s.txt" % mode)
            p = run("sift_match", "--ratio", "0.8", "--subpixel", mode, LEFT, warped, out, check=0)
            err[mode] = median_error(read_matches(out), H)
            if mode == "affine":
                k = kv(p.stdout)
                assert int(k["refined"]) == len(read_matches(out)), k
                # few matches rejected on a clean synthetic pair
                assert int(k["rejected"]) <= 0.1 * (int(k["refined"]) + int(k["rejected"])), k
        (e0, n0), (e1, n1) = err["none"], err["affine"]
        assert n1 >= 0.9 * n0, (angle, err)
        assert e1 < 0.08 and e1 < e0 / 2, (angle, err)


def test_default_pair():
    d = tmpdir()
    out = os.path.join(d, "m.txt")
    p = run("sift_match", LEFT, RIGHT, out, check=0)
    k = kv(p.stdout)
    assert int(k["keypoints0"]) > 300 and int(k["keypoints1"]) > 300, k
    assert len(read_matches(out)) >= 50, k
    assert int(k["matches"]) == len(read_matches(out))


def test_ratio_mutual_options():
    d = tmpdir()
    a, b, c = (os.path.join(d, n) for n in ("a.txt", "b.txt", "c.txt"))
    run("sift_match", "--ratio", "0.8", LEFT, RIGHT, a, check=0)
    run("sift_match", "--ratio=0.8", "--mutual", LEFT, RIGHT, b, check=0)
    run("sift_match", "--ratio", "0.8", "--max-features", "200", LEFT, RIGHT, c,
        check=0)
    na, nb, nc = (len(read_matches(x)) for x in (a, b, c))
    assert na > 60 and nb <= na and set(read_matches(b)) <= set(read_matches(a))
    assert nc < na


def test_deterministic():
    d = tmpdir()
    a, b = os.path.join(d, "a.txt"), os.path.join(d, "b.txt")
    run("sift_match", LEFT, RIGHT, a, check=0)
    run("sift_match", LEFT, RIGHT, b, check=0)
    assert filecmp.cmp(a, b, shallow=False)


def test_different_sizes():
    d = tmpdir()
    small = os.path.join(d, "small.png")
    run("tool_warp", RIGHT, small, 400, 300, 1, 0, -50, 0, 1, -40, 0, 0, 1, check=0)
    out = os.path.join(d, "m.txt")
    run("sift_match", LEFT, small, out, check=0)
    assert len(read_matches(out)) >= 20


def test_bad_inputs():
    d = tmpdir()
    out = os.path.join(d, "m.txt")
    notpng = os.path.join(d, "x.png")
    with open(notpng, "w") as f:
        f.write("not an image\n")
    trunc = os.path.join(d, "t.png")
    with open(LEFT, "rb") as f:
        data = f.read()
    with open(trunc, "wb") as f:
        f.write(data[:len(data) // 3])
    huge = os.path.join(d, "huge.png")
    write_png(huge, 4, 4, [0] * 16, declared=(50000, 50000))
    zero = os.path.join(d, "zero.png")
    write_png(zero, 4, 4, [0] * 16, declared=(0, 4))
    empty = os.path.join(d, "empty.png")
    open(empty, "w").close()
    cases = [
        (os.path.join(d, "missing.png"), "cannot open"),
        (notpng, "not a PNG"),
        (empty, "not a PNG"),
        (trunc, "truncated"),
        (huge, "too large"),
        (zero, "invalid"),
    ]
    for bad, part in cases:
        p = run("sift_match", bad, RIGHT, out)
        assert_error(p, "sift_match", 1, part)
        assert not os.path.exists(out)
    p = run("sift_match", LEFT, RIGHT, "/nonexistent_dir/m.txt")
    assert_error(p, "sift_match", 1, "cannot write")
    ro = os.path.join(d, "ro")
    os.mkdir(ro)
    os.chmod(ro, 0o500)
    if os.geteuid() != 0:  # root writes anywhere
        p = run("sift_match", LEFT, RIGHT, os.path.join(ro, "m.txt"))
        assert_error(p, "sift_match", 1, "cannot write")
    assert os.listdir(d).count("m.txt") == 0
    # usage errors: exit 2 with the usage
    for args in ([LEFT, RIGHT], ["--ratio", "2", LEFT, RIGHT, out],
                 ["--ratio", "abc", LEFT, RIGHT, out], ["--bogus", LEFT, RIGHT, out],
                 ["--max-features", "-3", LEFT, RIGHT, out]):
        p = run("sift_match", *args)
        assert p.returncode == 2, (args, p.returncode)
        assert p.stderr.startswith("sift_match: ") and "usage:" in p.stderr
        assert not os.path.exists(out)
    p = run("sift_match", "--help")
    assert p.returncode == 0 and "--ratio" in p.stdout and "(default 0.8)" in p.stdout


def mat_mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def test_max_pixels_reduced_matching():
    """--max-pixels: matches found on reduced copies, taken back to the full
    images (x = (x' + 0.5) s - 0.5): image 0 upsampled 2x and reduced back,
    image 1 at its own size: the matches obey the composed homography with no
    systematic shift (x = x' s would shift image 0 by half a pixel)."""
    d = tmpdir()
    S = [[2.0, 0, 0.5], [0, 2.0, 0.5], [0, 0, 1.0]]        # 2x zoom, pixel centres
    H = similarity(10, 0.9, 306, 229.5, 3.3, -2.7)
    Si = [[0.5, 0, -0.25], [0, 0.5, -0.25], [0, 0, 1.0]]
    big0, big1 = os.path.join(d, "b0.png"), os.path.join(d, "b1.png")
    run("tool_warp", LEFT, big0, 1224, 918, *[v for r in S for v in r], check=0)
    run("tool_warp", LEFT, big1, 612, 459, *[v for r in H for v in r], check=0)
    Hbig = mat_mul(H, Si)
    out = os.path.join(d, "m.txt")
    p = run("sift_match", "--max-pixels", 612 * 459, big0, big1, out, check=0)
    k = kv(p.stdout)
    assert k["matched_size0"] == "612 459" and k["matched_size1"] == "612 459", k
    m = read_matches(out)
    assert len(m) >= 50, k
    assert max(x for x, _, _, _ in m) > 700, "coordinates not taken back to the full image"
    good, mx, my = agreement(m, Hbig, 2.0)
    assert good >= 0.95 * len(m), "%d of %d within 2 px" % (good, len(m))
    assert abs(mx) < 0.2 and abs(my) < 0.2, (mx, my)
    # a budget above the images' size changes nothing
    full = os.path.join(d, "full.txt")
    run("sift_match", LEFT, RIGHT, full, check=0)
    same = os.path.join(d, "same.txt")
    run("sift_match", "--max-pixels", 1e7, LEFT, RIGHT, same, check=0)
    assert filecmp.cmp(full, same, shallow=False)


def test_flann_agrees_with_exhaustive():
    """FLANN (kd-trees) finds >= 97% of the exhaustive matches at its default
    64 checks, >= 99% at 256 (ratio test unchanged), on the test pairs."""
    from testlib import SHARED
    pairs = [(LEFT, RIGHT)]
    for p in ("cones_dev", "moto_dev"):
        g = os.path.join(SHARED, "gt-warped", p)
        if os.path.isdir(g):
            pairs.append((os.path.join(g, "im0.png"), os.path.join(g, "im1.png")))
    d = tmpdir()
    for a, b in pairs:
        for checks, agree in ((None, 0.97), (256, 0.99)):
            out = {}
            for m in ("exact", "flann"):
                f = os.path.join(d, m + ".txt")
                k = kv(run("sift_match", "--matcher", m, "--ratio", 0.8, *(
                    ("--flann-checks", checks) if checks else ()), a, b, f, check=0).stdout)
                assert k["matcher"] == m
                out[m] = set(read_matches(f))
            same = len(out["exact"] & out["flann"]) / len(out["exact"])
            assert same >= agree, (a, checks, same, len(out["exact"]), len(out["flann"]))
            assert abs(len(out["flann"]) - len(out["exact"])) <= 0.03 * len(out["exact"])
    # auto: exhaustive below 5000 keypoints
    k = kv(run("sift_match", LEFT, RIGHT, os.path.join(d, "a.txt"), check=0).stdout)
    assert k["matcher"] == "exact"


def test_guided_matching_along_epipolar_lines():
    """--guided F.txt: every match lies within --band of its epipolar line
    (x1^T F x0 = 0), on reduced copies too (F carried to their pixels); a
    bad F file is one clear line."""
    from testlib import read_matrix
    d = tmpdir()
    m, F, inl = (os.path.join(d, n) for n in ("m.txt", "F.txt", "i.txt"))
    run("sift_match", LEFT, RIGHT, m, check=0)
    run("orsa_fundamental", LEFT, RIGHT, m, F, inl, check=0)
    Fm = read_matrix(F)
    for extra in ([], ["--max-pixels", 150000]):
        g = os.path.join(d, "g.txt")
        k = kv(run("sift_match", "--guided", F, "--band", 2, "--subpixel", "none", *extra, LEFT,
                   RIGHT, g, check=0).stdout)
        assert k["matcher"] == "guided", k
        got = read_matches(g)
        assert len(got) >= 50, k
        for x0, y0, x1, y1 in got:
            l = [Fm[r][0] * x0 + Fm[r][1] * y0 + Fm[r][2] for r in range(3)]
            dist = abs(l[0] * x1 + l[1] * y1 + l[2]) / math.hypot(l[0], l[1])
            assert dist <= 2 * (2.1 if extra else 1.001), (extra, dist)
    bad = os.path.join(d, "bad.txt")
    with open(bad, "w") as f:
        f.write("1 2\n")
    assert_error(run("sift_match", "--guided", bad, LEFT, RIGHT, os.path.join(d, "x.txt")),
                 "sift_match", 1, "bad.txt")
