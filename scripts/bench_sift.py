#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Benchmark: sift_match (C, OpenCV through the shim) against OpenCV's Python
SIFT + BFMatcher + Lowe's ratio test on the same pair, as a ratio of medians.

Run with a Python that has cv2 (e.g. a virtualenv with opencv-python-headless):
    python scripts/bench_sift.py [--runs 9] [im0.png im1.png]
The C timing is the whole sift_match process (PNG decoding, SIFT, matching,
writing); the Python timing is given both in-process (cv2.imread, SIFT,
knnMatch, ratio test, writing the file, warm: without the import of cv2 and
OpenCV's first-call set-up) and as a whole process like sift_match.
"""
import argparse
import os
import statistics
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "demo"))
import epirect  # noqa: E402


def python_sift(im0, im1, out, ratio):
    import cv2
    g0 = cv2.imread(im0, cv2.IMREAD_GRAYSCALE)
    g1 = cv2.imread(im1, cv2.IMREAD_GRAYSCALE)
    sift = cv2.SIFT_create()
    k0, d0 = sift.detectAndCompute(g0, None)
    k1, d1 = sift.detectAndCompute(g1, None)
    knn = cv2.BFMatcher(cv2.NORM_L2).knnMatch(d0, d1, k=2)
    good = [m for m, n in knn if m.distance < ratio * n.distance]
    with open(out, "w") as f:
        for m in good:
            a, b = k0[m.queryIdx].pt, k1[m.trainIdx].pt
            f.write("%.10g %.10g %.10g %.10g\n" % (a[0], a[1], b[0], b[1]))
    return len(good)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("images", nargs="*", default=[
        os.path.join(ROOT, "demo/data/books/left.png"),
        os.path.join(ROOT, "demo/data/books/right.png")])
    ap.add_argument("--runs", type=int, default=9)
    ap.add_argument("--ratio", type=float, default=0.6)
    ap.add_argument("--once", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    im0, im1 = a.images
    if a.once:  # one run of the OpenCV path, timed from outside as a process
        python_sift(im0, im1, os.path.join(tempfile.mkdtemp(), "m.txt"), a.ratio)
        return 0
    out = os.path.join(tempfile.mkdtemp(), "m.txt")
    exe = os.path.join(ROOT, "bin", "sift_match")
    tc, tp = [], []
    try:
        import cv2
        print("opencv-python %s" % cv2.__version__)
    except ImportError:
        print("bench_sift: cv2 is not importable from %s: install "
              "opencv-python-headless in a virtualenv" % sys.executable)
        return 1
    tq = []
    me = os.path.abspath(__file__)
    for _ in range(a.runs):
        t0 = time.perf_counter()
        assert epirect.spawn([exe, "--ratio", a.ratio, im0, im1, out]).returncode == 0
        tc.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        n = python_sift(im0, im1, out + ".py", a.ratio)
        tp.append(time.perf_counter() - t0)
        # the same as a whole process (import of cv2 included), like sift_match
        t0 = time.perf_counter()
        assert epirect.spawn([sys.executable, me, "--once", "--ratio", a.ratio, im0,
                              im1]).returncode == 0
        tq.append(time.perf_counter() - t0)
    nc = sum(1 for _ in open(out))
    mc, mp = statistics.median(tc), statistics.median(tp)
    print("pair: %s %s, ratio %.2f, %d runs" % (im0, im1, a.ratio, a.runs))
    print("sift_match (C process):      median %.4f s, %d matches" % (mc, nc))
    print("OpenCV Python (in-process):  median %.4f s, %d matches" % (mp, n))
    mq = statistics.median(tq)
    print("OpenCV Python (process):     median %.4f s (import of cv2 included)" % mq)
    print("ratio C process / Python in-process = %.3f" % (mc / mp))
    print("ratio C process / Python process    = %.3f" % (mc / mq))
    return 0


if __name__ == "__main__":
    sys.exit(main())
