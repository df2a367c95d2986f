#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Framing and disparity on every pair of ../shared/data and the demo's own:
for each pair x method x framing, the inliers lost (outside the canvas), the
fraction of each canvas covered by its image, the robust disparity range and
its width; with ground truth (gt-warped), the dense vertical error, the
fraction of the true disparities inside the robust range and the ratio of
its width to their 1st-99th percentile width.

    python3 scripts/bench_framing.py          (standard library only)

tests/test_framing.py runs the same function and pins what is stable.
"""
import math
import os
import shutil
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "demo"))
import epirect  # noqa: E402
import benchlib  # noqa: E402

SHARED = os.environ.get("ER_SHARED_DATA", os.path.join(os.path.dirname(ROOT), "shared", "data"))
METHODS = list(epirect.METHODS)
FRAMES = ("full", "valid", "input")


def pairs():
    """(name, im0, im1, ratio, dense ground truth file or None); absent data skipped."""
    out = [("books (demo)", os.path.join(ROOT, "demo", "data", "books", "left.png"),
            os.path.join(ROOT, "demo", "data", "books", "right.png"), 0.8, None)]
    cands = [("cones", "gt-warped/cones_dev/im0.png", "gt-warped/cones_dev/im1.png", 0.8,
              "gt-warped/cones_dev/gt_matches.txt"),
             ("moto", "gt-warped/moto_dev/im0.png", "gt-warped/moto_dev/im1.png", 0.8,
              "gt-warped/moto_dev/gt_matches.txt"),
             ("carcassonne", "ipol-orsa/carcassonne1.jpg", "ipol-orsa/carcassonne2.jpg", 0.6, None),
             ("chess-raw", "chess-raw/left06.jpg", "chess-raw/right06.jpg", 0.8, None),
             ("chessboard 03", "chessboard-calibrated/left03.png",
              "chessboard-calibrated/right03.png", 0.8, None)]
    for name, a, b, r, g in cands:
        if os.path.exists(os.path.join(SHARED, a)):
            out.append((name, os.path.join(SHARED, a), os.path.join(SHARED, b), r,
                        os.path.join(SHARED, g) if g else None))
    return out


def quantile(v, q):
    v = sorted(v)
    r = q * (len(v) - 1)
    i = int(math.floor(r))
    return v[-1] if i >= len(v) - 1 else v[i] + (r - i) * (v[i + 1] - v[i])


def apply(H, x, y):
    z = H[2][0] * x + H[2][1] * y + H[2][2]
    return ((H[0][0] * x + H[0][1] * y + H[0][2]) / z, (H[1][0] * x + H[1][1] * y + H[1][2]) / z)


def measure(t, d):
    """One row per pair x method x framing (dicts)."""
    rows = []
    for name, a, b, ratio, gt in pairs():
        ims = [benchlib.as_png(src, os.path.join(d, "in%d.png" % k))
               for k, src in enumerate((a, b))]
        m, F, inl = (os.path.join(d, n) for n in ("m.txt", "F.txt", "i.txt"))
        t.sift_match(ims[0], ims[1], m, ratio=ratio)
        try:
            t.orsa_fundamental(ims[0], ims[1], m, F, inl)
        except epirect.ToolError as e:
            rows.append({"pair": name, "error": e.message})
            continue
        dense = epirect.read_matches(gt) if gt else None
        for meth in METHODS:
            for fr in FRAMES:
                H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
                row = {"pair": name, "method": meth, "frame": fr}
                try:
                    k = t.rectify(meth, ims[0], ims[1], F, inl, H0, H1, frame=fr)
                except epirect.ToolError as e:
                    row["error"] = e.message
                    rows.append(row)
                    continue
                row.update({"inliers_outside": int(k["inliers_outside"]),
                            "valid_fraction": epirect.floats(k["valid_fraction"]),
                            "disparity": [float(k["disparity_min"]), float(k["disparity_max"])],
                            "disparity_raw": [float(k["disparity_raw_min"]),
                                              float(k["disparity_raw_max"])],
                            "output_size": k["output_size"]})
                if dense:
                    A, B = epirect.read_matrix(H0), epirect.read_matrix(H1)
                    dv, disp = 0, []
                    for x0, y0, x1, y1 in dense:
                        u0, v0 = apply(A, x0, y0)
                        u1, v1 = apply(B, x1, y1)
                        dv += (v0 - v1) ** 2
                        disp.append(u1 - u0)
                    lo, hi = row["disparity"]
                    row["dense_vertical_px"] = math.sqrt(dv / len(dense))
                    row["true_inside"] = sum(lo <= x <= hi for x in disp) / len(disp)
                    row["width_ratio"] = (hi - lo) / (quantile(disp, 0.99) - quantile(disp, 0.01))
                rows.append(row)
    return rows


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
