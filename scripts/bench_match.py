#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Descriptor matching at scale: sift_match with --matcher exact and flann on
a pair with about 20,000 keypoints per image (a random texture, upsampled
twice with bicubic interpolation, and a shifted copy), whole processes,
median of --runs; the matching time is the difference to a run with the
same images.

    python3 scripts/bench_match.py [--runs 3]
"""
import argparse
import os
import random
import shutil
import statistics
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
sys.path.insert(0, os.path.join(ROOT, "demo"))
import epirect  # noqa: E402
from epirect import write_png  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--size", type=int, default=360)
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="bench_match_")
    try:
        rng = random.Random(1)
        n = a.size
        small = os.path.join(d, "small.png")
        write_png(small, n, n, [rng.randrange(256) for _ in range(n * n)])
        ims = []
        for k, t in enumerate((0.0, 3.3)):
            H = os.path.join(d, "H%d.txt" % k)
            with open(H, "w") as f:
                f.write("2 0 %g\n0 2 %g\n0 0 1\n" % (0.5 + t, 0.5 + t / 2))
            out = os.path.join(d, "im%d.png" % k)
            assert epirect.spawn([os.path.join(BIN, "warp_epipolar"), "--size", 2 * n, 2 * n,
                                  small, H, out]).returncode == 0
            ims.append(out)
        res = {}
        for label, opt in (("exact", ["--matcher", "exact"]), ("flann", ["--matcher", "flann"]),
                           ("flann, 64 checks", ["--matcher", "flann", "--flann-checks", "64"])):
            times, kp = [], None
            for _ in range(a.runs):
                t = time.perf_counter()
                p = epirect.spawn([os.path.join(BIN, "sift_match")] + opt + ims +
                                  [os.path.join(d, "m.txt")])
                times.append(time.perf_counter() - t)
                assert p.returncode == 0, p.stderr
                kp = p.kv()
            res[label] = statistics.median(times)
            print("%-18s %.2f s (whole process)  keypoints %s / %s, matches %s" % (
                label, res[label], kp["keypoints0"], kp["keypoints1"], kp["matches"]))
        print("matching by FLANN saves %.2f s over the exhaustive search (%.2f s with 64 checks)"
              % (res["exact"] - res["flann"], res["exact"] - res["flann, 64 checks"]))
    finally:
        shutil.rmtree(d, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
