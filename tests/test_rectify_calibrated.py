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


def _yaml(path, body):
    with open(path, "w") as f:
        f.write("%YAML:1.0\n---\n" + body)


def _mat(name, rows, cols, vals):
    return ("%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [ %s ]\n"
            % (name, rows, cols, ", ".join(repr(float(v)) for v in vals)))


def test_opencv_calibration_with_distortion():
    """OpenCV's stereo_calib files of the raw rig (chess-raw): corners rows
    RMS after the undistortion and the homographies <= 0.2 px and within 0.02
    px of OpenCV's stereoRectify + undistortPoints (0.12 / 0.18 px, measured
    side by side by scripts/bench_lens.py; ours 0.108 / 0.166)."""
    from testlib import shared
    c = shared("chess-raw")
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    for pair, ref in (("06", 0.121), ("01", 0.186)):
        ims = []
        for side in ("left", "right"):
            ims.append(f("%s%s.png" % (side, pair)))
            run("to_png", os.path.join(c, "%s%s.jpg" % (side, pair)), ims[-1], check=0)
        p = run(PROG, "--lens", f("L.txt"), "--matches", os.path.join(c, "corners%s.txt" % pair),
                ims[0], ims[1], os.path.join(c, "intrinsics.yml"), os.path.join(c, "extrinsics.yml"),
                f("H0.txt"), f("H1.txt"), check=0)
        k = kv(p.stdout)
        rms = float(k["rect_error_rms_px"])
        assert rms <= 0.2 and rms <= ref + 0.02, (pair, rms)
        assert open(f("L.txt")).read().startswith("opencv 535.747"), open(f("L.txt")).read()
        # rectify_metrics through the same lens file agrees
        km = kv(run("rectify_metrics", "--lens", f("L.txt"), ims[0], ims[1], f("H0.txt"),
                    f("H1.txt"), os.path.join(c, "corners%s.txt" % pair), check=0).stdout)
        assert abs(float(km["rect_error_rms_px"]) - rms) < 1e-6, (km, k)


def test_opencv_files_xml_and_bad():
    """The same calibration in OpenCV's XML; every bad file one clear line."""
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    im = f("im.png")
    write_png(im, 64, 48, [100] * (64 * 48))
    K = [500, 0, 31.5, 0, 500, 23.5, 0, 0, 1]
    D5 = [-0.2, 0.05, 0, 0, 0]
    R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
    T = [-1, 0, 0]

    def xml(path, items):
        with open(path, "w") as fh:
            fh.write('<?xml version="1.0"?>\n<opencv_storage>\n')
            for name, rows, cols, vals in items:
                fh.write('<%s type_id="opencv-matrix"><rows>%d</rows><cols>%d</cols><dt>d</dt>'
                         '<data>%s</data></%s>\n' % (name, rows, cols,
                                                     " ".join(repr(float(v)) for v in vals), name))
            fh.write("</opencv_storage>\n")
    xml(f("i.xml"), [("M1", 3, 3, K), ("D1", 1, 5, D5), ("M2", 3, 3, K), ("D2", 1, 5, D5)])
    xml(f("e.xml"), [("R", 3, 3, R), ("T", 3, 1, T)])
    out = (f("H0.txt"), f("H1.txt"))
    k = kv(run(PROG, "--lens", f("L.txt"), im, im, f("i.xml"), f("e.xml"), *out, check=0).stdout)
    assert float(k["condition_residual"]) < 1e-9, k
    assert len(open(f("L.txt")).read().splitlines()) == 2
    good_i = _mat("M1", 3, 3, K) + _mat("D1", 1, 5, D5) + _mat("M2", 3, 3, K) + _mat("D2", 1, 5, D5)
    good_e = _mat("R", 3, 3, R) + _mat("T", 3, 1, T)
    _yaml(f("e.yml"), good_e)
    cases = [
        (_mat("M1", 3, 3, K) + _mat("D1", 1, 5, D5) + _mat("M2", 3, 3, K), "no 'D2'"),
        (good_i.replace("rows: 1\n   cols: 5", "rows: 1\n   cols: 6", 1).replace(
            "0.0, 0.0, 0.0 ]", "0.0, 0.0, 0.0, 0.0 ]", 1), "6 coefficients"),
        (good_i.replace("-0.2,", ".nan,", 1), "non-finite"),
        (good_i + "image_width: 640\nimage_height: 480\n", "640x480 images"),
        ("just: text\n", "no 'M1'"),
    ]
    for body, part in cases:
        _yaml(f("i.yml"), body)
        p = run(PROG, "--lens", f("L2.txt"), im, im, f("i.yml"), f("e.yml"), *out)
        assert_error(p, PROG, 1, part)
        assert not os.path.exists(f("L2.txt")), part
    _yaml(f("i.yml"), good_i)
    p = run(PROG, im, im, f("i.yml"), f("e.yml"), *out)   # distortion without --lens
    assert p.returncode != 0 and "--lens" in p.stderr, p.stderr
    p = run(PROG, im, im, f("i.yml"), os.path.join(CB, "P2.txt"), *out)
    assert_error(p, PROG, 1, "not one of each")
    p = run(PROG, im, im, f("missing.yml"), f("e.yml"), *out)
    assert_error(p, PROG, 1, "cannot open")
