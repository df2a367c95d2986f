#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The demo stage by stage at several sizes: the books pair at its own size
(0.28 Mpx) and upsampled (bicubic, the pixel-centre convention) to 4 and 12
Mpx; for each, the wall time of every step as the demo reports it, and the
whole run's wall time, CPU time and peak memory (the largest process).

    python3 scripts/bench_stages.py [--mpx 0.28 4 12] [--method all]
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
            p = subprocess.run([sys.executable, "-c", CHILD, sys.executable,
                                os.path.join(ROOT, "demo", "run_demo.py"), ims[0], ims[1],
                                "--out", out, "--method", a.method],
                               capture_output=True, text=True)
            head, rest = p.stdout.split("\n", 1)
            wall, cpu, mb, rc = head.split()
            print("== %dx%d (%.2f Mpx): exit %s, wall %.1f s, CPU %.1f s, peak %.0f MB" % (
                W, H, W * H / 1e6, rc, float(wall), float(cpu), float(mb)))
            for line in rest.splitlines():
                m = STEP.match(line)
                if m:
                    print("   %-34s %7.2f s" % (m.group(1).rstrip(), float(m.group(2))))
    finally:
        shutil.rmtree(d, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
