# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.verdict - one documented rule that says, for every method's
result, whether to trust it (good / usable / unusable, with its reasons),
and which method to use for the pair.

The rule reads only the figures the programs print (summary.json).  Each
test below gives a reason and a level; the verdict is the worst level.

  F (the same for every uncalibrated method):
    inliers < 15, or ORSA precision > 3 px                    -> unusable
    inliers < 40, inlier fraction < 0.3, precision > 1.5 px,
    or predicted rows error at the corners > 1 px             -> usable
    a lens likely but not proven (lens estimated, none kept: the search's
    best |lambda| >= 0.05 and <= 0.25, its NFA >= 5 orders better than the
    pinhole's, short of the model test's 20 + log10 of the lambdas tried) -> usable
    (measured: the raw chessboard rig's pairs 01, 06, 09, 13, which auto
    leaves pinhole with 1.4-2.9 px of rows error at the board, gain 6-19
    orders at lambda -0.06 to -0.15; the pinhole pairs gt-warped, books,
    the undistorted chessboard have |lambda| < 0.05 or gains of 1-8; the
    corridor of polarect is flagged, -0.05 and 7.5 orders - forced, its
    lens is -0.094 -, its truth unknown)
  rows error on the inliers (RMS, rectified pixels; polar: in image 0's
  pixels, its rows being angles), e = max(0.3, precision):
    > min(3 e, 2 px)                                          -> unusable
    > 1.5 e                                                   -> usable
  distortion of either image (rectify_metrics):
    |orthogonality - 90| > 20 deg, |midline ratio - 1| > 1,
    aspect ratio off by more than 3x                          -> unusable
    > 5 deg, > 0.15, off by more than 1.3x                    -> usable
  canvas: the smaller coverage of the canvas by an image < 0.15 -> unusable,
    < 0.5 -> usable
  quasi-Euclidean: its focal on a bound of the search ((w + h) / 3 or
    3 (w + h), within 1%)                                     -> usable
  dense matching (disparity): matched fraction < 0.1 -> usable

