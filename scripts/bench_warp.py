#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Benchmark: warp_epipolar against OpenCV (cv2.imread, cv2.warpPerspective,
cv2.imwrite) on a 4000x3000 RGB PNG made from the default pair, for each
interpolation, whole processes (reading and writing the PNG included), as
ratios of medians; peak resident memory from GNU time -v.

    python scripts/bench_warp.py [--runs 5]     (a Python with cv2 and numpy)
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "bin", "warp_epipolar")
CV_SCRIPT = r'''
import sys, cv2, numpy as np
H = np.loadtxt(sys.argv[2])
im = cv2.imread(sys.argv[1], cv2.IMREAD_COLOR)
flag = {"bilinear": cv2.INTER_LINEAR, "bicubic": cv2.INTER_CUBIC}[sys.argv[4]]
out = cv2.warpPerspective(im, H, (im.shape[1], im.shape[0]), flags=flag)
cv2.imwrite(sys.argv[3], out)
'''


def timed(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-v"] + cmd, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(p.stderr)
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1))
    return dt, rss / 1024.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    d = tempfile.mkdtemp()
    big = os.path.join(d, "big.png")
    S = os.path.join(d, "S.txt")
    with open(S, "w") as f:  # 612x459 -> 4000x3000
        f.write("%.10f 0 %.10f\n0 %.10f %.10f\n0 0 1\n" % (
            4000 / 612, 0.5 * 4000 / 612 - 0.5, 3000 / 459, 0.5 * 3000 / 459 - 0.5))
    subprocess.run([EXE, "--size", "4000", "3000", "--interp", "bicubic",
                    os.path.join(ROOT, "demo/data/books/left.png"), S, big], check=True,
                   capture_output=True)
    Hr = os.path.join(d, "H.txt")
    with open(Hr, "w") as f:  # a rectification-like homography
        f.write("0.98 0.03 40\n-0.02 1.01 -25\n4e-6 -2e-6 1\n")
    script = os.path.join(d, "cvwarp.py")
    with open(script, "w") as f:
        f.write(CV_SCRIPT)
    in_mb = 4000 * 3000 * 3 / 2**20
    print("input 4000x3000 RGB; input + output images = %.0f MiB (8-bit)" % (2 * in_mb))
    for interp in ("bilinear", "bicubic", "spline"):
        tc, mc = [], 0
        for _ in range(a.runs):
            t, m = timed([EXE, "--interp", interp, big, Hr, os.path.join(d, "o.png")])
            tc.append(t)
            mc = max(mc, m)
        line = "%-8s warp_epipolar median %.3f s, peak RSS %.0f MiB (%.2fx in+out)" % (
            interp, statistics.median(tc), mc, mc / (2 * in_mb))
        if interp != "spline":
            tp, mp = [], 0
            for _ in range(a.runs):
                t, m = timed([sys.executable, script, big, Hr, os.path.join(d, "c.png"),
                              interp])
                tp.append(t)
                mp = max(mp, m)
            line += "; OpenCV median %.3f s, peak RSS %.0f MiB; ratio %.2f" % (
                statistics.median(tp), mp, statistics.median(tc) / statistics.median(tp))
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
