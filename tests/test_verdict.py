# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.verdict: every threshold of the rule tested on both sides with
crafted summaries; the recommendation's order; the recommendation on the
default pair and on the calibrated chessboard."""
import copy
import json
import os
import sys

from testlib import DEMO_DATA, ROOT, tmpdir
import epirect  # noqa: E402  (testlib puts demo/ on the path)

sys.path.insert(0, os.path.join(ROOT, "demo"))
from epirect import verdict  # noqa: E402


def good_method():
    return {"status": "ok", "rect_error_px": {"rms": 0.2, "max": 0.5},
            "orthogonality_deg": [90.0, 90.0], "midline_length_ratio": [1.0, 1.0],
            "aspect_ratio": [1.0, 1.0], "valid_fraction": [0.9, 0.9],
            "disparity": {"valid_fraction": 0.8}}


def summary(**kw):
    s = {"matches": 200, "inliers": 150, "precision_px": 0.5, "rows_uncertainty_corner_px": 0.1,
         "image0": {"w": 640, "h": 480}, "methods": {"loop_zhang": good_method()}}
    s.update(kw)
    return s


def lens(search_lambda, gain, kept=0):
    """summary["lens"] of run_demo.py: the search's best lambda, its gain in
    orders over the pinhole, the lens kept (0: refused by auto's test)."""
    return {"lambda": kept, "lambdas": [kept, kept], "search_lambda": search_lambda,
            "log10_nfa": [-400.0, -400.0 - gain], "min_gain": 21.7}


def test_likely_lens_refused():
    """The reason names the lens, its displacement at the corners (lambda
    -0.15 on 640x480: 0.15 / 0.85 x 400 = 71 px) and the way out; a kept
    lens, or no lens estimated (None), gives no such reason."""
    s = verdict.judge(copy.deepcopy(summary(lens=lens(-0.15, 12))))
    why = " ".join(s["methods"]["loop_zhang"]["verdict"]["reasons"])
    assert "lambda -0.15" in why and "71 px" in why and "--distortion shared" in why, why
    assert level(summary(lens=lens(-0.15, 30, kept=-0.15))) == "good"
    assert level(summary(lens=None)) == "good"


def level(s, name="loop_zhang"):
    return verdict.judge(copy.deepcopy(s))["methods"][name]["verdict"]["level"]


def with_method(**kw):
    m = good_method()
    m.update(kw)
    return summary(methods={"loop_zhang": m})


def test_every_threshold_both_sides():
    assert level(summary()) == "good"
    cases = [  # (summary just inside, just outside, the level outside)
        (summary(inliers=40, matches=100), summary(inliers=39, matches=100), "usable"),
        (summary(inliers=15, matches=40), summary(inliers=14, matches=40), "unusable"),
        (summary(matches=100, inliers=40), summary(matches=140, inliers=41), "usable"),
        (summary(precision_px=1.5), summary(precision_px=1.51), "usable"),
        (summary(precision_px=3.0), summary(precision_px=3.01), "unusable"),
        (summary(rows_uncertainty_corner_px=1.0), summary(rows_uncertainty_corner_px=1.01),
         "usable"),
        # rows error against e = max(0.3, precision) = 0.5: 1.5 e, then min(3 e, 2)
        (with_method(rect_error_px={"rms": 0.75}), with_method(rect_error_px={"rms": 0.76}),
         "usable"),
        (with_method(rect_error_px={"rms": 1.5}), with_method(rect_error_px={"rms": 1.51}),
         "unusable"),
        (with_method(orthogonality_deg=[90, 95]), with_method(orthogonality_deg=[90, 95.1]),
         "usable"),
        (with_method(orthogonality_deg=[110, 90]), with_method(orthogonality_deg=[110.1, 90]),
         "unusable"),
        (with_method(midline_length_ratio=[1.15, 1]), with_method(midline_length_ratio=[1.16, 1]),
         "usable"),
        (with_method(midline_length_ratio=[2.0, 1]), with_method(midline_length_ratio=[2.01, 1]),
         "unusable"),
        (with_method(aspect_ratio=[1.3, 1]), with_method(aspect_ratio=[1.31, 1]), "usable"),
        (with_method(aspect_ratio=[1 / 3.0, 1]), with_method(aspect_ratio=[0.33, 1]), "unusable"),
        (with_method(valid_fraction=[0.5, 0.9]), with_method(valid_fraction=[0.49, 0.9]),
         "usable"),
        (with_method(valid_fraction=[0.15, 0.9]), with_method(valid_fraction=[0.14, 0.9]),
         "unusable"),
        (with_method(disparity={"valid_fraction": 0.1}),
         with_method(disparity={"valid_fraction": 0.09}), "usable"),
        # a lens likely but refused by auto: |lambda| 0.05, a gain of 5 orders
        (summary(lens=lens(-0.049, 12)), summary(lens=lens(-0.05, 12)), "usable"),
        (summary(lens=lens(-0.15, 4.9)), summary(lens=lens(-0.15, 5.0)), "usable"),
        (summary(lens=lens(0.251, 12)), summary(lens=lens(0.25, 12)), "usable"),
    ]
    for inside, outside, lv in cases:
        li, lo = level(inside), level(outside)
        assert verdict._RANK[li] < verdict._RANK[lv], (inside, li)
        assert lo == lv, (outside, lo, lv)
    # matched on copies reduced by 2: every pixel threshold doubles (precision
    # 3 < 3.5 < 6 px: usable, not unusable; rows error 3.5 px < min(3 e, 2 s) = 4)
    half = {"matched_size0": [320, 240], "matched_size1": [320, 240],
            "image1": {"w": 640, "h": 480}}
    assert verdict.match_scale(summary(**half)) == 2
    assert level(summary(precision_px=3.5)) == "unusable"
    assert level(summary(precision_px=3.5, **half)) == "usable"
    assert level(summary(precision_px=6.01, **half)) == "unusable"
    assert level(summary(precision_px=2.9, **half)) == "good"
    m = good_method()
    m["rect_error_px"] = {"rms": 3.5}
    assert level(summary(precision_px=1.5, methods={"loop_zhang": m})) == "unusable"
    assert level(summary(precision_px=1.5, methods={"loop_zhang": m}, **half)) == "usable"
    # the quasi-Euclidean focal on a bound of its search ((w + h) / 3 = 373.3)
    for f, lv in ((373.4, "usable"), (380.0, "good"), (3360.0, "usable"), (3000.0, "good")):
        m = good_method()
        m["focal_px"] = f
        assert level(summary(methods={"quasi_euclidean": m}), "quasi_euclidean") == lv, f
    # a failed method is unusable, and its reason said
    s = verdict.judge(summary(methods={"hartley": {"status": "failed", "error": "x"}}))
    assert s["methods"]["hartley"]["verdict"]["level"] == "unusable"
    assert s["recommendation"]["method"] is None
    assert s["recommendation"]["reason"].startswith("no reliable rectification")


def test_recommendation_order():
    ms = {n: good_method() for n in ("hartley", "loop_zhang", "gluckman", "quasi_euclidean",
                                     "polar", "calibrated")}
    s = verdict.judge(summary(methods=copy.deepcopy(ms)))
    assert s["recommendation"]["method"] == "calibrated"
    del ms["calibrated"]
    assert verdict.judge(summary(methods=copy.deepcopy(ms)))["recommendation"]["method"] == \
        "loop_zhang"
    ms["loop_zhang"]["orthogonality_deg"] = [80, 90]     # usable: a good one comes first
    assert verdict.judge(summary(methods=copy.deepcopy(ms)))["recommendation"]["method"] == \
        "gluckman"
    # the calibrated method does not depend on F's reasons
    s = verdict.judge(summary(inliers=10, methods={"calibrated": good_method(),
                                                    "hartley": good_method()}))
    assert s["recommendation"]["method"] == "calibrated"
    assert s["methods"]["hartley"]["verdict"]["level"] == "unusable"


def test_demo_recommends():
    for args, want in (
            ((os.path.join(DEMO_DATA, "books", "left.png"),
              os.path.join(DEMO_DATA, "books", "right.png")), "loop_zhang"),
            ((os.path.join(DEMO_DATA, "chessboard", "left01.png"),
              os.path.join(DEMO_DATA, "chessboard", "right01.png"), "--cameras",
              os.path.join(DEMO_DATA, "chessboard", "P1.txt"),
              os.path.join(DEMO_DATA, "chessboard", "P2.txt")), "calibrated")):
        out = os.path.join(tmpdir(), "demo")
        p = epirect.spawn([sys.executable, os.path.join(ROOT, "demo", "run_demo.py"), *args,
                           "--out", out])
        assert p.returncode == 0, p.stderr
        s = json.load(open(os.path.join(out, "summary.json")))
        assert s["recommendation"]["method"] == want, s["recommendation"]
        info = open(os.path.join(out, "algo_info.txt")).read()
        assert "recommended=%s\n" % want in info
        assert "message=Recommended: " in info
        html = open(os.path.join(out, "index.html")).read()
        assert html.index("id='recommendation'") < html.index("<h2>"), "not first on the page"


def test_verdicts_on_real_pairs():
    """Pairs the rule was not tuned on: the corridor (forward motion: every
    homography refused, polar recommended, usable for a likely lens), the cones of gt-warped
    (projective methods good, Loop-Zhang recommended), the ramparts (a
    planar wall: no F, said plainly)."""
    from testlib import shared
    cases = [((shared("polarect", "corridor0.jpg"), shared("polarect", "corridor1.jpg")),
              "polar"),
             ((shared("gt-warped", "cones_dev", "im0.png"),
               shared("gt-warped", "cones_dev", "im1.png")), "loop_zhang"),
             ((shared("ipol-orsa", "ramparts1.jpg"), shared("ipol-orsa", "ramparts2.jpg")), None)]
    for ins, want in cases:
        out = os.path.join(tmpdir(), "demo")
        p = epirect.spawn([sys.executable, os.path.join(ROOT, "demo", "run_demo.py"), *ins,
                           "--out", out])
        if want is None:
            assert p.returncode == 1
            assert "planar scene" in open(os.path.join(out, "demo_failure.txt")).read()
            continue
        assert p.returncode == 0, p.stderr
        s = json.load(open(os.path.join(out, "summary.json")))
        assert s["recommendation"]["method"] == want, s["recommendation"]
        v = s["methods"][want]["verdict"]
        if want == "polar":
            # the corridor's matches hint at a lens (lambda -0.05, 7.5 orders
            # over the pinhole; forced, -0.094): usable for that reason alone
            assert v["level"] == "usable" and len(v["reasons"]) == 1, v
            assert v["reasons"][0].startswith("a lens distortion is likely"), v
        else:
            assert v["level"] == "good", v
        if want == "polar":
            for n in ("hartley", "loop_zhang", "gluckman", "quasi_euclidean"):
                assert s["methods"][n]["verdict"]["level"] == "unusable", n
