# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""make figures, reduced (scripts/figures.py --quick): the shape of every
result the papers claim."""
import json
import os
import sys

from testlib import ROOT, Skip, tmpdir
import epirect  # noqa: E402  (testlib puts demo/ on the path)


def test_figures_quick():
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError:
        raise Skip("matplotlib and numpy are needed (scripts/install_deps.sh --test)")
    out = os.path.join(tmpdir(), "figures")
    p = epirect.spawn([sys.executable, os.path.join(ROOT, "scripts", "figures.py"), "--quick",
                       "--out", out], timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    r = json.load(open(os.path.join(out, "results.json")))
    # seed 001 Figs. 4-5: rows equal after rectification
    for name, v in r["rigs"].items():
        assert v["max_row_difference_px"] < 1e-6, (name, v)
        assert v["Pn_vs_H_px"] < 1e-6, (name, v)
    assert r["chessboard_rect_error_rms_px"] < 0.3
    # seed 001 Figs. 8-9: rectification adds no appreciable error (within 10%)
    for name, kinds in r["reconstruction"].items():
        for kind, v in kinds.items():
            for lev, a, b in zip(v["levels"], v["original"], v["rectified"]):
                if lev > 0:
                    assert abs(b - a) <= 0.1 * a, (name, kind, lev, a, b)
    # the Sport table, with the printed code, to the printed precision
    printed = "as printed, [A2,R2,t2] = art(Po1)"
    assert r["sport"][printed] < 2e-3, r["sport"]
    assert r["sport"]["corrected, art(Po2)"] > 2 * r["sport"][printed], r["sport"]
    assert r["chessboard03_rect_error_rms_px"] < 0.3
    # seed 000 §4.2.2: normalization lowers the 8-point error
    n = r["normalization"]
    for a, b in zip(n["normalized"], n["unnormalized"]):
        assert a < b, n
    # ORSA recovers the inliers at moderate outlier ratios
    for ratio, rec in zip(r["orsa"]["ratios"], r["orsa"]["recall"]):
        assert ratio > 0.6 or rec > 0.9, r["orsa"]
    assert any(x["method"] == "loop_zhang" and x["rect_error_rms_px"] < 1
               for x in r["comparison"])
    for f in ("REPORT.md", "seed001_fig4_general.png", "seed001_fig5_nearly_rectified.png",
              "seed001_fig6_chessboard01.png",
              "seed001_fig7_chessboard03.png", "seed001_fig8_9_reconstruction.png",
              "seed000_fig6_books_loop_zhang.png", "seed000_methods_compared.png",
              "seed000_8point_normalization.png", "seed000_orsa_recall.png"):
        assert os.path.getsize(os.path.join(out, f)) > 1000, f
