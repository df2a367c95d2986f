#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The raw stereo rig of OpenCV's samples, all 13 pairs (01-09, 11-14:
lens distortion not removed; ../shared and tests/data carry only 01 and 06):
rows error of the 54 chessboard corners after each pipeline, on pairs the
project was not tuned on.

    /tmp/cvenv/bin/python scripts/bench_raw_rig.py [--data DIR] [--demo]

DIR holds leftNN.jpg / rightNN.jpg (default: Debian's opencv-doc,
/usr/share/doc/opencv-doc/examples/data: `apt-get install opencv-doc`).
Needs cv2 (the corners: findChessboardCorners 9x6, cornerSubPix 11x11) and
numpy.  Per pair: the pinhole pipeline (sift_match -> orsa_fundamental ->
rectify_loop_zhang), the lens estimated with F (--distortion auto, shared,
each, with --lens through the rectifier), F's predicted rows error at the
corners (what the demo's verdict reads), and the calibrated ones with the
rig's calibration (tests/data/chess-raw/intrinsics.yml, extrinsics.yml):
rectify_calibrated and OpenCV's stereoRectify + undistortPoints; with
--demo, the demo's recommendation and its verdict on the pair.
"""
import argparse
import os
import sys
import tempfile

import numpy as np

from bench_lens import BIN, FRAME, ROOT, calibrated_rows, opencv_calibrated, ours, run
import epirect  # noqa: E402  (bench_lens puts demo/ on the path)

PAIRS = ["01", "02", "03", "04", "05", "06", "07", "08", "09", "11", "12", "13", "14"]
CALIB = os.path.join(ROOT, "tests", "data", "chess-raw")


def corners(cv2, path0, path1):
    """The 54 corners of both images (x0 y0 x1 y1), None when not found."""
    out = []
    for p in (path0, path1):
        g = cv2.imread(p, cv2.IMREAD_GRAYSCALE)
        ok, c = cv2.findChessboardCorners(g, (9, 6))
        if not ok:
            return None
        c = cv2.cornerSubPix(g, c, (11, 11), (-1, -1),
                             (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.01))
        out.append(c.reshape(-1, 2))
    return np.hstack(out)


def rms(text):
    """The RMS figure of a stats line, or the failure."""
    return text.split()[1] if text.startswith("RMS") else "failed"


def demo_verdict(ims, d):
    """The demo's recommendation on the pair (uncalibrated): method and level."""
    import json
    import shutil
    out = os.path.join(d, "demo")
    shutil.rmtree(out, ignore_errors=True)
    epirect.spawn([sys.executable, os.path.join(ROOT, "demo", "run_demo.py"), ims[0], ims[1],
                   "--out", out])
    try:
        s = json.load(open(os.path.join(out, "summary.json")))
    except (OSError, ValueError):
        return "demo failed"
    rec = s.get("recommendation") or {}
    if not rec.get("method"):
        return "none recommended"
    return "%s (%s)" % (rec["method"], s["methods"][rec["method"]]["verdict"]["level"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default="/usr/share/doc/opencv-doc/examples/data")
    ap.add_argument("--demo", action="store_true",
                    help="also the demo's verdict: its recommended method and level")
    a = ap.parse_args()
    try:
        import cv2
    except ImportError:
        print("bench_raw_rig: needs cv2 (a virtualenv with opencv-python-headless)")
        return 1
    if not os.path.exists(os.path.join(a.data, "left01.jpg")):
        print("bench_raw_rig: no left01.jpg in %s (apt-get install opencv-doc)" % a.data)
        return 1
    print("corner rows RMS (px) after Loop-Zhang; lambda of the shared lens; F's predicted "
          "rows error at the image corners")
    print("%-4s %8s %8s %8s %8s %9s %8s %9s %9s%s" % ("pair", "pinhole", "auto", "shared", "each",
                                                    "lambda", "pred.", "calib.", "OpenCV",
                                                    "  demo's verdict" if a.demo else ""))
    with tempfile.TemporaryDirectory() as d:
        f = lambda n: os.path.join(d, n)  # noqa: E731
        for k in PAIRS:
            src = [os.path.join(a.data, "%s%s.jpg" % (s, k)) for s in ("left", "right")]
            if not all(os.path.exists(p) for p in src):
                continue
            g = corners(cv2, *src)
            if g is None:
                print("%-4s corners not found" % k)
                continue
            ims = [f("l.png"), f("r.png")]
            for s, dst in zip(src, ims):
                run(os.path.join(BIN, "to_png"), s, dst)
            row = []
            for dist in ("none", "auto", "shared", "each"):
                try:
                    row.append(rms(ours(ims[0], ims[1], g, dist, "loop_zhang", d)))
                except RuntimeError:
                    row.append("refused")
            kv = run(os.path.join(BIN, "orsa_fundamental"), "--distortion", "shared",
                     "--lens", f("L.txt"), ims[0], ims[1], f("m.txt"), f("F.txt"), f("i.txt"))
            lam = kv["lens_lambda"].split()[0]
            pred = run(os.path.join(BIN, "orsa_fundamental"), ims[0], ims[1], f("m.txt"),
                       f("F.txt"), f("i.txt"))["rows_uncertainty_corner_px"]
            run(os.path.join(BIN, "rectify_calibrated"), "--frame", FRAME, "--lens", f("CL.txt"),
                ims[0], ims[1],
                os.path.join(CALIB, "intrinsics.yml"), os.path.join(CALIB, "extrinsics.yml"),
                f("C0.txt"), f("C1.txt"))
            cal = calibrated_rows(g, f("C0.txt"), f("C1.txt"), f("CL.txt"), ims[0], ims[1])
            ocv = opencv_calibrated(CALIB, g)
            verdict = "  " + demo_verdict(ims, d) if a.demo else ""
            print("%-4s %8s %8s %8s %8s %9.4f %8.2f %9s %9s%s" % (
                k, row[0], row[1], row[2], row[3], float(lam), float(pred), rms(cal), rms(ocv),
                verdict), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
