#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The chain stage by stage, beside OpenCV's, at several sizes.

The pair: carcassonne (../shared/data/ipol-orsa, the IPOL reference's pair)
when ../shared is there, else the books pair; upsampled (bicubic, about
pixel centres) to each size in Mpx.  For each size:

  - the whole demo (run_demo.py, every method, the defaults): CPU time (user
    + system, all processes), wall time, peak memory (the largest process);
  - one method as a user would chain it, ours: sift_match, orsa_fundamental,
    rectify_hartley, warp_epipolar twice (the full-size pair, no overlays),
    each a process: its CPU time and peak;
  - the same chain by an OpenCV script (--cv-python, a Python with cv2):
    imread, SIFT, FLANN with the OpenCV tutorial's settings and Lowe's ratio
    0.8, findFundamentalMat (RANSAC, 1 px), stereoRectifyUncalibrated,
    warpPerspective and imwrite twice; its CPU per stage and its peak;
  - both matching at the demo's size (copies of at most 3 Mpx, INTER_AREA
    for OpenCV) and at full size (up to SIFT's limit, 7 Mpx per image);
    the ratios ours / OpenCV of CPU and peak;
  - with --settings, our chain again with OpenCV's choices added one by one
    (sift_match --subpixel none, then warp_epipolar --no-antialias, then
    --interp bilinear): what each of our defaults costs.

Medians over --repeat runs.

    python3 scripts/bench_stages.py [--mpx 1 4 12 24] [--repeat 3]
                                    [--cv-python /path/to/venv/bin/python]
                                    [--no-demo] [--settings]
"""
import argparse
import os
import shutil
import statistics
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "demo"))
import epirect  # noqa: E402
BIN = os.path.join(ROOT, "bin")
BOOKS = [os.path.join(ROOT, "demo", "data", "books", n) for n in ("left.png", "right.png")]
CARC = [epirect.shared_data("ipol-orsa", "carcassonne%d.jpg" % k)
        for k in (1, 2)]
MATCH_MAX_PIXELS = 3000000   # run_demo.py's
SIFT_MAX_PIXELS = 7000000   # er_sift.h's

CV_SCRIPT = r'''
import resource, sys, time
t = time.process_time()
import cv2, numpy as np
a, b, o0, o1, mp = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5])
fm = cv2.USAC_MAGSAC if sys.argv[6:] == ["magsac"] else cv2.FM_RANSAC
cv2.setNumThreads(2)
def stage(name):
    global t
    now = time.process_time()
    print("stage %s %.4f %.1f" % (name, now - t,
                                 resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024))
    t = now
stage("import")
im = [cv2.imread(a, cv2.IMREAD_COLOR), cv2.imread(b, cv2.IMREAD_COLOR)]
g = [cv2.cvtColor(x, cv2.COLOR_BGR2GRAY) for x in im]
stage("read")
s = [1.0, 1.0]
for k in (0, 1):
    h, w = g[k].shape
    if mp > 0 and w * h > mp:
        s[k] = (w * h / mp) ** 0.5
        g[k] = cv2.resize(g[k], (int(w / s[k]), int(h / s[k])), interpolation=cv2.INTER_AREA)
sift = cv2.SIFT_create()
kd = [sift.detectAndCompute(x, None) for x in g]
stage("sift")
knn = cv2.FlannBasedMatcher(dict(algorithm=1, trees=4), dict(checks=32)).knnMatch(
    kd[0][1], kd[1][1], k=2)
good = [m for m, n in knn if m.distance < 0.8 * n.distance]
p0 = np.float32([kd[0][0][m.queryIdx].pt for m in good]) * s[0]
p1 = np.float32([kd[1][0][m.trainIdx].pt for m in good]) * s[1]
stage("match")
F, mask = cv2.findFundamentalMat(p0, p1, fm, 1.0, 0.999)
keep = mask.ravel() == 1
stage("F")
h, w = im[0].shape[:2]
ok, H0, H1 = cv2.stereoRectifyUncalibrated(p0[keep], p1[keep], F, (w, h))
stage("rectify")
cv2.imwrite(o0, cv2.warpPerspective(im[0], H0, (w, h)))
cv2.imwrite(o1, cv2.warpPerspective(im[1], H1, (w, h)))
stage("warp")
print("inliers=%d" % int(keep.sum()))
'''


def measured(cmd, out=None):
    """(CPU s, peak MB, wall s, exit code, stdout) of one process and its
    children (epirect.spawn)."""
    p = epirect.spawn(cmd)
    return p.cpu, p.peak_mb, p.wall, p.returncode, p.stdout


def whole(cmd):
    """The same for a tree of processes (the demo): CPU of all, peak of the
    largest (wait4 counts the descendants the child waited for)."""
    p = epirect.spawn(cmd)
    return p.cpu, p.peak_mb, p.wall, p.returncode


def make_pair(d, mpx):
    """The pair upsampled to about mpx Mpx: two PNG paths."""
    srcs = CARC if all(os.path.exists(p) for p in CARC) else BOOKS
    out = []
    for k, src in enumerate(srcs):
        png = os.path.join(d, "src%d.png" % k)
        assert epirect.spawn([os.path.join(BIN, "to_png"), src, png]).returncode == 0
        out.append(png)
    w, h = epirect.png_size(out[0])
    s = max(1.0, (mpx * 1e6 / (w * h)) ** 0.5)
    W, H = int(w * s), int(h * s)  # at most mpx
    ims = []
    for k in (0, 1):
        dst = os.path.join(d, "im%d_%d.png" % (k, W))
        kx, ky = W / float(w), H / float(h)
        Hm = os.path.join(d, "up.txt")
        with open(Hm, "w") as f:
            f.write("%.17g 0 %.17g\n0 %.17g %.17g\n0 0 1\n" % (kx, 0.5 * kx - 0.5, ky,
                                                            0.5 * ky - 0.5))
        assert epirect.spawn([os.path.join(BIN, "warp_epipolar"), "--size", W, H,
                              "--no-antialias", out[k], Hm, dst]).returncode == 0
        ims.append(dst)
    return ims, W, H, os.path.basename(srcs[0]).split(".")[0].rstrip("0123456789")


# The cost of our defaults: the chain again with OpenCV's choices, one by one
# (label, sift_match options, warp_epipolar options).
SETTINGS = [("no sub-pixel refinement", ["--subpixel", "none"], []),
            ("and no anti-aliasing", ["--subpixel", "none"], ["--no-antialias"]),
            ("and bilinear (OpenCV's settings)", ["--subpixel", "none"],
             ["--no-antialias", "--interp", "bilinear"])]


def ours(d, ims, W, H, mp, sift_opts=(), warp_opts=()):
    """The one-method chain, stage by stage: {stage: (CPU, peak)}."""
    f = lambda n: os.path.join(d, n)  # noqa: E731
    b = lambda n: os.path.join(BIN, n)  # noqa: E731
    st = {}
    st["match"] = measured([b("sift_match"), "--max-pixels", str(mp), *sift_opts, ims[0], ims[1],
                            f("m.txt")])
    st["F"] = measured([b("orsa_fundamental"), ims[0], ims[1], f("m.txt"), f("F.txt"),
                        f("i.txt")])
    st["rectify"] = measured([b("rectify_hartley"), "--frame", "input", ims[0], ims[1],
                              f("F.txt"), f("i.txt"), f("H0.txt"), f("H1.txt")])
    w = [measured([b("warp_epipolar"), *warp_opts, ims[k], f("H%d.txt" % k),
                   f("r%d.png" % k)])
         for k in (0, 1)]
    st["warp"] = (w[0][0] + w[1][0], max(w[0][1], w[1][1]), 0, max(w[0][3], w[1][3]), "")
    bad = [k for k, v in st.items() if v[3] != 0]
    return {k: (v[0], v[1]) for k, v in st.items()}, bad


def opencv(d, ims, cv_python, mp):
    """The OpenCV script, stage by stage: {stage: (CPU, peak so far)}, its
    process's total CPU and peak."""
    script = os.path.join(d, "cv_chain.py")
    with open(script, "w") as f:
        f.write(CV_SCRIPT)
    cpu, mb, _, rc, text = measured([cv_python, script, ims[0], ims[1], os.path.join(d, "c0.png"),
                                     os.path.join(d, "c1.png"), str(mp)])
    st = {}
    for line in text.splitlines():
        if line.startswith("stage "):
            _, name, c, m = line.split()
            st[name] = (float(c), float(m))
    # our stages: match = read + SIFT + matching (sift_match decodes too)
    out = {"match": (sum(st.get(k, (0, 0))[0] for k in ("import", "read", "sift", "match")),
                     st.get("match", (0, 0))[1])}
    for k in ("F", "rectify", "warp"):
        out[k] = st.get(k, (0, 0))
    return out, cpu, mb, rc


def med(runs, key, i):
    return statistics.median(r[key][i] for r in runs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mpx", type=float, nargs="+", default=[1, 4, 12, 24])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cv-python", help="a Python with cv2 for the OpenCV script")
    ap.add_argument("--no-demo", action="store_true", help="the chains alone")
    ap.add_argument("--settings", action="store_true",
                    help="also our chain with OpenCV's choices, one by one (the cost of ours)")
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="bench_stages_")
    try:
        for mpx in a.mpx:
            ims, W, H, name = make_pair(d, mpx)
            print("== %s %dx%d (%.1f Mpx), medians of %d" % (name, W, H, W * H / 1e6, a.repeat))
            if not a.no_demo:
                runs = []
                for r in range(a.repeat):
                    out = os.path.join(d, "demo")
                    shutil.rmtree(out, ignore_errors=True)
                    runs.append(whole([sys.executable, os.path.join(ROOT, "demo", "run_demo.py"),
                                       ims[0], ims[1], "--out", out]))
                print("   whole demo (all methods): CPU %.1f s, wall %.1f s, peak %.0f MB "
                      "(exit %d)" % (statistics.median(r[0] for r in runs),
                                     statistics.median(r[2] for r in runs),
                                     statistics.median(r[1] for r in runs), runs[-1][3]))
            for mp in (MATCH_MAX_PIXELS, 0):
                if mp == 0 and W * H > SIFT_MAX_PIXELS:
                    print("   full-size matching: over SIFT's %d Mpx per image, not run"
                          % (SIFT_MAX_PIXELS // 1000000))
                    continue
                if mp and W * H <= mp:
                    continue  # the same as full size
                label = "matching at %s" % ("%d Mpx" % (mp // 1000000) if mp else "full size")
                o = [ours(d, ims, W, H, mp) for _ in range(a.repeat)]
                so = [x[0] for x in o]
                tot = statistics.median(sum(v[0] for v in x.values()) for x in so)
                peak = statistics.median(max(v[1] for v in x.values()) for x in so)
                line = "   one method, %s: ours CPU %.2f s, peak %.0f MB%s" % (
                    label, tot, peak, (" (failed: %s)" % o[0][1]) if o[0][1] else "")
                stages = ["%s %.2f s / %.0f MB" % (k, med(so, k, 0), med(so, k, 1))
                          for k in ("match", "F", "rectify", "warp")]
                if a.cv_python:
                    c = [opencv(d, ims, a.cv_python, mp) for _ in range(a.repeat)]
                    ctot = statistics.median(x[1] for x in c)
                    cpeak = statistics.median(x[2] for x in c)
                    sc = [x[0] for x in c]
                    line += "; OpenCV CPU %.2f s, peak %.0f MB; ratios CPU %.2f, peak %.2f" % (
                        ctot, cpeak, tot / ctot, peak / cpeak)
                    stages = ["%s (OpenCV %.2f s / %.0f MB)" % (s, med(sc, k, 0), med(sc, k, 1))
                              for s, k in zip(stages, ("match", "F", "rectify", "warp"))]
                print(line)
                print("     stages (CPU / peak): " + "; ".join(stages))
                if a.settings:
                    for name, so_, wo in SETTINGS:
                        v = [ours(d, ims, W, H, mp, so_, wo)[0] for _ in range(a.repeat)]
                        t = statistics.median(sum(x[0] for x in r.values()) for r in v)
                        print("     %s: ours CPU %.2f s%s" % (
                            name, t, "; ratio %.2f" % (t / ctot) if a.cv_python else ""))
            sys.stdout.flush()
    finally:
        shutil.rmtree(d, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
