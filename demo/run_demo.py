#!/usr/bin/env python3
"""The demo: chain the executables on a pair, as the IPOL run command does.

    python3 demo/run_demo.py im0 im1 --out DIR
        [--method all|hartley|loop_zhang|gluckman|quasi_euclidean|calibrated]
        [--cameras P0.txt P1.txt] [--ratio R] [--precision P]
        [--frame full|valid|input] [--bin DIR]

Steps: to_png (JPEG, TIFF, BMP inputs; PNG are copied as they are) ->
sift_match -> orsa_fundamental -> each rectifier -> rectify_metrics ->
warp_epipolar (rectified images with epipolar lines and inliers, the same
lines on the original images) -> compose_pair (side-by-side composites).
'all' runs every uncalibrated method, and the calibrated one too when
--cameras is given.  A method that fails is reported with its reason and the
others still run; when the chain cannot run at all (too few matches, no
meaningful F), DIR/demo_failure.txt says why in a sentence and the exit
status is 1.

Writes into DIR: input_0.png, input_1.png, matches.txt, inliers.txt, F.txt,
inputs_matches.png, one folder per method (H0.txt, H1.txt, rectified_0.png,
rectified_1.png, original_0.png, original_1.png, composite.png), algo_info.txt
(key=value lines, as IPOL reads them), summary.json and index.html.
"""
import argparse
import html
import json
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import epirect  # noqa: E402

UNCALIBRATED = list(epirect.METHODS)
ALL_METHODS = UNCALIBRATED + ["calibrated"]
LINES = 12
TITLES = {"hartley": "Hartley", "loop_zhang": "Loop-Zhang", "gluckman": "Gluckman-Nayar",
          "quasi_euclidean": "Quasi-Euclidean", "calibrated": "Calibrated (Fusiello-Trucco-Verri)"}


class Progress:
    """One line per step, with its time."""

    def __init__(self):
        self.t0 = time.time()

    def step(self, name, fn, *args, **kw):
        t = time.time()
        try:
            r = fn(*args, **kw)
        except epirect.ToolError as e:
            print("%-32s FAILED (%.2f s): %s" % (name, time.time() - t, e.message), flush=True)
            raise
        print("%-32s ok (%.2f s)" % (name, time.time() - t), flush=True)
        return r


def user_sentence(message):
    """The failure of the chain, in words a user understands."""
    m = message.split(": ", 1)[-1]
    if "matches" in m and ("at least" in m or "distinct" in m):
        return ("Too few matches were found between the two images (%s). The images may "
                "show different scenes, or differ too much in viewpoint or lighting." % m)
    if "no meaningful" in m:
        return ("No fundamental matrix explains the matches better than chance (%s): the "
                "two images probably do not show the same scene." % m)
    if "degenerate" in m:
        return ("The matches do not determine the epipolar geometry (%s). Use a pair "
                "taken from two different positions of a scene that is not flat." % m)
    return "The demo could not run: %s" % message


def methods_to_run(method, cameras):
    if method == "all":
        return UNCALIBRATED + (["calibrated"] if cameras else [])
    if method == "calibrated" and not cameras:
        raise SystemExit("run_demo: --method calibrated needs --cameras P0.txt P1.txt")
    return [method]


