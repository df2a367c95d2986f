#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The demo stage by stage at several sizes: the books pair at its own size
(0.28 Mpx) and upsampled (bicubic, the pixel-centre convention) to 4 and 12
Mpx; for each, the wall time of every step as the demo reports it, and the
whole run's wall time, CPU time and peak memory (the largest process).
Then, beside the same chain for one method (the demo with --method hartley:
SIFT, ORSA, Hartley, two warps and their composite), an OpenCV script doing
the same (SIFT, ratio test, findFundamentalMat RANSAC,
stereoRectifyUncalibrated, two warpPerspective, imwrite), run in the same
way, and the ratios of their CPU and wall times; skipped when no Python
with cv2 is given (--cv-python, e.g. a virtualenv's).

    python3 scripts/bench_stages.py [--mpx 0.28 4 12] [--method all]
                                    [--cv-python /path/to/venv/bin/python]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
BOOKS = os.path.join(ROOT, "demo", "data", "books")
STEP = re.compile(r"^(\s*\S.*?)\s+ok \((\d+\.\d+) s\)")

CHILD = ("import resource,subprocess,sys,time;t=time.time();"
         "p=subprocess.run(sys.argv[1:],capture_output=True,text=True);"
         "r=resource.getrusage(resource.RUSAGE_CHILDREN);"
         "print('%f %f %f %d'%(time.time()-t,r.ru_utime+r.ru_stime,r.ru_maxrss/1024,"
         "p.returncode));print(p.stdout)")


CV_SCRIPT = r'''
import sys, cv2, numpy as np
a, b, o0, o1 = sys.argv[1:5]
cv2.setNumThreads(2)
im = [cv2.imread(a, cv2.IMREAD_COLOR), cv2.imread(b, cv2.IMREAD_COLOR)]
g = [cv2.cvtColor(x, cv2.COLOR_BGR2GRAY) for x in im]
sift = cv2.SIFT_create()
kd = [sift.detectAndCompute(x, None) for x in g]
knn = cv2.FlannBasedMatcher(dict(algorithm=1, trees=4), dict(checks=32)).knnMatch(
    kd[0][1], kd[1][1], k=2)
good = [m for m, n in knn if m.distance < 0.8 * n.distance]
p0 = np.float32([kd[0][0][m.queryIdx].pt for m in good])
p1 = np.float32([kd[1][0][m.trainIdx].pt for m in good])
F, mask = cv2.findFundamentalMat(p0, p1, cv2.FM_RANSAC, 1.0, 0.999)
keep = mask.ravel() == 1
h, w = g[0].shape
ok, H0, H1 = cv2.stereoRectifyUncalibrated(p0[keep], p1[keep], F, (w, h))
cv2.imwrite(o0, cv2.warpPerspective(im[0], H0, (w, h)))
cv2.imwrite(o1, cv2.warpPerspective(im[1], H1, (w, h)))
print("inliers=%d" % int(keep.sum()))
'''


def measured(cmd):
    """(wall s, CPU s, peak MB, exit code, stdout) of a command and its children."""
    p = subprocess.run([sys.executable, "-c", CHILD] + cmd, capture_output=True, text=True)
    head, rest = p.stdout.split("\n", 1)
    wall, cpu, mb, rc = head.split()
    return float(wall), float(cpu), float(mb), int(rc), rest


def upsample(src, dst, w, h, W, H):
    kx, ky = W / float(w), H / float(h)
    Hm = dst + ".H.txt"
    with open(Hm, "w") as f:
        f.write("%.17g 0 %.17g\n0 %.17g %.17g\n0 0 1\n" % (kx, 0.5 * kx - 0.5, ky, 0.5 * ky - 0.5))
    subprocess.run([os.path.join(BIN, "warp_epipolar"), "--size", str(W), str(H), "--no-antialias",
                    src, Hm, dst], check=True, capture_output=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mpx", type=float, nargs="+", default=[0.28, 4, 12])
    ap.add_argument("--method", default="all")
    ap.add_argument("--cv-python", help="a Python with cv2 for the OpenCV script")
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="bench_stages_")
    try:
        for mpx in a.mpx:
            w, h = 612, 459
            s = (mpx * 1e6 / (w * h)) ** 0.5
            W, H = max(w, int(round(w * s))), max(h, int(round(h * s)))
            ims = []
            for n in ("left", "right"):
                dst = os.path.join(d, "%s_%d.png" % (n, W))
                if (W, H) == (w, h):
                    shutil.copyfile(os.path.join(BOOKS, n + ".png"), dst)
                else:
                    upsample(os.path.join(BOOKS, n + ".png"), dst, w, h, W, H)
                ims.append(dst)
            out = os.path.join(d, "out_%d" % W)
            demo = [sys.executable, os.path.join(ROOT, "demo", "run_demo.py"), ims[0], ims[1]]
            wall, cpu, mb, rc, rest = measured(demo + ["--out", out, "--method", a.method])
            print("== %dx%d (%.2f Mpx): exit %s, wall %.1f s, CPU %.1f s, peak %.0f MB" % (
                W, H, W * H / 1e6, rc, wall, cpu, mb))
            for line in rest.splitlines():
                m = STEP.match(line)
                if m:
                    print("   %-34s %7.2f s" % (m.group(1).rstrip(), float(m.group(2))))
            if not a.cv_python:
                continue
            script = os.path.join(d, "cv_chain.py")
            with open(script, "w") as f:
                f.write(CV_SCRIPT)
            ours = measured(demo + ["--out", out + "_h", "--method", "hartley"])
            cv = measured([a.cv_python, script, ims[0], ims[1], os.path.join(d, "c0.png"),
                           os.path.join(d, "c1.png")])
            print("   one method (hartley): ours wall %.1f s, CPU %.1f s, peak %.0f MB; "
                  "OpenCV script wall %.1f s, CPU %.1f s, peak %.0f MB (exit %d); ratios "
                  "CPU %.2f, wall %.2f; whole demo / OpenCV script CPU %.2f" % (
                      ours[0], ours[1], ours[2], cv[0], cv[1], cv[2], cv[3],
                      ours[1] / cv[1], ours[0] / cv[0], cpu / cv[1]))
    finally:
        shutil.rmtree(d, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
