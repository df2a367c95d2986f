# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""rectify_metrics, compose_pair, fit_fundamental: results and bad input."""
import os

from testlib import (committed_pair_matches, DEMO_DATA, assert_error, kv, read_matrix, read_png, run,
                     shared, tmpdir, write_matrix)

LEFT = os.path.join(DEMO_DATA, "books", "left.png")
RIGHT = os.path.join(DEMO_DATA, "books", "right.png")


def test_rectify_metrics_identity_and_bad_input():
    d = tmpdir()
    I = os.path.join(d, "I.txt")
    write_matrix(I, [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    m = os.path.join(d, "m.txt")
    with open(m, "w") as f:
        f.write("10 20 30 20\n100 200 50 203\n")
    k = kv(run("rectify_metrics", LEFT, RIGHT, I, I, m, check=0).stdout)
    # the identity: no distortion; errors |dy| = 0 and 3
    assert k["orthogonality_deg"] == "90 90" and k["aspect_ratio"] == "1 1"
    assert k["area_ratio"] == "1 1" and k["projective_distortion"] == "0 0"
    assert k["area_term"] == "0 0"
    assert float(k["rect_error_max_px"]) == 3 and float(k["rect_error_mean_px"]) == 1.5
    assert float(k["disparity_raw_min"]) == -50 and float(k["disparity_raw_max"]) == 20
    assert k["midline_length_ratio"] == "1 1"
    # robust: the 0.5th-99.5th percentiles widened by 3.5% of their width + 2 px
    lo, hi = -50 + 0.005 * 70, 20 - 0.005 * 70
    margin = 0.035 * (hi - lo) + 2
    assert abs(float(k["disparity_min"]) - (lo - margin)) < 1e-4, k
    assert abs(float(k["disparity_max"]) - (hi + margin)) < 1e-4, k
    assert k["disparity_inside_fraction"] == "1"
    sing = os.path.join(d, "S.txt")
    write_matrix(sing, [[1, 2, 3], [2, 4, 6], [0, 0, 1]])
    assert_error(run("rectify_metrics", LEFT, RIGHT, sing, I, m), "rectify_metrics", 1, "singular")
    inf = os.path.join(d, "Inf.txt")
    write_matrix(inf, [[1, 0, 1], [0, 1, 0], [1, 1, 0]])  # sends the corner (0, 0) to infinity
    assert_error(run("rectify_metrics", LEFT, RIGHT, inf, I, m), "rectify_metrics", 1, "infinity")
    assert_error(run("rectify_metrics", LEFT, RIGHT, I, I, os.path.join(d, "none.txt")),
                 "rectify_metrics", 1, "cannot open")
    p = run("rectify_metrics", LEFT, RIGHT, I, I)
    assert p.returncode == 2 and "usage:" in p.stderr


def test_compose_pair():
    d = tmpdir()
    out = os.path.join(d, "c.png")
    k = kv(run("compose_pair", "--lines", 5, "--gap", 10, LEFT,
               os.path.join(DEMO_DATA, "chessboard", "left01.png"), out, check=0).stdout)
    assert k["output_size"] == "%d %d" % (612 + 10 + 640, 480)
    w, h, c, px = read_png(out)
    assert (w, h, c) == (1262, 480, 3)
    # the gap is black outside the lines, line 0 (cyan) crosses it at y = 48
    assert px[3 * (5 * w + 615):3 * (5 * w + 615) + 3] == bytearray(3)
    assert px[3 * (48 * w + 615) + 1] > 150 and px[3 * (48 * w + 615)] < 100
    assert_error(run("compose_pair", LEFT, os.path.join(d, "no.png"), out), "compose_pair", 1,
                 "cannot open")
    assert_error(run("compose_pair", LEFT, RIGHT, "/nonexistent/c.png"), "compose_pair", 1,
                 "cannot write")


def test_compose_pair_matches():
    """Crosses at both points of each match, at the reduced scale too:
    inliers green, other matches red."""
    d = tmpdir()
    m, inl, out = (os.path.join(d, n) for n in ("m.txt", "i.txt", "c.png"))
    with open(m, "w") as f:
        f.write("100 50 200 80\n300 150 400 250\n")
    with open(inl, "w") as f:
        f.write("100 50 200 80\n")
    for max_pixels in (0, 612 * 2 * 459 / 4):
        k = kv(run("compose_pair", "--gap", 0, "--matches", m, "--inliers", inl,
                   "--max-pixels", max_pixels, LEFT, RIGHT, out, check=0).stdout)
        w, h, c, px = read_png(out)
        s = 612.0 / (w // 2)  # the reduction factor
        assert s == 1 if max_pixels == 0 else abs(s - 2) < 0.05, (s, w)

        def at(x, y, side):
            j = int(round(side * w // 2 + (x + 0.5) / s - 0.5))
            i = int(round((y + 0.5) / s - 0.5))
            return "".join("+" if v > 150 else "-" if v < 50 else "?"
                           for v in px[3 * (i * w + j):3 * (i * w + j) + 3])
        # (anti-aliased at a fractional centre)
        assert at(100, 50, 0) == at(200, 80, 1) == "-+-", max_pixels
        assert at(300, 150, 0) == at(400, 250, 1) == "+--", max_pixels
    assert_error(run("compose_pair", "--matches", os.path.join(d, "none.txt"), LEFT, RIGHT,
                     out), "compose_pair", 1, "cannot open")


def test_fit_fundamental():
    d = tmpdir()
    _, _, inl = committed_pair_matches(d)
    F = os.path.join(d, "F.txt")
    a = float(kv(run("fit_fundamental", inl, F, check=0).stdout)["rms_error_px"])
    b = float(kv(run("fit_fundamental", "--no-normalization", inl, F, check=0).stdout)
              ["rms_error_px"])
    assert a < 0.5 and a < b, (a, b)
    assert len(read_matrix(F)) == 3
    few = os.path.join(d, "few.txt")
    with open(few, "w") as f:
        f.write("".join(open(inl).readlines()[:7]))
    assert_error(run("fit_fundamental", few, F), "fit_fundamental", 1, "at least 8")
