#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause
"""Large photos: what matching on reduced copies costs in accuracy, and the
demo's time and memory on a 6000x4000 pair.

    python3 scripts/bench_large.py [--mpx 12 24] [--budget 3e6] [--full-upto 7]
                                   [--demo-only | --no-demo]   (numpy)

Accuracy: each pair of ../shared/data/gt-warped is upsampled (bicubic, the
pixel-centre convention) to about MPX megapixels; its dense ground-truth
matches are scaled the same way.  sift_match at full size (up to --full-upto,
at most SIFT's 7 Mpx: 0.25 GB per Mpx and image) and with --max-pixels BUDGET, then
orsa_fundamental and rectify_loop_zhang: the dense vertical error RMS (in
pixels of the upsampled image, and divided by the zoom, in pixels of the
original pair), matches, inliers, sift_match's wall time and peak memory.

Demo: run_demo.py (all methods, the defaults) on the books pair upsampled to
6000x4000: wall and CPU time, peak memory of the largest process.
"""
import argparse
import json
import os
import shutil
import sys
import tempfile

import numpy as np

from benchlib import FRAME, dense_vertical, run
import epirect  # noqa: E402  (benchlib puts demo/ on the path)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
SHARED = epirect.shared_data("gt-warped")


def upsample(src, dst, k, w, h, d):
    """src zoomed by k (x' = (x + 0.5) k - 0.5) into a (round(k w), round(k h)) image."""
    H = os.path.join(d, "zoom.txt")
    np.savetxt(H, [[k, 0, 0.5 * k - 0.5], [0, k, 0.5 * k - 0.5], [0, 0, 1]])
    W, Hh = int(round(k * w)), int(round(k * h))
    run(os.path.join(BIN, "warp_epipolar"), "--size", W, Hh, "--interp", "bicubic",
        "--no-antialias", src, H, dst)
    return W, Hh


def measure_sift(im0, im1, g, d, budget):
    """sift_match (budget 0: full size) in a child of its own, for its peak memory."""
    m, F, inl = (os.path.join(d, n) for n in ("m.txt", "F.txt", "inl.txt"))
    H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
    p = epirect.spawn([os.path.join(BIN, "sift_match"), "--ratio", "0.8", "--max-pixels",
                       budget, im0, im1, m])
    secs, mb = p.wall, p.peak_mb
    if p.returncode != 0:
        return None
    k = run(os.path.join(BIN, "orsa_fundamental"), im0, im1, m, F, inl)
    run(os.path.join(BIN, "rectify_loop_zhang"), "--frame", FRAME, im0, im1, F, inl, H0, H1)
    dv = dense_vertical(np.loadtxt(H0), np.loadtxt(H1), g)
    return {"matches": sum(1 for _ in open(m)), "inliers": int(k["inliers"]),
            "dense_vertical_px": dv, "sift_s": float(secs), "sift_mb": float(mb)}


def accuracy(a):
    if not os.path.isdir(SHARED):
        print("bench_large: %s is absent: no accuracy figures" % SHARED)
        return
    d = tempfile.mkdtemp(prefix="bench_large_")
    try:
        print("pair      Mpx  zoom  matching          matches inliers  dense vert. RMS px "
              "(full / original px)  sift s  sift MB")
        for name in sorted(os.listdir(SHARED)):
            pdir = os.path.join(SHARED, name)
            truth = json.load(open(os.path.join(pdir, "truth.json")))
            w, h = truth["w"], truth["h"]
            g0 = np.loadtxt(os.path.join(pdir, "gt_matches.txt"))
            for mpx in a.mpx:
                k = (mpx * 1e6 / (w * h)) ** 0.5
                ims = []
                for s in (0, 1):
                    dst = os.path.join(d, "im%d.png" % s)
                    W, Hh = upsample(os.path.join(pdir, "im%d.png" % s), dst, k, w, h, d)
                    ims.append(dst)
                g = (g0 + 0.5) * k - 0.5
                for label, budget in (("full size", 0), ("reduced %.0fM" % (a.budget / 1e6),
                                                         a.budget)):
                    if budget == 0 and mpx > a.full_upto:
                        continue
                    r = measure_sift(ims[0], ims[1], g, d, budget)
                    if r is None:
                        print("%-9s %4.1f %5.2f  %-16s  failed" % (name, W * Hh / 1e6, k, label))
                        continue
                    print("%-9s %4.1f %5.2f  %-16s  %7d %7d  %8.3f / %.4f %27.1f %8.0f" % (
                        name, W * Hh / 1e6, k, label, r["matches"], r["inliers"],
                        r["dense_vertical_px"], r["dense_vertical_px"] / k, r["sift_s"],
                        r["sift_mb"]))
                    sys.stdout.flush()
    finally:
        shutil.rmtree(d, ignore_errors=True)


def demo(a):
    d = tempfile.mkdtemp(prefix="bench_large_demo_")
    try:
        src = os.path.join(ROOT, "demo", "data", "books")
        ims = []
        for s in ("left", "right"):
            H = os.path.join(d, "zoom.txt")
            kx, ky = 6000 / 612.0, 4000 / 459.0
            np.savetxt(H, [[kx, 0, 0.5 * kx - 0.5], [0, ky, 0.5 * ky - 0.5], [0, 0, 1]])
            dst = os.path.join(d, s + ".png")
            run(os.path.join(BIN, "warp_epipolar"), "--size", 6000, 4000, "--interp", "bicubic",
                "--no-antialias", os.path.join(src, s + ".png"), H, dst)
            ims.append(dst)
        out = os.path.join(d, "out")
        p = epirect.spawn([sys.executable, os.path.join(ROOT, "demo", "run_demo.py"), ims[0],
                           ims[1], "--out", out])
        wall, cpu, mb, rc, rest = p.wall, p.cpu, p.peak_mb, p.returncode, p.stdout
        s = json.load(open(os.path.join(out, "summary.json"))) if rc == 0 else {}
        ok = [n for n, m in s.get("methods", {}).items() if m["status"] == "ok"]
        print("demo on books upsampled to 6000x4000 (all methods, defaults): exit %s, "
              "wall %.1f s, CPU %.1f s, peak memory %.0f MB (largest process); methods ok: %s"
              % (rc, float(wall), float(cpu), float(mb), " ".join(ok)))
        for line in rest.splitlines():
            if "FAILED" in line:
                print("  " + line)
    finally:
        shutil.rmtree(d, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mpx", type=float, nargs="+", default=[12, 24])
    ap.add_argument("--budget", type=float, default=3e6)
    ap.add_argument("--full-upto", type=float, default=7)
    ap.add_argument("--demo-only", action="store_true")
    ap.add_argument("--no-demo", action="store_true")
    a = ap.parse_args()
    if not a.demo_only:
        accuracy(a)
    if not a.no_demo:
        demo(a)
    return 0


if __name__ == "__main__":
    sys.exit(main())
