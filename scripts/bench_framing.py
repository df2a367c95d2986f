#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Framing and disparity on every pair of ../shared/data and the demo's own:
for each pair x method x framing, the inliers lost (outside the canvas), the
fraction of each canvas covered by its image, the robust disparity range and
its width; with ground truth (gt-warped), the dense vertical error, the
fraction of the true disparities inside the robust range and the ratio of
its width to their 1st-99th percentile width.

    python3 scripts/bench_framing.py          (standard library only)

demo/epirect/survey.py measures; tests/test_framing.py pins what is stable.
"""
import os
import shutil
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "demo"))
import epirect  # noqa: E402
from epirect.survey import measure  # noqa: E402


def main():
    d = tempfile.mkdtemp(prefix="bench_framing_")
    try:
        rows = measure(epirect.Tools(), d)
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print("%-14s %-16s %-6s %5s %13s %19s %7s %9s %7s %6s" % (
        "pair", "method", "frame", "lost", "valid frac.", "disparity range", "width",
        "dense dy", "true in", "width/"))
    for r in rows:
        if "error" in r:
            print("%-14s %-16s %-6s  failed: %s" % (r["pair"], r.get("method", ""),
                                                     r.get("frame", ""), r["error"]))
            continue
        lo, hi = r["disparity"]
        extra = ("%9.3f %7.4f %6.2f" % (r["dense_vertical_px"], r["true_inside"],
                                         r["width_ratio"]) if "dense_vertical_px" in r else "")
        print("%-14s %-16s %-6s %5d %6.3f %6.3f %9.1f %9.1f %7.1f %s" % (
            r["pair"], r["method"], r["frame"], r["inliers_outside"], r["valid_fraction"][0],
            r["valid_fraction"][1], lo, hi, hi - lo, extra))
    return 0


if __name__ == "__main__":
    sys.exit(main())
