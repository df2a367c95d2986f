# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""rectify_points: forward then --inverse is the identity (with and without
a lens, both models); forward through a calibration's lens and H gives
the rows rectify_metrics measures; bad inputs."""
import math
import os

from testlib import (assert_error, kv, run, shared, tmpdir, write_matrix)

PROG = "rectify_points"


def read_points(path):
    return [tuple(map(float, l.split())) for l in open(path) if l.strip()]


def test_round_trip():
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    H = [[1.02, 0.03, -5], [-0.01, 0.98, 7], [2e-5, -1e-5, 1]]
    write_matrix(f("H.txt"), H)
    pts = [(x, y) for x in (-0.5, 10.25, 320, 639.5) for y in (-0.5, 100.75, 479.5)]
    with open(f("p.txt"), "w") as fh:
        fh.write("# corners and inner points\n")
        fh.writelines("%r %r\n" % p for p in pts)
    with open(f("L.txt"), "w") as fh:
        fh.write("division -0.2 319.5 239.5 400\n"
                 "opencv 535.7 535.6 342.3 235.0 5 -0.26 -0.05 0.0018 -0.0003 0.24\n")
    for lens in ([], ["--lens", f("L.txt"), "--side", "0"], ["--lens", f("L.txt"), "--side", "1"]):
        k = kv(run(PROG, *lens, f("H.txt"), f("p.txt"), f("q.txt"), check=0).stdout)
        assert int(k["points"]) == len(pts)
        run(PROG, *lens, "--inverse", f("H.txt"), f("q.txt"), f("b.txt"), check=0)
        back = read_points(f("b.txt"))
        for p, b in zip(pts, back):
            assert math.hypot(p[0] - b[0], p[1] - b[1]) < 1e-6, (lens, p, b)
        q = read_points(f("q.txt"))
        if lens:  # the lens moves the points before H
            plain = []
            for x, y in pts:
                w = H[2][0] * x + H[2][1] * y + H[2][2]
                plain.append(((H[0][0] * x + H[0][1] * y + H[0][2]) / w,
                              (H[1][0] * x + H[1][1] * y + H[1][2]) / w))
            assert max(math.hypot(a[0] - c[0], a[1] - c[1]) for a, c in zip(q, plain)) > 5


def test_agrees_with_the_metrics():
    """The calibrated raw rig: the corners carried by rectify_points (each
    image by its lens and H) give the rows error rectify_metrics prints."""
    c = shared("chess-raw")
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    ims = []
    for side in ("left", "right"):
        ims.append(f("%s.png" % side))
        run("to_png", os.path.join(c, "%s06.jpg" % side), ims[-1], check=0)
    run("rectify_calibrated", "--lens", f("L.txt"), ims[0], ims[1],
        os.path.join(c, "intrinsics.yml"), os.path.join(c, "extrinsics.yml"),
        f("H0.txt"), f("H1.txt"), check=0)
    corners = [tuple(map(float, l.split())) for l in open(os.path.join(c, "corners06.txt"))
               if l.strip() and not l.startswith("#")]
    for k in (0, 1):
        with open(f("p%d.txt" % k), "w") as fh:
            fh.writelines("%r %r\n" % (p[2 * k], p[2 * k + 1]) for p in corners)
        run(PROG, "--lens", f("L.txt"), "--side", k, f("H%d.txt" % k), f("p%d.txt" % k),
            f("q%d.txt" % k), check=0)
    q0, q1 = read_points(f("q0.txt")), read_points(f("q1.txt"))
    rms = math.sqrt(sum((a[1] - b[1]) ** 2 for a, b in zip(q0, q1)) / len(q0))
    km = kv(run("rectify_metrics", "--lens", f("L.txt"), ims[0], ims[1], f("H0.txt"),
                f("H1.txt"), os.path.join(c, "corners06.txt"), check=0).stdout)
    assert abs(rms - float(km["rect_error_rms_px"])) < 1e-5, (rms, km)
    assert rms < 0.2, rms


def test_bad_input():
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    write_matrix(f("H.txt"), [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    write_matrix(f("S.txt"), [[1, 0, 0], [2, 0, 0], [0, 0, 1]])
    write_matrix(f("P.txt"), [[1, 0, 0], [0, 1, 0], [0.01, 0, 1]])  # line at infinity x = -100
    with open(f("p.txt"), "w") as fh:
        fh.write("1 2\n3\n")
    with open(f("inf.txt"), "w") as fh:
        fh.write("1 2\n-100 5\n")
    with open(f("ok.txt"), "w") as fh:
        fh.write("1 2\n")
    with open(f("L.txt"), "w") as fh:
        fh.write("division -0.2 1 1 1\n")
    out = f("q.txt")
    for args, part in (((f("H.txt"), f("p.txt"), out), "expected 2 numbers"),
                       ((f("S.txt"), f("ok.txt"), out), "singular"),
                       ((f("P.txt"), f("inf.txt"), out), "inf.txt:2"),
                       ((f("H.txt"), f("missing.txt"), out), "cannot open"),
                       (("--lens", f("L.txt"), f("H.txt"), f("ok.txt"), out), "2 expected")):
        p = run(PROG, *args)
        assert_error(p, PROG, 1, part)
        assert not os.path.exists(out), part
