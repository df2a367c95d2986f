# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""rectify_pair, the whole chain in one process, equals the chain of single
executables byte for byte (matches, inliers, F, lens, rectification file,
both rectified images, composite) given the same options: on books, on
carcassonne (a JPEG pair of ../shared/data), and on gt-distorted with a
lens estimated with F; --method all writes every method's files under
their names, each equal to a run of that method alone; a failure (an
unwritable output, a pair that cannot be matched) writes nothing and leaves
every existing file as it was."""
import filecmp
import os
import re
import shutil

from testlib import DEMO_DATA, assert_error, kv, run, shared, tmpdir

BOOKS = [os.path.join(DEMO_DATA, "books", n) for n in ("left.png", "right.png")]


def chain(d, im0, im1, method="loop_zhang", lens=False, fund=()):
    """The chain of single executables in d; its outputs by name."""
    f = lambda n: os.path.join(d, n)  # noqa: E731
    run("sift_match", im0, im1, f("m.txt"), check=0)
    lensopt = ["--lens", f("lens.txt")] if lens else []
    run("orsa_fundamental", *fund, *lensopt, im0, im1, f("m.txt"), f("F.txt"), f("inliers.txt"),
        check=0)
    run("rectify_" + method, *lensopt, "--rect", f("rect.txt"), im0, im1, f("F.txt"),
        f("inliers.txt"), f("H0.txt"), f("H1.txt"), check=0)
    run("warp_epipolar", "--side", 0, "--lines", 12, im0, f("rect.txt"), f("rect0.png"), check=0)
    run("warp_epipolar", "--side", 1, "--lines", 12, im1, f("rect.txt"), f("rect1.png"), check=0)
    run("compose_pair", f("rect0.png"), f("rect1.png"), f("pair.png"), check=0)
    names = ["m.txt", "inliers.txt", "F.txt", "rect.txt", "rect0.png", "rect1.png", "pair.png"]
    return {n: f(n) for n in names + (["lens.txt"] if lens else [])}


def one_process(d, im0, im1, method="loop_zhang", lens=False, fund=()):
    f = lambda n: os.path.join(d, n)  # noqa: E731
    extra = ["--lens", f("lens.txt")] if lens else []
    p = run("rectify_pair", "--method", method, *fund, *extra, "--lines", 12, "--composite",
            f("pair.png"), "--matches", f("m.txt"), "--inliers", f("inliers.txt"), "--F",
            f("F.txt"), im0, im1, f("rect.txt"), f("rect0.png"), f("rect1.png"), check=0)
    return kv(p.stdout)


def same_as_chain(im0, im1, method="loop_zhang", lens=False, fund=()):
    d = tmpdir()
    a, b = os.path.join(d, "chain"), os.path.join(d, "one")
    os.mkdir(a)
    os.mkdir(b)
    files = chain(a, im0, im1, method, lens, fund)
    k = one_process(b, im0, im1, method, lens, fund)
    for name, path in files.items():
        assert filecmp.cmp(path, os.path.join(b, name), shallow=False), (method, name)
    shutil.rmtree(d)
    return k


def test_same_as_the_chain_books():
    for method in ("loop_zhang", "quasi_euclidean"):
        k = same_as_chain(*BOOKS, method=method)
        assert k["method"] == method and float(k["rect_error_rms_px"]) < 1, k


def test_same_as_the_chain_carcassonne():
    c = shared("ipol-orsa")
    d = tmpdir()
    ims = []
    for n in ("carcassonne1", "carcassonne2"):
        ims.append(os.path.join(d, n + ".png"))
        run("to_png", os.path.join(c, n + ".jpg"), ims[-1], check=0)
    same_as_chain(*ims, method="hartley")
    shutil.rmtree(d)


def test_same_as_the_chain_with_a_lens():
    g = shared("gt-distorted", "moto_distorted")
    k = same_as_chain(os.path.join(g, "im0.png"), os.path.join(g, "im1.png"), method="gluckman",
                      lens=True, fund=("--distortion", "auto"))
    assert float(k["lens_lambda"].split()[0]) < -0.05, k


def test_every_method():
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    p = run("rectify_pair", "--method", "all", "--composite", f("pair.png"), *BOOKS,
            f("rect.txt"), f("r0.png"), f("r1.png"), check=0)
    methods = re.findall(r"^method=(.*)$", p.stdout, re.M)  # one section per method
    assert methods == ["hartley", "loop_zhang", "gluckman", "quasi_euclidean"], methods
    assert "method_error=" not in p.stdout, p.stdout
    for m in methods:
        for n in ("rect_%s.txt", "r0_%s.png", "r1_%s.png", "pair_%s.png"):
            assert os.path.exists(f(n % m)), n % m
    one = os.path.join(d, "one")
    os.mkdir(one)
    run("rectify_pair", "--method", "gluckman", *BOOKS, os.path.join(one, "rect.txt"),
        os.path.join(one, "r0.png"), os.path.join(one, "r1.png"), check=0)
    for a, b in (("rect_gluckman.txt", "rect.txt"), ("r1_gluckman.png", "r1.png")):
        assert filecmp.cmp(f(a), os.path.join(one, b), shallow=False), a
    shutil.rmtree(d)


def test_a_failure_writes_nothing():
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    with open(f("rect.txt"), "w") as fh:
        fh.write("mine\n")
    # an output in a folder that does not exist: refused before any work
    p = run("rectify_pair", *BOOKS, f("rect.txt"), f("no/r0.png"), f("r1.png"))
    assert_error(p, "rectify_pair")
    # a pair that cannot be matched (one image twice reduced to 8 x 8 px)
    tiny = f("tiny.png")
    run("to_png", "--max-pixels", 64, BOOKS[0], tiny, check=0)
    p = run("rectify_pair", tiny, tiny, f("rect.txt"), f("r0.png"), f("r1.png"))
    assert_error(p, "rectify_pair")
    assert open(f("rect.txt")).read() == "mine\n"
    assert sorted(os.listdir(d)) == ["rect.txt", "tiny.png"], os.listdir(d)
    # an input named as an output
    p = run("rectify_pair", *BOOKS, BOOKS[0], f("r0.png"), f("r1.png"))
    assert_error(p, "rectify_pair")
    shutil.rmtree(d)