def rectify_one(t, prog, name, a, out, sizes, entry):
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    f = lambda n: os.path.join(d, n)
    i0, i1 = os.path.join(out, "input_0.png"), os.path.join(out, "input_1.png")
    inl = os.path.join(out, "inliers.txt")
    t0 = time.time()
    if name == "calibrated":
        k = prog.step("rectify_calibrated", t.rectify_calibrated, i0, i1, a.cameras[0],
                      a.cameras[1], f("H0.txt"), f("H1.txt"), f("Pn0.txt"), f("Pn1.txt"),
                      frame=a.frame, matches=inl if os.path.exists(inl) else None)
    else:
        k = prog.step("rectify_" + name, t.rectify, name, i0, i1, os.path.join(out, "F.txt"),
                      inl, f("H0.txt"), f("H1.txt"), frame=a.frame)
    seconds = time.time() - t0
    size = [int(v) for v in k["output_size"].split()]
    if os.path.exists(inl):
        km = prog.step("  rectify_metrics", t.rectify_metrics, i0, i1, f("H0.txt"),
                       f("H1.txt"), inl)
    else:
        km = {}
    for side in (0, 1):
        prog.step("  warp_epipolar %d" % side, t.warp_epipolar,
                  (i0, i1)[side], f("H%d.txt" % side), f("rectified_%d.png" % side),
                  size=size, lines=LINES, inliers=inl if os.path.exists(inl) else None,
                  side=side, original=f("original_%d.png" % side))
    prog.step("  compose_pair", t.compose_pair, f("rectified_0.png"), f("rectified_1.png"),
              f("composite.png"), lines=LINES)
    entry.update({
        "status": "ok", "error": "",
        "H0": epirect.read_matrix(f("H0.txt")), "H1": epirect.read_matrix(f("H1.txt")),
        "output_size": size,
        "rect_error_px": {"mean": float(km.get("rect_error_mean_px", "nan")),
                          "rms": float(km.get("rect_error_rms_px", "nan")),
                          "max": float(km.get("rect_error_max_px", "nan"))},
        "orthogonality_deg": epirect.floats(km.get("orthogonality_deg", "nan nan")),
        "aspect_ratio": epirect.floats(km.get("aspect_ratio", "nan nan")),
        "area_ratio": epirect.floats(km.get("area_ratio", "nan nan")),
        "disparity_range": [float(km.get("disparity_min", "nan")),
                            float(km.get("disparity_max", "nan"))],
        "seconds": round(seconds, 4),
    })
    for key in ("focal_px", "final_error_px", "iterations"):
        if key in k:
            entry[key] = float(k[key])


def write_kv(path, items):
    with open(path, "w") as f:
        for k, v in items:
            f.write("%s=%s\n" % (k, v))


def num(v, fmt="%.3f"):
    return "-" if v is None or v != v else fmt % v


