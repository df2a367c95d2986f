# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.page - the demo's self-contained results page (relative links to
the images), filled into the template page.html."""
import html
import os
import string

from . import verdict

TITLES = {"hartley": "Hartley", "loop_zhang": "Loop-Zhang", "gluckman": "Gluckman-Nayar",
          "quasi_euclidean": "Quasi-Euclidean", "calibrated": "Calibrated (Fusiello-Trucco-Verri)",
          "polar": "Polar (Pollefeys-Koch-Van Gool)"}

# The comparison table: (title, value of a method, printf format); lower is better.
COLUMNS = [
    ("rect. error RMS (px)", lambda m: m["rect_error_px"]["rms"], "%.4f"),
    ("rect. error max (px)", lambda m: m["rect_error_px"]["max"], "%.4f"),
    ("|orthogonality - 90| (deg)", lambda m: max(abs(a - 90) for a in m["orthogonality_deg"]),
     "%.4f"),
    ("|aspect ratio - 1|", lambda m: max(abs(a - 1) for a in m["aspect_ratio"]), "%.4f"),
    ("|area ratio - 1|", lambda m: max(abs(a - 1) for a in m["area_ratio"]), "%.4f"),
    ("|midline length ratio - 1|",
     lambda m: max(abs(a - 1) for a in m.get("midline_length_ratio", [float("nan")])), "%.4f"),
    ("disparity range (px)", lambda m: m["disparity_range"][1] - m["disparity_range"][0], "%.2f"),
    ("unmatched by SGBM", lambda m: 1 - ((m.get("disparity") or {}).get("valid_fraction") or
                                         float("nan")), "%.3f"),
    ("time (s)", lambda m: m["seconds"], "%.2f"),
]

_e = html.escape


def _num(v, fmt):
    return "-" if v is None or v != v else fmt % v


def _level(m):
    return (m.get("verdict") or {}).get("level", "good" if not m.get("warnings") else "usable")


def _best(summary, ok):
    """Per column, the method with the lowest value among the good results
    (epirect.verdict), so that the marks agree with the verdicts."""
    best = {}
    for i, (_, fn, _) in enumerate(COLUMNS):
        vals = [(fn(summary["methods"][n]), n) for n in ok
                if _level(summary["methods"][n]) == "good"]
        vals = [(v, n) for v, n in vals if v == v]
        if len(vals) >= 2:  # a best needs a comparison
            best[i] = min(vals)[1]
    return best


def _pair(d, a, b, alt):
    return ("<div class='pair'><div><img src='%s/%s' alt='%s 0'></div>"
            "<div><img src='%s/%s' alt='%s 1'></div></div>" % (d, a, alt, d, b, alt))


def _disparity(n, m):
    """What a dense matcher makes of the method's pair: its preview and figures."""
    dp = m.get("disparity")
    if not dp:
        return ""
    if dp.get("error"):
        return "<p class='warning'>No disparity: %s</p>" % _e(dp["error"])
    lo, hi, step = dp["legend"]
    return ("<h3>Disparity (OpenCV's semi-global matcher)</h3><p>%.0f%% of the pixels "
            "matched (left-right checked), searched over %.1f to %.1f px (the inliers' robust "
            "range); dark blue %.1f px to yellow %.1f px, ticks every %g px, black: no match; "
            "computed on %dx%d copies.  16-bit file: <a href='%s/disparity.png'>disparity.png"
            "</a> (d = (v - 32768) / 16, 0 invalid).</p>"
            "<img src='%s/disparity_preview.png' alt='%s disparity'>"
            % (100 * dp["valid_fraction"], lo, hi, lo, hi, step, dp["matched_size"][0],
               dp["matched_size"][1], n, n, n))


def _cards(summary, ok):
    """One card per result, the recommended first, then the verdicts' order:
    the rectified pair at preview size, its verdict, three key figures."""
    rec = (summary.get("recommendation") or {}).get("method")
    rank = {"good": 0, "usable": 1, "unusable": 2}
    order = sorted(ok, key=lambda n: (n != rec, rank.get(_level(summary["methods"][n]), 3)))
    b = ["<div class='cards'>"]
    for n in order:
        m = summary["methods"][n]
        orth = [abs(a - 90) for a in m.get("orthogonality_deg", []) if a == a]
        dp = (m.get("disparity") or {}).get("valid_fraction")
        b.append("<div class='card%s'><a href='#%s'><img src='%s/composite.png' alt='%s'></a>"
                 "<div><b>%s</b>%s: <span class='v-%s'>%s</span><br>rows error %s px RMS; "
                 "shear %s deg; dense matcher %s</div></div>" % (
                     " rec" if n == rec else "", n, n, _e(TITLES[n]), _e(TITLES[n]),
                     " (recommended)" if n == rec else "", _level(m), _level(m),
                     _num(m["rect_error_px"]["rms"], "%.3f"),
                     _num(max(orth) if orth else None, "%.1f"),
                     "%.0f%% matched" % (100 * dp) if dp is not None else "-"))
    b.append("</div>")
    return "".join(b)


