#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Accuracy on ../shared/data/gt-warped (real rectified pairs warped by known
homographies, with thousands of dense ground-truth matches over the whole
image): fundamental matrices and rectifiers, against OpenCV on the same
matches.

    python scripts/bench_gt_warped.py [--ratio 0.8]   (a Python with cv2, numpy)

For F: RMS distance of the dense matches to their epipolar lines (both
images pooled), for ORSA's robust fit (the default), its 8-point refit and
the Ceres refinement, and OpenCV's findFundamentalMat (FM_RANSAC 1 px,
USAC_MAGSAC 1 px) on the same SIFT matches; against the truth as shipped
and against the truth corrected for its source pairs' vertical
misalignment (demo/epirect/truth.py).
For each rectifier (on our F and inliers): the dense vertical error (RMS of
y0' - y1' over the dense matches, output pixels), orthogonality and aspect
ratio of both images (rectify_metrics), beside OpenCV's
stereoRectifyUncalibrated on the same F and inliers.
"""
import argparse
import json
import os
import sys
import tempfile

import numpy as np

from benchlib import FRAME, dense_vertical, epi_rms, run
import epirect  # noqa: E402  (benchlib puts demo/ on the path)
from epirect import truth  # noqa: E402 (benchlib puts demo/ on the path)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
SHARED = epirect.shared_data("gt-warped")
METHODS = ["hartley", "loop_zhang", "gluckman", "quasi_euclidean"]


def main():
    import cv2
    ap = argparse.ArgumentParser()
    ap.add_argument("--ratio", type=float, default=0.8)
    a = ap.parse_args()
    if not os.path.isdir(SHARED):
        print("bench_gt_warped: %s is absent" % SHARED)
        return 1
    d = tempfile.mkdtemp()
    for name in sorted(os.listdir(SHARED)):
        pdir = os.path.join(SHARED, name)
        im0, im1 = os.path.join(pdir, "im0.png"), os.path.join(pdir, "im1.png")
        g = np.loadtxt(os.path.join(pdir, "gt_matches.txt"))
        T = json.load(open(os.path.join(pdir, "truth.json")))
        c = truth.source_field(im0, im1, g.tolist(), T["G1"], max_points=len(g))
        gc = np.array(truth.corrected(g.tolist(), T["G1"], c, T["w"], T["h"]))
        m = os.path.join(d, name + "_m.txt")
        k = run(os.path.join(BIN, "sift_match"), "--ratio", a.ratio, im0, im1, m)
        print("== %s: %s matches (ratio %.2f), %d dense ground-truth matches"
              % (name, k["matches"], a.ratio, len(g)))
        res = {}
        for label, opt in (("ORSA, robust fit (default)", []),
                           ("ORSA, 8-point refit", ["--fit", "8point"]),
                           ("ORSA + Ceres refinement", ["--fit", "8point", "--refine"])):
            F, inl = os.path.join(d, name + "_F.txt"), os.path.join(d, name + "_inl.txt")
            k = run(os.path.join(BIN, "orsa_fundamental"), *opt, im0, im1, m, F, inl)
            res[label] = epi_rms(np.loadtxt(F), g)
            print("  F %-26s inliers %4s  dense epipolar RMS %.4f px, corrected %.4f"
                  % (label, k["inliers"], res[label], epi_rms(np.loadtxt(F), gc)))
        mm = np.loadtxt(m)
        for label, flag in (("OpenCV FM_RANSAC 1px", cv2.FM_RANSAC),
                            ("OpenCV USAC_MAGSAC 1px", cv2.USAC_MAGSAC)):
            Fc, mask = cv2.findFundamentalMat(mm[:, 0:2], mm[:, 2:4], flag, 1.0, 0.999, 10000)
            # OpenCV's convention is also x1^T F x0 = 0 (points2^T F points1)
            print("  F %-26s inliers %4d  dense epipolar RMS %.4f px, corrected %.4f" % (
                label, int(mask.sum()), epi_rms(Fc, g), epi_rms(Fc, gc)))
        # rectifiers on our default F
        F, inl = os.path.join(d, name + "_F.txt"), os.path.join(d, name + "_inl.txt")
        run(os.path.join(BIN, "orsa_fundamental"), im0, im1, m, F, inl)
        for meth in METHODS + ["opencv"]:
            H0, H1 = os.path.join(d, name + "_H0.txt"), os.path.join(d, name + "_H1.txt")
            try:
                if meth == "opencv":
                    ii = np.loadtxt(inl)
                    w, h = cv2.imread(im0).shape[1], cv2.imread(im0).shape[0]
                    ok, A, B = cv2.stereoRectifyUncalibrated(ii[:, 0:2].astype(np.float32), ii[:, 2:4].astype(np.float32),
                                                            np.loadtxt(F), (w, h))
                    np.savetxt(H0, A)
                    np.savetxt(H1, B)
                else:
                    exe = os.path.join(BIN, "rectify_" + meth)
                    if not os.path.exists(exe):
                        continue
                    run(exe, "--frame", FRAME, im0, im1, F, inl, H0, H1)
                k = run(os.path.join(BIN, "rectify_metrics"), im0, im1, H0, H1, inl)
                dv = dense_vertical(np.loadtxt(H0), np.loadtxt(H1), g)
                dc = dense_vertical(np.loadtxt(H0), np.loadtxt(H1), gc)
                print("  rectify %-16s dense vertical RMS %.3f px (corrected %.3f)  inliers RMS "
                      "%.3f px  orthogonality %s deg  aspect %s" % (
                          meth, dv, dc, float(k["rect_error_rms_px"]), k["orthogonality_deg"],
                          k["aspect_ratio"]))
            except RuntimeError as e:
                print("  rectify %-16s FAILED: %s" % (meth, e))
    return 0


if __name__ == "__main__":
    sys.exit(main())
