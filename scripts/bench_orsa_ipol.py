#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""orsa_fundamental beside the IPOL reference ORSA (Moisan, Moulon, Monasse,
IPOL 2016, doi:10.5201/ipol.2016.147), on the same matches, same process
boundaries (each program reads its inputs and writes its inliers), in one
script: wall time (median of --runs), inliers, NFA, and on gt-warped the
dense epipolar RMS of each program's F over the ground-truth matches.

    python3 scripts/bench_orsa_ipol.py --ref PATH/demo_orsa_fundamental [--runs 9]

The reference is built from its published code (github.com/pmoulon/
IPOL_AC_RANSAC: cmake src && make demo_orsa_fundamental); it is not part of
this repository.  Our three schedules are timed (er_orsa.h): the default
(continued: the reference's own, then escapes), --schedule ipol (the
reference's own) and --schedule exhaustive.
"""
import argparse
import math
import os
import re
import shutil
import statistics
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
sys.path.insert(0, os.path.join(ROOT, "demo"))
import epirect  # noqa: E402
import benchlib  # noqa: E402
SHARED = epirect.shared_data()


def timed(cmd, runs):
    times, out = [], None
    for _ in range(runs):
        t = time.perf_counter()
        p = epirect.spawn(cmd)
        times.append(time.perf_counter() - t)
        if p.returncode != 0:
            raise RuntimeError("%s: %s" % (cmd[0], p.stderr.strip()[-300:]))
        out = p.stdout + p.stderr
    return statistics.median(times), out


def dense_rms(F, gt):
    s, n = 0.0, 0
    for x0, y0, x1, y1 in gt:
        l1 = [F[i][0] * x0 + F[i][1] * y0 + F[i][2] for i in range(3)]
        l0 = [F[0][j] * x1 + F[1][j] * y1 + F[2][j] for j in range(2)]
        r = x1 * l1[0] + y1 * l1[1] + l1[2]
        s += (r / math.hypot(l1[0], l1[1])) ** 2 + (r / math.hypot(l0[0], l0[1])) ** 2
        n += 2
    return math.sqrt(s / n)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ref", required=True, help="the reference's demo_orsa_fundamental")
    ap.add_argument("--runs", type=int, default=9)
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="bench_orsa_ipol_")
    t = epirect.Tools()
    cases = []
    car = os.path.join(SHARED, "ipol-orsa")
    if os.path.isdir(car):
        cases.append(("carcassonne", os.path.join(car, "carcassonne1.jpg"),
                      os.path.join(car, "carcassonne2.jpg"),
                      os.path.join(car, "carcassonne_all.txt"), None))
    for pair in ("cones_dev", "moto_dev"):
        g = os.path.join(SHARED, "gt-warped", pair)
        if os.path.isdir(g):
            m = os.path.join(d, pair + "_m.txt")
            t.sift_match(os.path.join(g, "im0.png"), os.path.join(g, "im1.png"), m, ratio=0.8)
            cases.append((pair, os.path.join(g, "im0.png"), os.path.join(g, "im1.png"), m,
                          epirect.read_matches(os.path.join(g, "gt_matches.txt"))))
    print("%-12s %-24s %8s %8s %9s %9s %8s %11s" % (
        "pair", "program", "median s", "inliers", "log10 NFA", "final NFA", "samples",
        "dense RMS px"))
    print("(final NFA: the output F over every distinct match, ambiguous ones included, "
          "as the reference counts; the reference's NFA is that already)")
    try:
        for name, i0, i1, m, gt in cases:
            pngs = [benchlib.as_png(src, os.path.join(d, "%s%d.png" % (name, k)))
                    for k, src in enumerate((i0, i1))]
            F, inl = os.path.join(d, "F.txt"), os.path.join(d, "inl.txt")
            rows = []
            for label, opt in (("orsa_fundamental", []),
                               ("orsa_fundamental ipol", ["--schedule", "ipol"]),
                               ("orsa_fundamental exh.", ["--schedule", "exhaustive"])):
                sec, out = timed([os.path.join(BIN, "orsa_fundamental")] + opt + pngs +
                                 [m, F, inl], a.runs)
                k = epirect.parse_kv(out)
                rows.append((label, sec, int(k["inliers"]), float(k["log10_nfa"]),
                             float(k["final_log10_nfa"]), k["iterations"],
                             dense_rms(epirect.read_matrix(F), gt) if gt else None))
            sec, out = timed([a.ref, "-r", "-t", "1", i0, i1, m, inl], a.runs)
            nfa = [float(v) for v in re.findall(r"nfa=(-?[\d.e+]+)", out)]
            Fm = re.search(r"F=\[([^\]]*)\]", out)
            Fr = [[float(v) for v in row.split()] for row in Fm.group(1).split(";")] if Fm else None
            # the reference prints F with x_a^T F x_b = 0 in its own order: ours is x1^T F x0
            Fr = [list(r) for r in zip(*Fr)] if Fr else None
            iters = re.findall(r"iter=(\d+)", out)
            rows.append(("IPOL reference", sec, len(epirect.read_matches(inl)),
                         nfa[-1] if nfa else float("nan"), nfa[-1] if nfa else float("nan"),
                         "<=" + (iters[-1] if iters else "?"),
                         dense_rms(Fr, gt) if gt and Fr else None))
            for label, sec, ninl, nf, fnf, it, dr in rows:
                print("%-12s %-24s %8.4f %8d %9.1f %9.1f %8s %11s" % (
                    name, label, sec, ninl, nf, fnf, it, "%.4f" % dr if dr is not None else "-"))
            print("%-12s ratio default / reference: %.2f" % (name, rows[0][1] / rows[-1][1]))
    finally:
        shutil.rmtree(d, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