Every length in pixels above (precision, rows errors, the 2 px and 1 px
limits) is one of the images SIFT matched: when the matches were found on
reduced copies (run_demo.py --match-max-pixels; a 12 Mpx pair is matched at
3 Mpx), the figures in the inputs' pixels are divided by the reduction s
before the comparison (SIFT's localisation error grows with s), and printed
as they are.

The recommendation: the best verdict, and among equal verdicts the first of
PREFERENCE: the calibrated method when cameras are given (metric, exact),
then Loop-Zhang (no shear; lowest bad-pixel rate of the matcher on gt-warped,
scripts/bench_disparity.py), Gluckman-Nayar, Hartley, quasi-Euclidean,
polar.  No good or usable result: no recommendation, with the reason.
"""
import math

GOOD, USABLE, UNUSABLE = "good", "usable", "unusable"
LENS_LIKELY_LAMBDA = 0.05   # |lambda| of a likely lens: 5% of the half-diagonal at the corners
LENS_LIKELY_GAIN = 5.0      # orders of NFA over the pinhole
LENS_AUTO_MAX = 0.25        # er_fund_estimate.h's ER_LENS_AUTO_MAX
_RANK = {GOOD: 0, USABLE: 1, UNUSABLE: 2}
PREFERENCE = ["calibrated", "loop_zhang", "gluckman", "hartley", "quasi_euclidean", "polar"]


def _finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def match_scale(summary):
    """s >= 1: how much larger the inputs are than the copies SIFT matched
    (the larger of the two images' and axes' ratios; 1 without a record)."""
    s = 1.0
    for k in (0, 1):
        im, ms = summary.get("image%d" % k) or {}, summary.get("matched_size%d" % k) or []
        if len(ms) == 2 and ms[0] > 0 and ms[1] > 0 and im.get("w") and im.get("h"):
            s = max(s, im["w"] / float(ms[0]), im["h"] / float(ms[1]))
    return s


def f_reasons(summary):
    """The reasons that concern F, with their levels."""
    out = []
    n, m = summary.get("inliers", 0), summary.get("matches", 0)
    prec = summary.get("precision_px")
    s = match_scale(summary)
    if n < 15:
        out.append((UNUSABLE, "only %d inliers: F is not determined" % n))
    elif n < 40:
        out.append((USABLE, "%d inliers only: F is weakly determined" % n))
    if m and n / m < 0.3:
        out.append((USABLE, "%.0f%% of the matches are inliers" % (100.0 * n / m)))
    if _finite(prec) and prec > 3 * s:
        out.append((UNUSABLE, "ORSA's precision is %.1f px: the matches do not fit one "
                    "epipolar geometry" % prec))
    elif _finite(prec) and prec > 1.5 * s:
        out.append((USABLE, "ORSA's precision is %.1f px" % prec))
    unc = summary.get("rows_uncertainty_corner_px")
    if _finite(unc) and unc > 1 * s:
        out.append((USABLE, "F's predicted rows error reaches %.1f px at the corners" % unc))
    likely = likely_lens(summary)
    if likely:
        cand, d, gain, need = likely
        out.append((USABLE, "a lens distortion is likely (lambda %.2f, up to %.0f px at the "
                    "corners) but not proven (%.0f orders of evidence, the model test asks "
                    "%.0f): away from the matches the rows may be off by pixels; calibrate "
                    "the rig (OpenCV's files) or force the lens (orsa_fundamental "
                    "--distortion shared)" % (cand, d, gain, need)))
    return out


def likely_lens(summary):
    """A lens that auto refused but the search found (the rule above):
    (lambda, its displacement at the corners in px, its gain in orders, the
    orders the test asked), or None."""
    lens = summary.get("lens") or {}
    cand, nfa = lens.get("search_lambda"), lens.get("log10_nfa") or []
    if not (lens and lens.get("lambda") == 0 and _finite(cand) and
            LENS_LIKELY_LAMBDA <= abs(cand) and cand <= LENS_AUTO_MAX and len(nfa) == 2 and
            _finite(nfa[0]) and _finite(nfa[1]) and nfa[0] - nfa[1] >= LENS_LIKELY_GAIN):
        return None
    # its displacement at the corners: the division model at r = r0
    d = max(abs(cand) / (1 + cand) * 0.5 * math.hypot(summary[i]["w"], summary[i]["h"])
            for i in ("image0", "image1") if summary.get(i))
    return cand, d, nfa[0] - nfa[1], lens.get("min_gain", float("nan"))


def method_reasons(summary, name, m):
    """The reasons of one method's result (F's excepted)."""
    out = []
    prec = summary.get("precision_px")
    s = match_scale(summary)
    e = max(0.3 * s, prec if _finite(prec) else 0.3 * s)
    rms = (m.get("rect_error_px") or {}).get("rms")
    if name == "polar" and _finite(m.get("rect_error_input_rms_px")):
        # polar rows are angles: near the epipole a row is less than a pixel
        # of the original, far from it more - its error in image 0's pixels
        rms = m["rect_error_input_rms_px"]
    if _finite(rms):
        if rms > min(3 * e, 2 * s):
            out.append((UNUSABLE, "rows error %.2f px on the inliers" % rms))
        elif rms > 1.5 * e:
            out.append((USABLE, "rows error %.2f px on the inliers" % rms))
    orth = [abs(a - 90) for a in m.get("orthogonality_deg", []) if _finite(a)]
    mid = [abs(a - 1) for a in m.get("midline_length_ratio", []) if _finite(a)]
    asp = [max(a, 1 / a) for a in m.get("aspect_ratio", []) if _finite(a) and a > 0]
    o, q, a = max(orth or [0]), max(mid or [0]), max(asp or [1])
    for level, lim, word in ((UNUSABLE, (20, 1, 3), "strongly distorted"),
                             (USABLE, (5, 0.15, 1.3), "distorted")):
        what = [t for t, bad in (("sheared %.1f deg" % o, o > lim[0]),
                                 ("squashed %.0f%%" % (100 * q), q > lim[1]),
                                 ("stretched %.2fx" % a, a > lim[2])) if bad]
        if what:
            out.append((level, "the images are %s (%s)" % (word, ", ".join(what))))
            break
    vf = [v for v in (m.get("valid_fraction") or []) if _finite(v)]
    if vf and min(vf) < 0.15:
        out.append((UNUSABLE, "an image covers only %.0f%% of its canvas" % (100 * min(vf))))
    elif vf and min(vf) < 0.5:
        out.append((USABLE, "an image covers only %.0f%% of its canvas" % (100 * min(vf))))
    if name == "quasi_euclidean" and _finite(m.get("focal_px")):
        wh = summary["image0"]["w"] + summary["image0"]["h"]
        f = m["focal_px"]
        if abs(f - wh / 3) < 0.01 * wh / 3 or abs(f - 3 * wh) < 0.01 * 3 * wh:
            out.append((USABLE, "its focal length %.0f px sits on a bound of its search: "
                        "the pair is off its model" % f))
    dp = m.get("disparity") or {}
    if _finite(dp.get("valid_fraction")) and dp["valid_fraction"] < 0.1:
        out.append((USABLE, "the dense matcher matches only %.0f%% of the pixels"
                    % (100 * dp["valid_fraction"])))
    return out


def judge(summary):
    """Set summary["methods"][n]["verdict"] = {"level", "reasons"} for every
    result, and summary["recommendation"] = {"method", "reason"}."""
    fr = f_reasons(summary)
    best = None
    for name, m in summary["methods"].items():
        if m.get("status") != "ok":
            m["verdict"] = {"level": UNUSABLE, "reasons": ["the method failed"]}
            continue
        rs = ([] if name == "calibrated" else fr) + method_reasons(summary, name, m)
        level = max([GOOD] + [lv for lv, _ in rs], key=_RANK.get)
        m["verdict"] = {"level": level, "reasons": [r for _, r in rs]}
        key = (_RANK[level], PREFERENCE.index(name) if name in PREFERENCE else 99)
        if level != UNUSABLE and (best is None or key < best[0]):
            best = (key, name)
    if best:
        name = best[1]
        v = summary["methods"][name]["verdict"]
        summary["recommendation"] = {
            "method": name,
            "reason": "%s result%s" % (v["level"], (": " + "; ".join(v["reasons"]))
                                       if v["reasons"] else ", the first of the preference "
                                       "order among the good ones")}
    else:
        why = [r for _, r in fr if _ == UNUSABLE] or ["every result is unusable or failed"]
        summary["recommendation"] = {"method": None,
                                     "reason": "no reliable rectification: " + "; ".join(why)}
    return summary