def write_index(out, summary):
    """A self-contained results page (relative links to the images)."""
    ok = [n for n, m in summary["methods"].items() if m["status"] == "ok"]
    cols = [  # (title, value of a method, lower is better)
        ("rect. error RMS (px)", lambda m: m["rect_error_px"]["rms"]),
        ("rect. error max (px)", lambda m: m["rect_error_px"]["max"]),
        ("|orthogonality - 90| (deg)",
         lambda m: max(abs(a - 90) for a in m["orthogonality_deg"])),
        ("|aspect ratio - 1|", lambda m: max(abs(a - 1) for a in m["aspect_ratio"])),
        ("|area ratio - 1|", lambda m: max(abs(a - 1) for a in m["area_ratio"])),
        ("disparity range (px)", lambda m: m["disparity_range"][1] - m["disparity_range"][0]),
        ("time (s)", lambda m: m["seconds"]),
    ]
    best = {}
    for i, (_, fn) in enumerate(cols):
        vals = [(fn(summary["methods"][n]), n) for n in ok]
        vals = [(v, n) for v, n in vals if v == v]
        if vals:
            best[i] = min(vals)[1]
    e = html.escape
    h = ["<!DOCTYPE html>", "<html><head><meta charset='utf-8'>",
         "<title>Epipolar rectification - results</title>",
         "<style>body{font-family:sans-serif;margin:1.5em;max-width:1400px}"
         "img{max-width:100%;border:1px solid #999}table{border-collapse:collapse}"
         "td,th{border:1px solid #aaa;padding:3px 8px;text-align:right}"
         ".best{font-weight:bold;background:#cfc}.failed{color:#a00}"
         ".pair{display:flex;gap:8px}.pair div{flex:1}</style></head><body>",
         "<h1>Epipolar rectification</h1>",
         "<p>Image 0: %dx%d, image 1: %dx%d. %d SIFT matches, %d inliers (ORSA). "
         "Epipole 0: %s, epipole 1: %s.</p>" % (
             summary["image0"]["w"], summary["image0"]["h"], summary["image1"]["w"],
             summary["image1"]["h"], summary["matches"], summary["inliers"],
             e(str(summary["epipole0"])), e(str(summary["epipole1"])))]
    if os.path.exists(os.path.join(out, "inputs_matches.png")):
        h.append("<h2>Input pair and matches (inliers green, outliers red)</h2>"
                 "<img src='inputs_matches.png' alt='input pair'>")
    if ok:
        n0 = ok[0]
        h.append("<h2>Original pair with epipolar lines (%s)</h2>" % e(TITLES[n0]))
        h.append("<div class='pair'><div><img src='%s/original_0.png' alt='original 0'></div>"
                 "<div><img src='%s/original_1.png' alt='original 1'></div></div>" % (n0, n0))
    h.append("<h2>Comparison</h2><table><tr><th>method</th>%s</tr>" %
             "".join("<th>%s</th>" % e(c[0]) for c in cols))
    for n, m in summary["methods"].items():
        if m["status"] != "ok":
            h.append("<tr><td>%s</td><td class='failed' colspan='%d' style='text-align:left'>"
                     "failed: %s</td></tr>" % (e(TITLES[n]), len(cols), e(m["error"])))
            continue
        cells = []
        for i, (_, fn) in enumerate(cols):
            v = fn(m)
            cells.append("<td%s>%s</td>" % (" class='best'" if best.get(i) == n else "",
                                            num(v, "%.4f" if i < 5 else "%.2f")))
        h.append("<tr><td>%s</td>%s</tr>" % (e(TITLES[n]), "".join(cells)))
    h.append("</table><p>Best value of each column in bold.</p>")
    for n, m in summary["methods"].items():
        h.append("<h2>%s</h2>" % e(TITLES[n]))
        if m["status"] != "ok":
            h.append("<p class='failed'>This method failed: %s</p>" % e(m["error"]))
            continue
        h.append("<p>Rectified pair (%dx%d each), %d epipolar lines, inliers as crosses:</p>"
                 % (m["output_size"][0], m["output_size"][1], LINES))
        h.append("<img src='%s/composite.png' alt='%s composite'>" % (n, n))
        h.append("<div class='pair'><div><img src='%s/original_0.png' alt='%s original 0'></div>"
                 "<div><img src='%s/original_1.png' alt='%s original 1'></div></div>" % (n, n, n, n))
    # a check of the page itself: the title says whether every image loaded
    h.append("<script>window.addEventListener('load',function(){var bad=[];"
             "var im=document.images;for(var i=0;i<im.length;i++){if(!im[i].complete||"
             "im[i].naturalWidth===0)bad.push(im[i].getAttribute('src'));}"
             "document.title=bad.length?'IMAGES BROKEN: '+bad.join(' '):"
             "'images ok: '+im.length;});</script>")
    h.append("</body></html>")
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write("\n".join(h) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description="Epipolar rectification demo")
    ap.add_argument("im0")
    ap.add_argument("im1")
    ap.add_argument("--out", required=True)
    ap.add_argument("--method", default="all", choices=["all"] + ALL_METHODS)
    ap.add_argument("--cameras", nargs=2, metavar=("P0.txt", "P1.txt"))
    ap.add_argument("--ratio", type=float, default=0.8,
                    help="SIFT ratio (default 0.8: the default pair needs it)")
    ap.add_argument("--precision", type=float, default=0.0)
    ap.add_argument("--frame", default="full", choices=["full", "valid", "input"])
    ap.add_argument("--bin", default=None)
    a = ap.parse_args(argv)
    t = epirect.Tools(a.bin)
    out = a.out
    os.makedirs(out, exist_ok=True)
    for stale in ("demo_failure.txt",):
        if os.path.exists(os.path.join(out, stale)):
            os.remove(os.path.join(out, stale))
    f = lambda n: os.path.join(out, n)
    prog = Progress()
    methods = methods_to_run(a.method, a.cameras)
    summary = {"methods": {}}
    try:
        for k, src in enumerate((a.im0, a.im1)):
            dst = f("input_%d.png" % k)
            with open(src, "rb") as fh:
                is_png = fh.read(8) == b"\x89PNG\r\n\x1a\n"
            if is_png:
                shutil.copyfile(src, dst)
                print("%-32s ok (PNG, copied)" % ("input %d" % k))
            else:
                prog.step("to_png %d" % k, t.to_png, src, dst)
        for k in (0, 1):
            w, h = epirect.png_size(f("input_%d.png" % k))
            summary["image%d" % k] = {"w": w, "h": h}
        need_f = any(m != "calibrated" for m in methods)
        km = prog.step("sift_match", t.sift_match, f("input_0.png"), f("input_1.png"),
                       f("matches.txt"), ratio=a.ratio)
        summary["matches"] = int(km["matches"])
        kf = {}
        try:
            kf = prog.step("orsa_fundamental", t.orsa_fundamental, f("input_0.png"),
                           f("input_1.png"), f("matches.txt"), f("F.txt"), f("inliers.txt"),
                           precision=a.precision)
        except epirect.ToolError:
            if need_f:  # the calibrated method alone does not need F
                raise
    except (epirect.ToolError, OSError) as e:
        msg = e.message if isinstance(e, epirect.ToolError) else str(e)
        with open(f("demo_failure.txt"), "w") as fh:
            fh.write(user_sentence(msg) + "\n")
        print("demo failed: see %s" % f("demo_failure.txt"))
        return 1
    summary["inliers"] = int(kf.get("inliers", 0))
    summary["F"] = epirect.read_matrix(f("F.txt")) if os.path.exists(f("F.txt")) else None
    summary["epipole0"] = kf.get("epipole0")
    summary["epipole1"] = kf.get("epipole1")
    summary["precision_px"] = float(kf.get("precision_px", "nan"))
    summary["log10_nfa"] = float(kf.get("log10_nfa", "nan"))
    if os.path.exists(f("inliers.txt")):
        # the input pair with all matches (outliers red, inliers green)
        try:
            I = os.path.join(out, "_identity.txt")
            with open(I, "w") as fh:
                fh.write("1 0 0\n0 1 0\n0 0 1\n")
            for side in (0, 1):
                t.warp_epipolar(f("input_%d.png" % side), I, f("_m%d.png" % side),
                                matches=f("matches.txt"), inliers=f("inliers.txt"), side=side,
                                interp="bilinear")
            prog.step("compose_pair (inputs)", t.compose_pair, f("_m0.png"), f("_m1.png"),
                      f("inputs_matches.png"))
        finally:
            for n in ("_identity.txt", "_m0.png", "_m1.png"):
                if os.path.exists(f(n)):
                    os.remove(f(n))
    for name in methods:
        entry = {"status": "failed", "error": ""}
        summary["methods"][name] = entry
        try:
            rectify_one(t, prog, name, a, out, summary, entry)
        except epirect.ToolError as e:
            entry["error"] = e.message
    with open(f("summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1, allow_nan=True)
    items = [("matches", summary["matches"]), ("inliers", summary["inliers"]),
             ("precision_px", kf.get("precision_px", "")), ("log10_nfa", kf.get("log10_nfa", "")),
             ("epipole0", summary["epipole0"]), ("epipole1", summary["epipole1"])]
    for n, m in summary["methods"].items():
        items.append((n + "_status", m["status"]))
        if m["status"] == "ok":
            items.append((n + "_rect_error_rms_px", "%.6g" % m["rect_error_px"]["rms"]))
            items.append((n + "_output_size", "%d %d" % tuple(m["output_size"])))
        else:
            items.append((n + "_error", m["error"]))
    write_kv(f("algo_info.txt"), items)
    write_index(out, summary)
    print("%-32s %.2f s" % ("total", time.time() - prog.t0))
    print("results: %s" % os.path.abspath(f("index.html")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
