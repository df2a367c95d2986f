# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""rectify_calibrated: the chessboard pair (rows after rectification), never
mirrored, the Sport table through the command line, bad input."""
import os

from testlib import (DEMO_DATA, ROOT, apply_h, assert_error, kv, read_matrix, run,
                     tmpdir, write_png)

PROG = "rectify_calibrated"
CB = os.path.join(DEMO_DATA, "chessboard")


def test_chessboard_rows():
    d = tmpdir()
    for pair in ("01", "03"):
        H0, H1, Pn0, Pn1 = (os.path.join(d, n) for n in ("H0", "H1", "Pn0", "Pn1"))
        p = run(PROG, "--matches", os.path.join(CB, "corners%s.txt" % pair),
                os.path.join(CB, "left%s.png" % pair), os.path.join(CB, "right%s.png" % pair),
                os.path.join(CB, "P1.txt"), os.path.join(CB, "P2.txt"), H0, H1, Pn0, Pn1,
                check=0)
        k = kv(p.stdout)
        assert float(k["rect_error_rms_px"]) < 0.3, k
        # about 13 px apart before
        before = [abs(a[1] - a[3]) for a in
                  (list(map(float, l.split())) for l in open(os.path.join(CB, "corners%s.txt" % pair))
                   if l.strip() and not l.startswith("#"))]
        assert sum(v * v for v in before) / len(before) > 10 ** 2
        # not mirrored, not upside down: the axes keep their orientation
        for Hp in (H0, H1):
            H = read_matrix(Hp)
            a, b = apply_h(H, 320, 240), apply_h(H, 330, 240)
            c = apply_h(H, 320, 250)
            assert b[0] > a[0] and c[1] > a[1], (Hp, a, b, c)
        # the new cameras differ only in their fourth column
        A, B = read_matrix(Pn0), read_matrix(Pn1)
        for i in range(3):
            for j in range(3):
                assert abs(A[i][j] - B[i][j]) <= 1e-9 * (abs(A[i][j]) + 1)


SPORT = os.path.join(ROOT, "tests", "data", "sport")   # seed 001 §6.1, as printed
SPORT_PN1 = read_matrix(os.path.join(SPORT, "Pn1.txt"))


def write34(path, M):
    with open(path, "w") as f:
        for r in M:
            f.write(" ".join("%.10g" % v for v in r) + "\n")


def test_sport_table_command_line():
    d = tmpdir()
    im = os.path.join(d, "sport.png")
    write_png(im, 768, 576, [0] * (768 * 576))
    P1, P2 = os.path.join(SPORT, "Po1.txt"), os.path.join(SPORT, "Po2.txt")
    outs = [os.path.join(d, n) for n in ("T1", "T2", "Pn1", "Pn2")]
    run(PROG, "--raw", "--paper-typo", "--shift-u0", "160", im, im, P1, P2, *outs, check=0)
    Pn1 = read_matrix(outs[2])
    for i in range(3):
        for j in range(3):
            assert abs(Pn1[i][j] - SPORT_PN1[i][j]) <= 2e-3 * abs(SPORT_PN1[i][j]), (i, j)


def test_bad_input():
    d = tmpdir()
    l, r = os.path.join(CB, "left01.png"), os.path.join(CB, "right01.png")
    P1, P2 = os.path.join(CB, "P1.txt"), os.path.join(CB, "P2.txt")
    H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
    bad = os.path.join(d, "P3x3.txt")
    with open(bad, "w") as f:
        f.write("1 0 0\n0 1 0\n0 0 1\n")
    assert_error(run(PROG, l, r, bad, P2, H0, H1), PROG, 1, "P3x3.txt:1")
    assert_error(run(PROG, l, r, P1, P1, H0, H1), PROG, 1, "optical centres coincide")
    sing = os.path.join(d, "sing.txt")
    with open(sing, "w") as f:
        f.write("1 0 0 0\n2 0 0 0\n0 0 0 1\n")
    assert_error(run(PROG, l, r, sing, P2, H0, H1), PROG, 1, "singular")
    assert_error(run(PROG, l, r, P1, P2, H0, "/nonexistent/H1.txt"), PROG, 1, "cannot write")
    assert not os.path.exists(H0) and not os.path.exists(H1)
    p = run(PROG, l, r, P1, P2, H0, H1, os.path.join(d, "Pn0.txt"))
    assert p.returncode == 2 and "usage:" in p.stderr


def test_sign_conventions():
    """P and -P are the same camera: any sign of the input matrices gives an
    upright, unmirrored, rectified pair."""
    d = tmpdir()
    l, r = os.path.join(CB, "left01.png"), os.path.join(CB, "right01.png")
    P = [read_matrix(os.path.join(CB, n)) for n in ("P1.txt", "P2.txt")]
    corners = os.path.join(CB, "corners01.txt")
    for s0, s1 in ((1, 1), (-1, 1), (1, -1), (-1, -1)):
        p0, p1 = os.path.join(d, "p0.txt"), os.path.join(d, "p1.txt")
        write34(p0, [[s0 * v for v in row] for row in P[0]])
        write34(p1, [[s1 * v for v in row] for row in P[1]])
        H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
        k = kv(run(PROG, "--matches", corners, l, r, p0, p1, H0, H1, check=0).stdout)
        assert float(k["rect_error_rms_px"]) < 0.3, (s0, s1, k)
        for Hp in (H0, H1):
            H = read_matrix(Hp)
            a, b, c = apply_h(H, 320, 240), apply_h(H, 330, 240), apply_h(H, 320, 250)
            assert b[0] > a[0] and c[1] > a[1], (s0, s1, Hp)
