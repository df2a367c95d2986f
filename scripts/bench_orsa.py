#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Benchmark: orsa_fundamental (whole process, the exhaustive schedule: 10000 iterations) on 300 and
3000 synthetic matches (30% outliers) and on the 330 carcassonne matches,
against OpenCV's findFundamentalMat USAC_MAGSAC (in-process, same matches),
as ratios of medians.

    python scripts/bench_orsa.py [--runs 5]     (a Python with cv2 and numpy)
"""
import argparse
import os
import statistics
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from benchlib import blank_png, synthetic_matches  # noqa: E402
import epirect  # noqa: E402  (benchlib puts demo/ on the path)

EXE = os.path.join(ROOT, "bin", "orsa_fundamental")
CARC = epirect.shared_data("ipol-orsa", "carcassonne_all.txt")


def main():
    import cv2
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    d = tempfile.mkdtemp()
    im = os.path.join(d, "im.png")
    blank_png(im, 640, 480)
    rng = np.random.default_rng(0)
    cases = []
    for n in (300, 3000):
        nin = int(0.7 * n)
        _, m, _ = synthetic_matches(rng, nin, 0.5, n - nin)
        p = os.path.join(d, "m%d.txt" % n)
        np.savetxt(p, m, fmt="%.6f")
        cases.append(("%d synthetic matches, 30%% outliers" % n, p, im, im))
    if os.path.exists(CARC):
        ic = os.path.join(d, "c.png")
        blank_png(ic, 657, 427)
        cases.append(("330 carcassonne matches", CARC, ic, ic))
    print("cv2 %s" % cv2.__version__)
    for label, mp, i0, i1 in cases:
        tc, tm = [], []
        for _ in range(a.runs):
            t0 = time.perf_counter()
            p = epirect.spawn([EXE, "--schedule", "exhaustive", "--iterations", "10000", i0, i1,
                               mp, os.path.join(d, "F.txt"), os.path.join(d, "i.txt")])
            tc.append(time.perf_counter() - t0)
            m = np.loadtxt(mp)
            t0 = time.perf_counter()
            F, mask = cv2.findFundamentalMat(m[:, 0:2], m[:, 2:4], cv2.USAC_MAGSAC, 1.0, 0.999,
                                             10000)
            tm.append(time.perf_counter() - t0)
        k = p.kv()
        print("%-38s orsa_fundamental %.3f s (%s inliers, %s iterations); USAC_MAGSAC %.3f s "
              "(%d inliers); ratio %.2f" % (label, statistics.median(tc), k.get("inliers"),
                                            k.get("iterations"), statistics.median(tm),
                                            int(mask.sum()), statistics.median(tc) /
                                            statistics.median(tm)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
