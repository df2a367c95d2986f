# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.rectify, the library in memory (ctypes over build/liber.so,
src/lib/er_flat.h): on numpy arrays it gives the executables' numbers byte
for byte (F and inliers as orsa_fundamental's, H0 and H1 as the rectifiers',
with and without a lens); bad arrays and refusals raise one clear exception;
10,000 calls do not grow the memory."""
import os
import resource
import shutil

from testlib import DEMO_DATA, Skip, read_matrix, run, shared, tmpdir
import epirect  # noqa: E402  (testlib puts demo/ on the path)

try:
    import numpy as np
except ImportError:  # pragma: no cover
    np = None

BOOKS = [os.path.join(DEMO_DATA, "books", n) for n in ("left.png", "right.png")]


def need():
    if np is None:
        raise Skip("needs numpy (python3-numpy)")
    if not os.path.exists(epirect.capi.library_path()):
        raise Skip("build/liber.so not built")


def chain(d, ims, method, lens):
    f = lambda n: os.path.join(d, n)  # noqa: E731
    run("sift_match", *ims, f("m.txt"), check=0)
    L = ("--distortion", "auto", "--lens", f("L.txt")) if lens else ()
    run("orsa_fundamental", *L, *ims, f("m.txt"), f("F.txt"), f("i.txt"), check=0)
    run("rectify_" + method, *L[2:], *ims, f("F.txt"), f("i.txt"), f("H0.txt"), f("H1.txt"),
        check=0)
    return f


def same_as_the_executables(ims, method, lens):
    d = tmpdir()
    f = chain(d, ims, method, lens)
    m = np.loadtxt(f("m.txt"))
    sizes = [epirect.png_size(p) for p in ims]
    r = epirect.rectify(m[:, :2], m[:, 2:], *sizes, method=method,
                        distortion="auto" if lens else "none")
    for key, name in (("F", "F.txt"), ("H0", "H0.txt"), ("H1", "H1.txt")):
        assert np.array_equal(r[key], np.array(read_matrix(f(name)))), (key, r[key])
    inl = np.loadtxt(f("i.txt"))
    assert np.array_equal(m[r["inliers"]], inl), (r["ninliers"], len(inl))
    shutil.rmtree(d)
    return r


def test_same_numbers_as_the_executables():
    need()
    r = same_as_the_executables(BOOKS, "loop_zhang", False)
    assert r["canvas"] == (247, 345) or min(r["canvas"]) > 100, r["canvas"]
    assert r["rows_rms"] < 1 and min(r["valid_fraction"]) >= 0.99, r
    same_as_the_executables(BOOKS, "hartley", False)


def test_same_numbers_with_a_lens():
    need()
    g = shared("gt-distorted", "moto_distorted")
    r = same_as_the_executables([os.path.join(g, "im0.png"), os.path.join(g, "im1.png")],
                                "gluckman", True)
    assert r["lens_lambda"][0] < -0.05, r["lens_lambda"]


def test_bad_arrays_and_refusals():
    need()
    p = np.array([[10.0, 20.0], [30.0, 40.0]])
    for args, part in (((p.astype(str), p), "numbers expected"),
                       ((np.zeros((5, 3)), np.zeros((5, 3))), "n x 2"),
                       ((np.array([[np.nan, 1.0]]), np.array([[1.0, 1.0]])), "NaN"),
                       ((p, p[:1]), "as many points")):
        try:
            epirect.rectify(*args, (100, 100), (100, 100))
        except ValueError as e:
            assert part in str(e), (part, str(e))
        else:
            raise AssertionError("accepted: %s" % part)
    try:
        epirect.rectify(p, p, (100, 100), (100, 100))
    except epirect.LibraryError as e:
        assert "at least 8" in e.message, e.message
    else:
        raise AssertionError("2 matches accepted")
    try:
        epirect.rectify(p, p, (100, 100), (100, 100), method="polar")
    except ValueError as e:
        assert "hartley, loop_zhang, gluckman" in str(e), str(e)


def test_no_leak_over_10000_calls():
    need()
    d = tmpdir()
    f = chain(d, BOOKS, "loop_zhang", False)
    inl = np.loadtxt(f("i.txt"))
    F = np.array(read_matrix(f("F.txt")))
    call = lambda: epirect.rectify(inl[:, :2], inl[:, 2:], (612, 459), (612, 459), F=F)  # noqa
    for _ in range(1000):
        call()
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    for _ in range(9000):
        call()
    grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
    assert grown < 8 * 1024, "the peak grew by %d KB over 9,000 calls" % grown
    shutil.rmtree(d)
