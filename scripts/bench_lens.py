#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Lens distortion: rows error of the pinhole pipeline and of the
distortion-aware one on the real pairs of ../shared/data.

    python3 scripts/bench_lens.py [--methods loop_zhang,quasi_euclidean]
    (a Python with numpy; with cv2 too, OpenCV's calibrated rectification of
    chess-raw is printed beside)

Pairs: gt-warped (pinhole, dense true matches), gt-distorted (radial
distortion, dense), chess-raw 06 and 01 (a raw rig, 54 chessboard corners).
Pipelines: sift_match -> orsa_fundamental (--distortion none, then auto,
shared and each with --lens) -> rectifier (--lens) -> the true matches undistorted by the
lens file and mapped by H0, H1: RMS / 95th percentile / max of |y0' - y1'|,
with the lambda chosen and its NFA test.  OpenCV: stereoRectify with the
rig's intrinsics.yml / extrinsics.yml, the corners through undistortPoints.
"""
import argparse
import os
import sys
import tempfile

import numpy as np

from benchlib import FRAME, mapped
import epirect  # noqa: E402  (benchlib puts demo/ on the path)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
DATA = epirect.shared_data()


def run(*a):
    p = epirect.spawn(a)
    if p.returncode:
        raise RuntimeError(p.stderr.strip())
    return p.kv()


def lens(path):
    return [[float(v) for v in l.split()[1:]] for l in open(path) if l.strip()]


def undistort(L, p):
    lam, cx, cy, r0 = L
    d = (p - [cx, cy]) / r0
    return [cx, cy] + (p - [cx, cy]) / (1 + lam * np.sum(d * d, 1))[:, None]


def stats(e):
    e = np.abs(e)
    return "RMS %.3f  p95 %.3f  max %.3f px" % (np.sqrt(np.mean(e ** 2)), np.percentile(e, 95),
                                                e.max())


def ours(im0, im1, g, dist, meth, d):
    f = lambda n: os.path.join(d, n)  # noqa: E731
    run(os.path.join(BIN, "sift_match"), im0, im1, f("m.txt"))
    lens_opt = ["--lens", f("L.txt")] if dist != "none" else []
    k = run(os.path.join(BIN, "orsa_fundamental"), "--distortion", dist, *lens_opt, im0, im1,
            f("m.txt"), f("F.txt"), f("i.txt"))
    run(os.path.join(BIN, "rectify_" + meth), "--frame", FRAME, *lens_opt, im0, im1, f("F.txt"),
        f("i.txt"),
        f("H0.txt"), f("H1.txt"))
    L = lens(f("L.txt")) if dist != "none" else [[0, 0, 0, 1]] * 2
    a = mapped(np.loadtxt(f("H0.txt")), undistort(L[0], g[:, :2]))
    b = mapped(np.loadtxt(f("H1.txt")), undistort(L[1], g[:, 2:]))
    extra = ""
    if dist != "none":
        extra = "  lambda %s (log10 NFA pinhole / lens %s, %s lambdas)" % (
            k["lens_lambda"], k["lens_log10_nfa"], k["lens_tests"])
    return stats(a[:, 1] - b[:, 1]) + extra


def opencv_calibrated(pdir, g):
    import cv2
    fs = cv2.FileStorage(os.path.join(pdir, "intrinsics.yml"), cv2.FILE_STORAGE_READ)
    M1, D1, M2, D2 = (fs.getNode(k).mat() for k in ("M1", "D1", "M2", "D2"))
    fs = cv2.FileStorage(os.path.join(pdir, "extrinsics.yml"), cv2.FILE_STORAGE_READ)
    R, T = fs.getNode("R").mat(), fs.getNode("T").mat()
    R1, R2, P1, P2, _, _, _ = cv2.stereoRectify(M1, D1, M2, D2, (640, 480), R, T)
    a = cv2.undistortPoints(g[:, None, :2], M1, D1, R=R1, P=P1)[:, 0]
    b = cv2.undistortPoints(g[:, None, 2:], M2, D2, R=R2, P=P2)[:, 0]
    return stats(a[:, 1] - b[:, 1])


def calibrated_rows(g, H0, H1, L, im0, im1):
    """Rows error of the corners through rectify_calibrated's lens and H
    (undistorted by rectify_metrics --lens: our C model of OpenCV's)."""
    import tempfile as tf
    with tf.NamedTemporaryFile("w", suffix=".txt", delete=False) as fh:
        np.savetxt(fh, g, fmt="%.6f")
        path = fh.name
    try:
        k = run(os.path.join(BIN, "rectify_metrics"), "--lens", L, im0, im1, H0, H1, path)
    finally:
        os.remove(path)
    return "RMS %.3f  max %.3f px (p95: not printed by rectify_metrics)" % (
        float(k["rect_error_rms_px"]), float(k["rect_error_max_px"]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--methods", default="loop_zhang,quasi_euclidean")
    a = ap.parse_args()
    if not os.path.isdir(DATA):
        print("bench_lens: %s is absent" % DATA)
        return 1
    with tempfile.TemporaryDirectory() as d:
        pairs = []
        for s in ("gt-warped/cones_dev", "gt-warped/moto_dev", "gt-distorted/cones_distorted",
                  "gt-distorted/moto_distorted"):
            p = os.path.join(DATA, s)
            pairs.append((s, os.path.join(p, "im0.png"), os.path.join(p, "im1.png"),
                          np.loadtxt(os.path.join(p, "gt_matches.txt")), None))
        for k in ("06", "01"):
            p = os.path.join(DATA, "chess-raw")
            ims = []
            for side in ("left", "right"):
                ims.append(os.path.join(d, "%s%s.png" % (side, k)))
                run(os.path.join(BIN, "to_png"), os.path.join(p, "%s%s.jpg" % (side, k)), ims[-1])
            pairs.append(("chess-raw " + k, ims[0], ims[1],
                          np.loadtxt(os.path.join(p, "corners%s.txt" % k)), p))
        for name, im0, im1, g, calib in pairs:
            print("== %s (%d true matches)" % (name, len(g)))
            for meth in a.methods.split(","):
                for dist in ("none", "auto", "shared", "each"):
                    try:
                        r = ours(im0, im1, g, dist, meth, d)
                    except RuntimeError as e:
                        r = "failed: %s" % e
                    print("  %-16s %-22s %s" % (meth, "pinhole" if dist == "none"
                                               else "lens estimated (%s)" % dist, r))
            if calib:
                f = lambda n: os.path.join(d, n)  # noqa: E731
                run(os.path.join(BIN, "rectify_calibrated"), "--frame", FRAME, "--lens", f("CL.txt"),
                    im0, im1,
                    os.path.join(calib, "intrinsics.yml"), os.path.join(calib, "extrinsics.yml"),
                    f("C0.txt"), f("C1.txt"))
                ours_c = calibrated_rows(g, f("C0.txt"), f("C1.txt"), f("CL.txt"), im0, im1)
                print("  %-16s %-22s %s" % ("rectify_calibrated", "OpenCV's files", ours_c))
                try:
                    print("  %-16s %-22s %s" % ("OpenCV", "calibrated", opencv_calibrated(calib, g)))
                except ImportError:
                    print("  OpenCV calibrated: no cv2 in this Python")
    return 0


if __name__ == "__main__":
    sys.exit(main())
