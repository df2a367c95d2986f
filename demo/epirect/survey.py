# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The framing survey (standard library only): on every pair of ../shared/data
and the demo's own, for each method x framing, the inliers lost (outside the
canvas), the fraction of each canvas its image covers, the robust disparity
range; with ground truth (gt-warped), the dense vertical error, the fraction
of the true disparities inside the range and the ratio of its width to their
1st-99th percentile width.  scripts/bench_framing.py prints it and
tests/test_framing.py pins what is stable."""
import math
import os

from .formats import apply_h, floats, read_matches, read_matrix
from .tools import METHODS, ROOT, ToolError, shared_data

SHARED = shared_data()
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
    """The q-quantile of v, linear between order statistics."""
    v = sorted(v)
    r = q * (len(v) - 1)
    i = int(math.floor(r))
    return v[-1] if i >= len(v) - 1 else v[i] + (r - i) * (v[i + 1] - v[i])


def _dense(row, H0, H1, dense):
    A, B = read_matrix(H0), read_matrix(H1)
    dv, disp = 0, []
    for x0, y0, x1, y1 in dense:
        u0, v0 = apply_h(A, x0, y0)
        u1, v1 = apply_h(B, x1, y1)
        dv += (v0 - v1) ** 2
        disp.append(u1 - u0)
    lo, hi = row["disparity"]
    row["dense_vertical_px"] = math.sqrt(dv / len(dense))
    row["true_inside"] = sum(lo <= x <= hi for x in disp) / len(disp)
    row["width_ratio"] = (hi - lo) / (quantile(disp, 0.99) - quantile(disp, 0.01))


def measure(t, d):
    """One row (a dict) per pair x method x framing; t an epirect.Tools, d a work folder."""
    rows = []
    for name, a, b, ratio, gt in pairs():
        ims = [t.as_png(src, os.path.join(d, "in%d.png" % k)) for k, src in enumerate((a, b))]
        m, F, inl = (os.path.join(d, n) for n in ("m.txt", "F.txt", "i.txt"))
        t.sift_match(ims[0], ims[1], m, ratio=ratio)
        try:
            t.orsa_fundamental(ims[0], ims[1], m, F, inl)
        except ToolError as e:
            rows.append({"pair": name, "error": e.message})
            continue
        dense = read_matches(gt) if gt else None
        for meth in METHODS:
            for fr in FRAMES:
                H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
                row = {"pair": name, "method": meth, "frame": fr}
                try:
                    k = t.rectify(meth, ims[0], ims[1], F, inl, H0, H1, frame=fr)
                except ToolError as e:
                    row["error"] = e.message
                    rows.append(row)
                    continue
                row.update({"inliers_outside": int(k["inliers_outside"]),
                            "valid_fraction": floats(k["valid_fraction"]),
                            "disparity": [float(k["disparity_min"]), float(k["disparity_max"])],
                            "disparity_raw": [float(k["disparity_raw_min"]),
                                              float(k["disparity_raw_max"])],
                            "output_size": k["output_size"]})
                if dense:
                    _dense(row, H0, H1, dense)
                rows.append(row)
    return rows