def render(out, summary, lines):
    """The page's HTML for the summary of a run written into out."""
    methods = summary["methods"]
    homog_ok = [n for n, m in methods.items() if m["status"] == "ok" and n != "polar"]
    if "polar" in methods and not homog_ok:  # the only result: shown first
        methods = dict([("polar", methods["polar"])] +
                       [(n, m) for n, m in methods.items() if n != "polar"])
    ok = [n for n, m in methods.items() if m["status"] == "ok"]
    best = _best(summary, ok)
    s = summary
    overview = ("Image 0: %dx%d, image 1: %dx%d. %d SIFT matches, %d inliers (ORSA). "
                "Epipole 0: %s, epipole 1: %s." % (
                    s["image0"]["w"], s["image0"]["h"], s["image1"]["w"], s["image1"]["h"],
                    s["matches"], s["inliers"], _e(str(s["epipole0"])), _e(str(s["epipole1"]))))
    lens = s.get("lens")
    if lens and lens["lambda"] != 0:
        lams = lens.get("lambdas") or [lens["lambda"]] * 2
        overview += (" Lens distortion found and removed: division model, lambda %s, "
                     "largest displacement %.1f px in image 0, %.1f px in image 1 (log10 NFA "
                     "%.1f with it, %.1f without)." % (
                         "%.4f (the same for both images)" % lams[0] if lams[0] == lams[1]
                         else "%.4f and %.4f (one per image)" % tuple(lams),
                         lens["displacement_px"][0], lens["displacement_px"][1],
                         lens["log10_nfa"][1], lens["log10_nfa"][0]))
    elif lens and verdict.likely_lens(s):
        overview += (" No lens distortion kept (pinhole model kept by the NFA test), though "
                     "one is likely: lambda %.2f, see the verdict." % verdict.likely_lens(s)[0])
    elif lens:
        overview += " No lens distortion found (pinhole model kept by the NFA test)."
    if s.get("matched_size0") and s["matched_size0"] != [s["image0"]["w"], s["image0"]["h"]]:
        overview += (" SIFT ran on copies reduced to %dx%d and %dx%d (the matches are taken "
                     "back to the full images)." % tuple(s["matched_size0"] + s["matched_size1"]))
    b = []
    rec = s.get("recommendation")
    if rec:
        if rec.get("method"):
            m = s["methods"][rec["method"]]
            b.append("<div class='recommend' id='recommendation'><b>Recommended: %s</b> - %s.%s"
                     "</div>" % (_e(TITLES[rec["method"]]), _e(rec["reason"]),
                                 " <a href='#%s'>See it below.</a>" % rec["method"]))
        else:
            b.append("<div class='recommend none' id='recommendation'><b>%s.</b></div>"
                     % _e(rec["reason"][:1].upper() + rec["reason"][1:]))
    if ok:
        b.append(_cards(s, ok))
    if os.path.exists(os.path.join(out, "inputs_matches.png")):
        b.append("<h2>Input pair and matches (inliers green, outliers red)</h2>"
                 "<img src='inputs_matches.png' alt='input pair'>")
    shown = sorted((n for n in ok if methods[n].get("kind") != "polar"),
                   key=lambda n: bool(methods[n].get("warnings")))  # undistorted first
    if shown:
        b.append("<h2>Original pair with epipolar lines (%s)</h2>" % _e(TITLES[shown[0]]))
        b.append(_pair(shown[0], "original_0.png", "original_1.png", "original"))
    b.append("<h2>Comparison</h2><table><tr><th>method</th><th>verdict</th>%s</tr>" %
             "".join("<th>%s</th>" % _e(c[0]) for c in COLUMNS))
    for n, m in methods.items():
        if m["status"] != "ok":
            b.append("<tr><td>%s</td><td class='failed' colspan='%d' style='text-align:left'>"
                     "failed: %s</td></tr>" % (_e(TITLES[n]), len(COLUMNS) + 1, _e(m["error"])))
            continue
        cells = "".join("<td%s>%s</td>" % (" class='best'" if best.get(i) == n else "",
                                           _num(fn(m), fmt))
                        for i, (_, fn, fmt) in enumerate(COLUMNS))
        b.append("<tr><td>%s</td><td class='v-%s'>%s</td>%s</tr>"
                 % (_e(TITLES[n]), _level(m), _level(m), cells))
    b.append("</table><p>Verdict: good, usable (read the reasons) or unusable, by one rule "
             "for every method (demo/epirect/verdict.py).  Best value of each column in bold, "
             "among the good results (when there are two at least).  Rows error: |y0' - y1'| "
             "of the inliers after rectification; orthogonality, aspect, area, midline: how "
             "much each image is sheared, stretched, scaled, squashed; disparity range: the "
             "search a stereo matcher needs; unmatched by SGBM: the fraction of pixels OpenCV's "
             "semi-global matcher leaves without a disparity.</p>")
    for n, m in methods.items():
        b.append("<h2 id='%s'>%s</h2>" % (n, _e(TITLES[n])))
        if m["status"] != "ok":
            b.append("<p class='failed'>This method failed: %s</p>" % _e(m["error"]))
            continue
        v = m.get("verdict")
        if v:
            b.append("<p class='v-%s'>Verdict: <b>%s</b>%s</p>" % (
                v["level"], v["level"], (": " + _e("; ".join(v["reasons"])) + ".")
                if v["reasons"] else "."))
        for w in m.get("warnings", []):
            b.append("<p class='warning'>Warning: %s</p>" % _e(w))
        if m.get("kind") == "polar":
            vf = m.get("valid_fraction") or [float("nan")] * 2
            b.append("<p>Polar rectification: each row is one pair of corresponding epipolar "
                     "half-lines, each column a distance to the epipole (%dx%d and %dx%d%s; %.0f%% "
                     "and %.0f%% image; minimum local scale %.2f: no pixel compressed; inlier "
                     "row error %s px in the original, %s output rows).  %s</p>"
                     % (m["output_size"][0], m["output_size"][1], m["output_size1"][0],
                        m["output_size1"][1], ", computed on the display copies of the inputs"
                        if m.get("on_display_copies") else "", 100 * vf[0], 100 * vf[1],
                        m["min_local_scale"], _num(m.get("rect_error_input_rms_px"), "%.3f"),
                        _num(m["rect_error_px"]["rms"], "%.3f"),
                        ("Maps back to the originals: <a href='%s/map0.txt'>map0.txt</a>, "
                         "<a href='%s/map1.txt'>map1.txt</a>." % (n, n)) if m.get("full_size")
                        else "The full-size polar pair is written when this method is the "
                        "recommended one (or with --full-size all)."))
            b.append("<img src='%s/composite.png' alt='%s composite'>" % (n, n))
            b.append(_disparity(n, m))
            continue
        vf = m.get("valid_fraction") or [float("nan")] * 2
        b.append("<p>Rectified pair (%dx%d each, framing '%s': %.0f%% and %.0f%% of the "
                 "canvases covered by the images, %d inliers outside; image 1 moved by %s px "
                 "so that the disparities are centred on 0), %d epipolar lines, inliers as "
                 "crosses.  Disparity x1' - x0' of the inliers: %s to %s px (robust range, "
                 "raw %s to %s).</p>"
                 % (m["output_size"][0], m["output_size"][1], _e(str(m.get("frame", ""))),
                    100 * vf[0], 100 * vf[1], m.get("inliers_outside", 0),
                    _num(m.get("frame_shift_px"), "%.1f"), lines,
                    _num(m["disparity_range"][0], "%.1f"), _num(m["disparity_range"][1], "%.1f"),
                    _num((m.get("disparity_raw") or [None])[0], "%.1f"),
                    _num((m.get("disparity_raw") or [None, None])[1], "%.1f")))
        b.append("<img src='%s/composite.png' alt='%s composite'>" % (n, n))
        b.append(_disparity(n, m))
        b.append(_pair(n, "original_0.png", "original_1.png", n + " original"))
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "page.html")) as f:
        tpl = string.Template(f.read())
    return tpl.substitute(overview=overview, body="\n".join(b))
