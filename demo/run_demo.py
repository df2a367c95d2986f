#!/usr/bin/env python3
"""Demo: chain the executables on a pair, as the IPOL run command does.

    python3 demo/run_demo.py im0.png im1.png --out DIR [--ratio R]
        [--precision P] [--bin DIR]

Steps: sift_match -> orsa_fundamental.  Writes into DIR: input_0.png,
input_1.png, matches.txt, inliers.txt, F.txt, algo_info.txt.
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def step(name, cmd, log):
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.time() - t0
    if p.returncode != 0:
        msg = p.stderr.strip().splitlines()[0] if p.stderr.strip() else "failed"
        print("%-18s FAILED (%.2f s): %s" % (name, dt, msg))
        raise RuntimeError(msg)
    print("%-18s ok (%.2f s)" % (name, dt))
    log.append(p.stdout)
    return dict(l.split("=", 1) for l in p.stdout.splitlines() if "=" in l)


def main():
    ap = argparse.ArgumentParser(description="Epipolar rectification demo")
    ap.add_argument("im0")
    ap.add_argument("im1")
    ap.add_argument("--out", required=True)
    ap.add_argument("--ratio", type=float, default=0.8)
    ap.add_argument("--precision", type=float, default=0.0)
    ap.add_argument("--bin", default=os.path.join(ROOT, "bin"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    out = lambda n: os.path.join(a.out, n)
    b = lambda n: os.path.join(a.bin, n)
    shutil.copyfile(a.im0, out("input_0.png"))
    shutil.copyfile(a.im1, out("input_1.png"))
    log = []
    try:
        k1 = step("sift_match", [b("sift_match"), "--ratio", str(a.ratio),
                                 out("input_0.png"), out("input_1.png"),
                                 out("matches.txt")], log)
        k2 = step("orsa_fundamental", [b("orsa_fundamental"), "--precision",
                                       str(a.precision), out("input_0.png"),
                                       out("input_1.png"), out("matches.txt"),
                                       out("F.txt"), out("inliers.txt")], log)
    except RuntimeError as e:
        with open(out("demo_failure.txt"), "w") as f:
            f.write("The demo could not run: %s\n" % e)
        return 1
    with open(out("algo_info.txt"), "w") as f:
        for k, v in list(k1.items()) + list(k2.items()):
            f.write("%s=%s\n" % (k, v))
    print("results in %s" % os.path.abspath(a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
