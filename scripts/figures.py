#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Reproduce the figures and tables of the two papers (make figures).

    python3 scripts/figures.py [--out figures] [--quick]

Writes PNG figures and REPORT.md (every number, and the command that made
it) into --out, and results.json (the figures' numbers, read by the test).
--quick runs a reduced version (fewer trials and points) for the test suite.
Images are made by the project's executables through demo/epirect/; plots
with matplotlib; the synthetic experiments use numpy.

Seed 001 (Fusiello, Trucco, Verri): Figs. 4-5 (synthetic rigs), Figs. 6-7
(their kind, on the chessboard pair), Figs. 8-9 (reconstruction error against
noise, from original and rectified coordinates), the Sport table.
Seed 000 (Monasse, Morel, Tang): Fig. 6 for every rectifier, the methods
compared on every available pair, the 8-point algorithm with and without
normalization against noise, ORSA's inlier recall against the outlier ratio.
"""
import argparse
import os
import sys
import tempfile
import time

from figlib import ROOT, Report
from figures_seed000 import fig6_and_comparison, fig_fundamental
from figures_seed001 import fig_chessboard, fig_reconstruction, fig_synthetic_rigs, sport_table


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "figures"))
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rep = Report(a.out)
    t0 = time.time()
    rep.lines += ["# Figures and tables of the two papers", "",
                  "Made by `python3 scripts/figures.py%s` (`make figures`)." % (
                      " --quick" if a.quick else ""),
                  "Seed 000: Monasse, Morel, Tang, *Epipolar rectification*; seed 001: "
                  "Fusiello, Trucco, Verri, *A compact algorithm for rectification of stereo "
                  "pairs*."]
    tmp = tempfile.mkdtemp(prefix="er_fig_")
    steps = [("seed 001 Figs. 4-5", lambda: fig_synthetic_rigs(rep, tmp, a.quick)),
             ("seed 001 Fig. 6", lambda: fig_chessboard(rep, tmp, "01", 6)),
             ("seed 001 Fig. 7", lambda: fig_chessboard(rep, tmp, "03", 7)),
             ("seed 001 Figs. 8-9", lambda: fig_reconstruction(rep, tmp, a.quick)),
             ("seed 001 Sport table", lambda: sport_table(rep, tmp)),
             ("seed 000 Fig. 6 and comparison", lambda: fig6_and_comparison(rep, tmp, a.quick)),
             ("seed 000 F", lambda: fig_fundamental(rep, tmp, a.quick))]
    for name, fn in steps:
        t = time.time()
        fn()
        print("%-34s %.1f s" % (name, time.time() - t), flush=True)
    rep.p("")
    rep.p("Total time: %.0f s." % (time.time() - t0))
    rep.write()
    print("figures and REPORT.md in %s" % a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
