#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Each rectification measured by the dense matcher that follows it, on the
ground-truth pairs of ../shared/data/gt-warped and gt-distorted.

    /tmp/cvenv/bin/python scripts/bench_disparity.py   (a Python with numpy and cv2)

For every method (our F and inliers: sift_match, orsa_fundamental), the
rectified pair (warp_epipolar --plain) goes to `disparity --flow`, whose
flow gives, for the true matches (x0, y0, x1, y1) of gt_matches.txt, the
predicted match of (x0, y0) in original image 1.  Printed: the fraction of
true matches the matcher gave a value (valid), among those the bad-pixel
rates (error > 1 px and > 2 px, original pixels of image 1), the same rates
counting the unmatched as bad, and disparity's CPU time.  Beside them, the
same matcher on the pair rectified by the true homographies (truth.json:
H = G^-1, the best any rectification can do) and on OpenCV's uncalibrated
rectification (cv2 SIFT, ratio 0.8, findFundamentalMat USAC_MAGSAC 1 px,
stereoRectifyUncalibrated, the input's size), run in this script.
"""
import json
import os
import sys
import tempfile

import numpy as np

from benchlib import FRAME, gt_pairs, timed as run
import epirect  # noqa: E402  (benchlib puts demo/ on the path)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
SHARED = epirect.shared_data("gt-warped")
DISTORTED = epirect.shared_data("gt-distorted")
METHODS = ["hartley", "loop_zhang", "gluckman", "quasi_euclidean"]


def flow_errors(path, g):
    """Errors of the flow (KITTI PNG) at the true matches g; NaN: no value."""
    import cv2
    fl = cv2.imread(path, cv2.IMREAD_UNCHANGED).astype(np.float64)  # B, G, R
    x, y = np.rint(g[:, 0]).astype(int), np.rint(g[:, 1]).astype(int)
    h, w = fl.shape[:2]
    ok = (x >= 0) & (y >= 0) & (x < w) & (y < h)
    e = np.full(len(g), np.nan)
    xs, ys = x[ok], y[ok]
    valid = fl[ys, xs, 0] == 1
    u = (fl[ys, xs, 2] - 32768) / 64.0
    v = (fl[ys, xs, 1] - 32768) / 64.0
    err = np.hypot(g[ok, 0] + u - g[ok, 2], g[ok, 1] + v - g[ok, 3])
    e[np.flatnonzero(ok)[valid]] = err[valid]
    return e


def opencv_rectification(im0, im1, d):
    """H0, H1 of OpenCV's uncalibrated pipeline, and its inliers file."""
    import cv2
    a, b = cv2.imread(im0, cv2.IMREAD_GRAYSCALE), cv2.imread(im1, cv2.IMREAD_GRAYSCALE)
    sift = cv2.SIFT_create()
    k0, d0 = sift.detectAndCompute(a, None)
    k1, d1 = sift.detectAndCompute(b, None)
    m = [p[0] for p in cv2.BFMatcher().knnMatch(d0, d1, k=2)
         if len(p) == 2 and p[0].distance < 0.8 * p[1].distance]
    p0 = np.float64([k0[x.queryIdx].pt for x in m])
    p1 = np.float64([k1[x.trainIdx].pt for x in m])
    F, mask = cv2.findFundamentalMat(p0, p1, cv2.USAC_MAGSAC, 1.0, 0.999, 10000)
    inl = mask.ravel() == 1
    ok, H0, H1 = cv2.stereoRectifyUncalibrated(p0[inl], p1[inl], F, (a.shape[1], a.shape[0]))
    path = os.path.join(d, "cv_inliers.txt")
    np.savetxt(path, np.c_[p0[inl], p1[inl]], fmt="%.6f")
    return H0, H1, path, (a.shape[1], a.shape[0])


def evaluate(label, im0, im1, H0p, H1p, inl, size, sizes, g, d, lens=None):
    f = lambda n: os.path.join(d, n)  # noqa: E731
    lo = ["--lens", lens] if lens else []
    for side, (im, H) in enumerate(((im0, H0p), (im1, H1p))):
        run(os.path.join(BIN, "warp_epipolar"), "--size", *size, *lo, "--side", side, im, H,
            f("r%d.png" % side))
    try:
        k, cpu = run(os.path.join(BIN, "disparity"), "--flow", f("flow.png"), *lo,
                     "--size0", *sizes[0], "--size1", *sizes[1], "--max-pixels", 1e8,
                     f("r0.png"), f("r1.png"), H0p, H1p, inl, f("disp.png"))
    except RuntimeError as e:
        print("  %-26s %s" % (label, e))
        return
    e = flow_errors(f("flow.png"), g)
    v = np.isfinite(e)
    ev = e[v]
    print("  %-26s valid %.3f  bad-1 %.4f bad-2 %.4f (of the valid)  bad-1 %.4f bad-2 %.4f "
          "(unmatched counted bad)  search %s  %.2f s"
          % (label, v.mean(), np.mean(ev > 1), np.mean(ev > 2),
             1 - np.mean(v & (np.nan_to_num(e, nan=99) <= 1)),
             1 - np.mean(v & (np.nan_to_num(e, nan=99) <= 2)), k["search_range"], cpu))


def main():
    if not os.path.isdir(SHARED):
        print("bench_disparity: %s is absent" % SHARED)
        return 1
    with tempfile.TemporaryDirectory() as d:
        f = lambda n: os.path.join(d, n)  # noqa: E731
        for folder in (SHARED, DISTORTED):
            if not os.path.isdir(folder):
                continue
            for name, im0, im1, g in gt_pairs(folder):
                one_pair(folder, name, im0, im1, g, d, f)
    return 0


def one_pair(folder, name, im0, im1, g, d, f):
    """Every method, the true rectification and OpenCV's on one pair (a
    distorted pair: our pipeline with its lens estimate, the truth through
    the true lens; OpenCV's uncalibrated one as a user runs it, no lens)."""
    truth = json.load(open(os.path.join(folder, name, "truth.json")))
    w, h = truth["w"], truth["h"]
    sizes = [(w, h), (w, h)]
    distorted = "dist0" in truth
    print("== %s (%d true matches)%s" % (name, len(g), ", lens estimated" if distorted else ""))
    run(os.path.join(BIN, "sift_match"), im0, im1, f("m.txt"))
    lens = f("L.txt") if distorted else None
    run(os.path.join(BIN, "orsa_fundamental"), *(["--distortion", "auto", "--lens", lens]
                                                 if lens else []),
        im0, im1, f("m.txt"), f("F.txt"), f("i.txt"))
    for meth in METHODS:
        k, _ = run(os.path.join(BIN, "rectify_" + meth), "--frame", FRAME,
                   *(["--lens", lens] if lens else []),
                   im0, im1, f("F.txt"), f("i.txt"), f("H0.txt"), f("H1.txt"))
        evaluate(meth, im0, im1, f("H0.txt"), f("H1.txt"), f("i.txt"),
                 k["output_size"].split(), sizes, g, d, lens)
    for k_, G in ((0, truth["G0"]), (1, truth["G1"])):
        np.savetxt(f("T%d.txt" % k_), np.linalg.inv(np.array(G)))
    true_lens = None
    if distorted:  # OpenCV's model with the truth's K and coefficients
        true_lens = f("TL.txt")
        with open(true_lens, "w") as fh:
            for k_ in (0, 1):
                K, dist = truth["K%d" % k_], truth["dist%d" % k_]
                fh.write("opencv %r %r %r %r %d %s\n" % (K[0][0], K[1][1], K[0][2], K[1][2],
                                                         len(dist), " ".join(map(repr, dist))))
    evaluate("true rectification", im0, im1, f("T0.txt"), f("T1.txt"), f("i.txt"),
             (w, h), sizes, g, d, true_lens)
    H0, H1, cvi, size = opencv_rectification(im0, im1, d)
    np.savetxt(f("C0.txt"), H0)
    np.savetxt(f("C1.txt"), H1)
    evaluate("OpenCV uncalibrated", im0, im1, f("C0.txt"), f("C1.txt"), cvi, size,
             sizes, g, d)


if __name__ == "__main__":
    sys.exit(main())
