# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The tools downstream of a rectifier read the rectification file (--rect)
and give what they give with its parts passed by hand: warp_epipolar (H,
lens, canvas), rectify_points, rectify_metrics (2 arguments), disparity (5
arguments: the sizes and the canvas too), compose_pair --rect (the
inliers drawn where the rectification takes them); an image that is not the
file's, a missing --side, --lens beside a file that holds the lenses, and
the polar record (no homography) are refused with one line."""
import filecmp
import os
import shutil

from testlib import DEMO_DATA, assert_error, kv, read_matrix, run, shared, tmpdir
import epirect  # noqa: E402  (testlib puts demo/ on the path)

BOOKS = [os.path.join(DEMO_DATA, "books", n) for n in ("left.png", "right.png")]


def rectified(d, ims, lens):
    """sift_match, orsa_fundamental (with a lens), rectify_hartley --rect."""
    f = lambda n: os.path.join(d, n)  # noqa: E731
    run("sift_match", *ims, f("m.txt"), check=0)
    L = ("--distortion", "shared", "--lens", f("L.txt")) if lens else ()
    run("orsa_fundamental", *L, *ims, f("m.txt"), f("F.txt"), f("i.txt"), check=0)
    k = kv(run("rectify_hartley", *L[2:], "--rect", f("r.txt"), *ims, f("F.txt"), f("i.txt"),
               f("H0.txt"), f("H1.txt"), check=0).stdout)
    return f, L[2:], k["output_size"].split()


def same_files(a, b):
    assert filecmp.cmp(a, b, shallow=False), (a, b)


def check_tools(ims, lens):
    d = tmpdir()
    f, L, size = rectified(d, ims, lens)
    for side in (0, 1):  # the warp: H, lens and canvas from the file
        run("warp_epipolar", "--side", side, "--lines", 5, "--inliers", f("i.txt"), ims[side],
            f("r.txt"), f("a%d.png" % side), check=0)
        run("warp_epipolar", "--side", side, "--lines", 5, "--inliers", f("i.txt"), *L,
            "--size", *size, ims[side], f("H%d.txt" % side), f("b%d.png" % side), check=0)
        same_files(f("a%d.png" % side), f("b%d.png" % side))
        with open(f("p.txt"), "w") as fh:
            fh.write("10 20\n300.5 200.25\n")
        run("rectify_points", "--side", side, f("r.txt"), f("p.txt"), f("qa.txt"), check=0)
        run("rectify_points", "--side", side, *L, f("H%d.txt" % side), f("p.txt"), f("qb.txt"),
            check=0)
        same_files(f("qa.txt"), f("qb.txt"))
    a = run("rectify_metrics", f("r.txt"), f("i.txt"), check=0).stdout
    b = run("rectify_metrics", *L, *ims, f("H0.txt"), f("H1.txt"), f("i.txt"), check=0).stdout
    assert a == b, (a, b)
    w, w1 = epirect.png_size(ims[0]), epirect.png_size(ims[1])
    pa = run("disparity", "--flow", f("fa.png"), f("a0.png"), f("a1.png"), f("r.txt"),
             f("i.txt"), f("da.png"))
    pb = run("disparity", "--flow", f("fb.png"), "--size0", *w, "--size1", *w1, *L, f("a0.png"),
             f("a1.png"), f("H0.txt"), f("H1.txt"), f("i.txt"), f("db.png"))
    assert pa.returncode == pb.returncode and pa.stdout == pb.stdout, (pa.stderr, pb.stderr)
    if pa.returncode == 0:
        same_files(f("da.png"), f("db.png"))
        same_files(f("fa.png"), f("fb.png"))
    # compose_pair: the inliers (recorded pixels) drawn where the file takes them
    run("compose_pair", "--rect", f("r.txt"), "--inliers", f("i.txt"), f("a0.png"),
        f("a1.png"), f("ca.png"), check=0)
    run("compose_pair", f("a0.png"), f("a1.png"), f("cb.png"), check=0)
    assert not filecmp.cmp(f("ca.png"), f("cb.png"), shallow=False)
    return d, f


def test_tools_read_the_file_pinhole():
    d, f = check_tools(BOOKS, False)
    # refusals, one line each
    other = os.path.join(DEMO_DATA, "chessboard", "left01.png")  # 640x480, not 612x459
    assert_error(run("warp_epipolar", "--side", 0, other, f("r.txt"), f("x.png")),
                 "warp_epipolar", part="but image 0 of")
    assert_error(run("warp_epipolar", BOOKS[0], f("r.txt"), f("x.png")), "warp_epipolar",
                 part="--side 0 or --side 1")
    assert_error(run("warp_epipolar", "--side", 0, "--lens", f("r.txt"), BOOKS[0], f("r.txt"),
                     f("x.png")), "warp_epipolar", part="holds the lenses")
    assert_error(run("compose_pair", "--rect", f("r.txt"), f("a0.png"), other, f("x.png")),
                 "compose_pair", part="rectified image 1")
    assert_error(run("rectify_metrics", f("r.txt"), f("i.txt"), f("i.txt")), "rectify_metrics",
                 code=2, part="expected 2 file arguments")
    with open(f("bad.txt"), "w") as fh:
        fh.write(open(f("r.txt")).read().replace("rectification=1", "rectification=7"))
    assert_error(run("rectify_points", "--side", 1, f("bad.txt"), f("p.txt"), f("q.txt")),
                 "rectify_points", part="version 7")
    assert not os.path.exists(f("x.png")) and not os.path.exists(f("q.txt"))
    shutil.rmtree(d)


def test_tools_read_the_file_with_a_lens():
    g = shared("gt-distorted", "cones_distorted")
    d, f = check_tools([os.path.join(g, "im0.png"), os.path.join(g, "im1.png")], True)
    text = open(f("r.txt")).read()
    assert "image0_lens=division -" in text, text
    shutil.rmtree(d)


def test_polar_writes_a_record_without_homography():
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    run("sift_match", *BOOKS, f("m.txt"), check=0)
    run("orsa_fundamental", *BOOKS, f("m.txt"), f("F.txt"), f("i.txt"), check=0)
    k = kv(run("rectify_polar", "--rect", f("r.txt"), *BOOKS, f("F.txt"), f("i.txt"),
               f("o0.png"), f("o1.png"), check=0).stdout)
    text = open(f("r.txt")).read()
    assert "method=polar" in text and "image0_H=none" in text and "image1_H=none" in text
    W0, H0 = k["output_size0"].split()
    assert "image0_canvas=%s %s" % (W0, H0) in text, (k, text)
    F = [v for row in read_matrix(f("F.txt")) for v in row]
    Fr = [float(v) for v in text.split("F=")[1].split("\n")[0].split()]
    assert max(abs(a - b) for a, b in zip(F, Fr)) < 1e-15
    assert_error(run("warp_epipolar", "--side", 0, BOOKS[0], f("r.txt"), f("x.png")),
                 "warp_epipolar", part="no homography")
    shutil.rmtree(d)
