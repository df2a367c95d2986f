#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Benchmark: warp_epipolar against OpenCV (cv2.imread, cv2.warpPerspective,
cv2.imwrite) on a 4000x3000 RGB PNG made from the default pair, for each
interpolation: whole processes (reading and writing the PNG included) and
the resampling alone (warp_epipolar --timing against the time of
cv2.warpPerspective in the same process, both on --threads threads), as ratios of
medians, the two programs' runs interleaved; peak resident memory from GNU
time -v.

    python scripts/bench_warp.py [--runs 5] [--threads 2]   (a Python with cv2 and numpy)
"""
import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "demo"))
import epirect  # noqa: E402
EXE = os.path.join(ROOT, "bin", "warp_epipolar")
CV_SCRIPT = r'''
import sys, time, cv2, numpy as np
cv2.setNumThreads(int(sys.argv[5]))
H = np.loadtxt(sys.argv[2])
im = cv2.imread(sys.argv[1], cv2.IMREAD_COLOR)
flag = {"bilinear": cv2.INTER_LINEAR, "bicubic": cv2.INTER_CUBIC}[sys.argv[4]]
t = time.perf_counter()
out = cv2.warpPerspective(im, H, (im.shape[1], im.shape[0]), flags=flag)
print("resample_seconds=%.6f" % (time.perf_counter() - t))
cv2.imwrite(sys.argv[3], out)
'''


def timed(cmd):
    p = epirect.spawn(cmd)
    if p.returncode != 0:
        raise RuntimeError(p.stderr)
    return p.wall, p.peak_mb, float(p.kv()["resample_seconds"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2, help="of both programs (default 2)")
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="bench_warp_")
    try:
        return bench(d, a.runs, a.threads)
    finally:
        shutil.rmtree(d, ignore_errors=True)


def bench(d, runs, threads):
    big = os.path.join(d, "big.png")
    S = os.path.join(d, "S.txt")
    with open(S, "w") as f:  # 612x459 -> 4000x3000
        f.write("%.10f 0 %.10f\n0 %.10f %.10f\n0 0 1\n" % (
            4000 / 612, 0.5 * 4000 / 612 - 0.5, 3000 / 459, 0.5 * 3000 / 459 - 0.5))
    assert epirect.spawn([EXE, "--size", "4000", "3000", "--interp", "bicubic",
                          os.path.join(ROOT, "demo/data/books/left.png"), S,
                          big]).returncode == 0
    Hr = os.path.join(d, "H.txt")
    with open(Hr, "w") as f:  # a rectification-like homography
        f.write("0.98 0.03 40\n-0.02 1.01 -25\n4e-6 -2e-6 1\n")
    script = os.path.join(d, "cvwarp.py")
    with open(script, "w") as f:
        f.write(CV_SCRIPT)
    in_mb = 4000 * 3000 * 3 / 2**20
    print("input 4000x3000 RGB; input + output images = %.0f MiB (8-bit); %d thread(s)" % (
        2 * in_mb, threads))
    for interp in ("bilinear", "bicubic", "spline"):
        # the two programs' runs interleaved: the machine's drift touches both
        tc, kc, mc, tp, kp, mp = [], [], 0, [], [], 0
        for _ in range(runs):
            t, m, k = timed([EXE, "--timing", "--threads", str(threads), "--interp", interp,
                             big, Hr, os.path.join(d, "o.png")])
            tc.append(t)
            kc.append(k)
            mc = max(mc, m)
            if interp != "spline":
                t, m, k = timed([sys.executable, script, big, Hr, os.path.join(d, "c.png"),
                                 interp, str(threads)])
                tp.append(t)
                kp.append(k)
                mp = max(mp, m)
        line = ("%-8s warp_epipolar median %.3f s (resampling %.3f s), peak RSS %.0f MiB "
                "(%.2fx in+out)" % (interp, statistics.median(tc), statistics.median(kc), mc,
                                    mc / (2 * in_mb)))
        if tp:
            line += ("; OpenCV median %.3f s (warpPerspective %.3f s), peak RSS %.0f MiB; "
                     "ratios %.2f whole, %.2f resampling" % (
                         statistics.median(tp), statistics.median(kp), mp,
                         statistics.median(tc) / statistics.median(tp),
                         statistics.median(kc) / statistics.median(kp)))
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
