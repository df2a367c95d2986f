#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""F at the noise floor: each step's worth on the ground-truth pairs of
../shared/data/gt-warped (dense true matches over the whole image).

    python3 scripts/bench_f_noise.py [--seeds 1,2,3,4,5,6,7,42] [--method loop_zhang]

For each pair, each pipeline variant and each ORSA seed: the inliers, ORSA's
log10 NFA, the predicted rows error (orsa_fundamental's rows_uncertainty_px)
and the dense rows error after the rectifier (RMS, 95th percentile, max of
y0' - y1' over the true matches), then per variant the median and worst RMS
over the seeds and the CPU time of sift_match + orsa_fundamental (median).
The truth is also corrected (demo/epirect/truth.py: the source pairs'
vertical misalignment, measured photometrically) and the RMS against it
printed: "corrected", the figure to compare with the prediction.
Variants: SIFT's keypoints or the sub-pixel matches (sift_match --subpixel),
the 8-point refit of the inliers or the robust fit (orsa_fundamental --fit).
"""
import argparse
import json
import os
import sys
import tempfile

import numpy as np

from benchlib import FRAME, gt_pairs, mapped, timed
import epirect  # noqa: E402  (benchlib puts demo/ on the path)
from epirect import truth  # noqa: E402 (benchlib puts demo/ on the path)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
SHARED = epirect.shared_data("gt-warped")
VARIANTS = [("keypoints, 8-point", ["--subpixel", "none"], ["--fit", "8point"]),
            ("keypoints, robust", ["--subpixel", "none"], ["--fit", "robust"]),
            ("sub-pixel, 8-point", ["--subpixel", "affine"], ["--fit", "8point"]),
            ("sub-pixel, robust (default)", ["--subpixel", "affine"], ["--fit", "robust"])]


def rows_errors(H0, H1, g):
    a, b = mapped(H0, g[:, 0:2]), mapped(H1, g[:, 2:4])
    e = np.abs(a[:, 1] - b[:, 1])
    return float(np.sqrt(np.mean(e ** 2))), float(np.percentile(e, 95)), float(e.max())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", default="1,2,3,4,5,6,7,42")
    ap.add_argument("--method", default="loop_zhang")
    a = ap.parse_args()
    if not os.path.isdir(SHARED):
        print("bench_f_noise: %s is absent" % SHARED)
        return 1
    seeds = [int(s) for s in a.seeds.split(",")]
    with tempfile.TemporaryDirectory() as d:
        f = lambda n: os.path.join(d, n)  # noqa: E731
        for name, im0, im1, g in gt_pairs(SHARED):
            T = json.load(open(os.path.join(os.path.dirname(im0), "truth.json")))
            c = truth.source_field(im0, im1, g.tolist(), T["G1"], max_points=len(g))
            gc = np.array(truth.corrected(g.tolist(), T["G1"], c, T["w"], T["h"]))
            print("== %s (%d dense true matches), rectifier %s; the source pair's vertical "
                  "misalignment c0 %.3f cx %.3f cy %.3f px" % (name, len(g), a.method, *c))
            for label, sopt, fopt in VARIANTS:
                ks, tsift = timed(os.path.join(BIN, "sift_match"), *sopt, im0, im1, f("m.txt"))
                rms, rmsc, cpu = [], [], []
                for seed in seeds:
                    k, tf = timed(os.path.join(BIN, "orsa_fundamental"), "--seed", seed, *fopt,
                                  im0, im1, f("m.txt"), f("F.txt"), f("i.txt"))
                    timed(os.path.join(BIN, "rectify_" + a.method), "--frame", FRAME, im0, im1,
                          f("F.txt"),
                          f("i.txt"), f("H0.txt"), f("H1.txt"))
                    H0, H1 = np.loadtxt(f("H0.txt")), np.loadtxt(f("H1.txt"))
                    e = rows_errors(H0, H1, g)
                    ec = rows_errors(H0, H1, gc)[0]
                    rms.append(e[0])
                    rmsc.append(ec)
                    cpu.append(tsift + tf)
                    print("  %-29s seed %3d  matches %4s inliers %4s  log10 NFA %7s  predicted "
                          "%.4f  dense rows RMS %.4f p95 %.4f max %.4f px, corrected %.4f"
                          % (label, seed, ks["matches"], k["inliers"], k["log10_nfa"],
                             float(k["rows_uncertainty_px"]), *e, ec))
                print("  %-29s median %.4f worst %.4f px (worst/median %.2f), corrected median "
                      "%.4f worst %.4f, sift + F CPU %.2f s (median)"
                      % (label, np.median(rms), max(rms), max(rms) / np.median(rms),
                         np.median(rmsc), max(rmsc), np.median(cpu)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
