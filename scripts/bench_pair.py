#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""rectify_pair (the chain in one process) beside the chain of single
executables and beside OpenCV's script, at several sizes, on both scenes of
the project's data.

For each scene (books, demo/data; carcassonne, ../shared/data/ipol-orsa
when present) upsampled (bicubic, about pixel centres) to each size in Mpx,
three ways from two PNGs to a rectified pair written as two PNGs, run in
turn (A B C A B C ...: the ratios hold on a noisy machine), each with the
matching on copies of at most 3 Mpx (the demo's size; SIFT refuses more
than 7 Mpx per image):
  - rectify_pair --method hartley --frame input --max-pixels 3e6;
  - the same by its single executables: sift_match, orsa_fundamental,
    rectify_hartley --rect, warp_epipolar twice (the same files, tested by
    tests/test_rectify_pair.py);
  - OpenCV's script (--cv-python: a Python with cv2): imread, SIFT on
    copies of at most 3 Mpx (INTER_AREA), FLANN (4 trees, 32 checks) and
    Lowe's ratio 0.8, findFundamentalMat USAC_MAGSAC (1 px),
    stereoRectifyUncalibrated, warpPerspective and imwrite twice.
Printed: CPU (user + system of the processes) and wall time, medians of
--repeat runs, and the ratios to OpenCV's script.

    python3 scripts/bench_pair.py [--mpx 1 4 12 24] [--repeat 5]
                                  [--cv-python /tmp/cvenv/bin/python]
"""
import argparse
import os
import shutil
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "demo"))
import epirect  # noqa: E402
from bench_stages import CV_SCRIPT  # noqa: E402  (its F by USAC_MAGSAC: "magsac")

ROOT = epirect.ROOT
BIN = os.path.join(ROOT, "bin")
SCENES = {"books": [os.path.join(ROOT, "demo", "data", "books", n)
                    for n in ("left.png", "right.png")],
          "carcassonne": [epirect.shared_data("ipol-orsa", "carcassonne%d.jpg" % k)
                          for k in (1, 2)]}
MATCH_MAX_PIXELS = 3000000  # run_demo.py's



def tool(name):
    return os.path.join(BIN, name)


def make_pair(d, srcs, mpx):
    """srcs upsampled to about mpx Mpx (never reduced): two PNG paths, W, H."""
    pngs = []
    for k, src in enumerate(srcs):
        pngs.append(os.path.join(d, "src%d.png" % k))
        p = epirect.spawn([tool("to_png"), src, pngs[-1]])
        assert p.returncode == 0, p.stderr
    w, h = epirect.png_size(pngs[0])
    s = max(1.0, (mpx * 1e6 / (w * h)) ** 0.5)
    W, H = int(w * s), int(h * s)
    out = []
    for k in (0, 1):
        wk, hk = epirect.png_size(pngs[k])
        kx, ky = W / float(wk), H / float(hk)
        up = os.path.join(d, "up.txt")
        with open(up, "w") as f:
            f.write("%.17g 0 %.17g\n0 %.17g %.17g\n0 0 1\n" % (kx, 0.5 * kx - 0.5, ky,
                                                            0.5 * ky - 0.5))
        out.append(os.path.join(d, "im%d.png" % k))
        p = epirect.spawn([tool("warp_epipolar"), "--size", W, H, "--no-antialias", pngs[k], up,
                           out[-1]])
        assert p.returncode == 0, p.stderr
    return out, W, H


def one_process(d, ims):
    f = lambda n: os.path.join(d, n)  # noqa: E731
    return [epirect.spawn([tool("rectify_pair"), "--method", "hartley", "--frame", "input",
                           "--max-pixels", MATCH_MAX_PIXELS, ims[0], ims[1], f("p.txt"),
                           f("p0.png"), f("p1.png")])]


def chain(d, ims):
    f = lambda n: os.path.join(d, n)  # noqa: E731
    return [epirect.spawn(c) for c in (
        [tool("sift_match"), "--max-pixels", MATCH_MAX_PIXELS, ims[0], ims[1], f("m.txt")],
        [tool("orsa_fundamental"), ims[0], ims[1], f("m.txt"), f("F.txt"), f("i.txt")],
        [tool("rectify_hartley"), "--frame", "input", "--rect", f("c.txt"), ims[0], ims[1],
         f("F.txt"), f("i.txt"), f("H0.txt"), f("H1.txt")],
        [tool("warp_epipolar"), "--side", 0, ims[0], f("c.txt"), f("c0.png")],
        [tool("warp_epipolar"), "--side", 1, ims[1], f("c.txt"), f("c1.png")])]


def opencv(d, ims, cv_python):
    script = os.path.join(d, "cv_chain.py")
    with open(script, "w") as f:
        f.write(CV_SCRIPT)
    return [epirect.spawn([cv_python, script, ims[0], ims[1], os.path.join(d, "o0.png"),
                           os.path.join(d, "o1.png"), MATCH_MAX_PIXELS, "magsac"])]


def total(runs):
    """(CPU, wall) of one way's processes; a failure raised."""
    for p in runs:
        if p.returncode != 0:
            raise RuntimeError("%s: %s" % (os.path.basename(p.args[0]), p.stderr.strip()))
    return sum(p.cpu for p in runs), sum(p.wall for p in runs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mpx", type=float, nargs="+", default=[1, 4, 12, 24])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--cv-python", help="a Python with cv2 for OpenCV's script")
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="bench_pair_")
    ways = [("rectify_pair", one_process), ("the chain", chain)]
    if a.cv_python:
        ways.append(("OpenCV", lambda dd, ims: opencv(dd, ims, a.cv_python)))
    print("medians of %d runs; CPU = user + system of the processes, s; wall, s" % a.repeat)
    try:
        for scene, srcs in SCENES.items():
            if not all(os.path.exists(s) for s in srcs):
                print("== %s: absent (%s), skipped" % (scene, srcs[0]))
                continue
            for mpx in a.mpx:
                ims, W, H = make_pair(d, srcs, mpx)
                runs = {name: [] for name, _ in ways}
                for _ in range(a.repeat):
                    for name, fn in ways:
                        runs[name].append(total(fn(d, ims)))
                med = {name: (statistics.median(r[0] for r in v), statistics.median(r[1] for r in v))
                       for name, v in runs.items()}
                line = "== %s %dx%d (%.1f Mpx): " % (scene, W, H, W * H / 1e6)
                line += "; ".join("%s CPU %.2f wall %.2f" % (n, c, w) for n, (c, w) in med.items())
                print(line)
                ratios = ["rectify_pair / chain: CPU %.2f, wall %.2f" % (
                    med["rectify_pair"][0] / med["the chain"][0],
                    med["rectify_pair"][1] / med["the chain"][1])]
                if "OpenCV" in med:
                    for n in ("rectify_pair", "the chain"):
                        ratios.append("%s / OpenCV: CPU %.2f, wall %.2f" % (
                            n, med[n][0] / med["OpenCV"][0], med[n][1] / med["OpenCV"][1]))
                print("   " + "; ".join(ratios))
                sys.stdout.flush()
    finally:
        shutil.rmtree(d, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
