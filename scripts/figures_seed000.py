#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Seed 000 (Monasse, Morel, Tang): Fig. 6 for every rectifier; extensions:
the methods compared, the 8-point normalization, ORSA's recall."""
import os
import shutil

from benchlib import epi_rms  # noqa: F401
from figlib import (DEMO, SHARED, T, TITLES, epirect, load, np, plt, save_matrix, synthetic_matches, tmp_png)  # noqa: F401


def pairs(quick):
    """The available real pairs: (name, im0, im1, SIFT ratio)."""
    out = [("books", os.path.join(DEMO, "books", "left.png"),
            os.path.join(DEMO, "books", "right.png"), 0.8)]
    if quick:
        return out
    out.append(("chessboard", os.path.join(DEMO, "chessboard", "left01.png"),
                os.path.join(DEMO, "chessboard", "right01.png"), 0.8))
    for name, a, b in (("carcassonne", "ipol-orsa/carcassonne1.jpg", "ipol-orsa/carcassonne2.jpg"),
                       ("ramparts", "ipol-orsa/ramparts1.jpg", "ipol-orsa/ramparts2.jpg"),
                       ("cones", "gt-warped/cones_dev/im0.png", "gt-warped/cones_dev/im1.png"),
                       ("moto", "gt-warped/moto_dev/im0.png", "gt-warped/moto_dev/im1.png")):
        if os.path.exists(os.path.join(SHARED, a)):
            out.append((name, os.path.join(SHARED, a), os.path.join(SHARED, b), 0.8))
    return out


def prepared(tmp, name, a, b, ratio):
    f = lambda n: os.path.join(tmp, "%s_%s" % (name, n))
    for k, src in enumerate((a, b)):
        if src.endswith(".png"):
            shutil.copyfile(src, f("%d.png" % k))
        else:
            T.to_png(src, f("%d.png" % k))
    T.sift_match(f("0.png"), f("1.png"), f("m.txt"), ratio=ratio)
    kf = T.orsa_fundamental(f("0.png"), f("1.png"), f("m.txt"), f("F.txt"), f("inl.txt"))
    return f, kf


def fig6_and_comparison(rep, tmp, quick):
    rep.h("Seed 000, Fig. 6: original and rectified pairs, every rectifier")
    rep.p("Top: the originals with the epipolar lines (the rows of the rectified images "
          "mapped back) and the inliers; bottom: the rectified images.  Chain: sift_match "
          "--ratio 0.8, orsa_fundamental, rectify_X, warp_epipolar --lines 12 --inliers.")
    table = []
    have_cv2 = True
    try:
        import cv2  # noqa: F401
    except ImportError:
        have_cv2 = False
    fig6_pairs = {"books", "carcassonne"}
    for name, a, b, ratio in pairs(quick):
        try:
            f, kf = prepared(tmp, name, a, b, ratio)
        except epirect.ToolError as e:
            table.append((name, "(F)", None, e.message))
            continue
        w0, h0 = epirect.png_size(f("0.png"))
        meths = list(epirect.METHODS) + (["opencv"] if have_cv2 else [])
        for meth in meths:
            g = lambda n: f("%s_%s" % (meth, n))
            try:
                if meth == "opencv":
                    import cv2
                    ii = np.array(epirect.read_matches(f("inl.txt")))
                    ok, A, B = cv2.stereoRectifyUncalibrated(
                        ii[:, 0:2].astype(np.float32), ii[:, 2:4].astype(np.float32),
                        load(f("F.txt")), (w0, h0))
                    save_matrix(g("H0.txt"), A)
                    save_matrix(g("H1.txt"), B)
                    size = None
                else:
                    k = T.rectify(meth, f("0.png"), f("1.png"), f("F.txt"), f("inl.txt"),
                                  g("H0.txt"), g("H1.txt"))
                    size = [int(v) for v in k["output_size"].split()]
                km = T.rectify_metrics(f("0.png"), f("1.png"), g("H0.txt"), g("H1.txt"),
                                       f("inl.txt"))
            except epirect.ToolError as e:
                table.append((name, meth, None, e.message))
                continue
            table.append((name, meth, km, ""))
            if meth != "opencv" and name in fig6_pairs:
                for s in (0, 1):
                    T.warp_epipolar(f("%d.png" % s), g("H%d.txt" % s), g("r%d.png" % s),
                                    size=size, lines=12, inliers=f("inl.txt"), side=s,
                                    original=g("o%d.png" % s))
                fig, axs = plt.subplots(2, 2, figsize=(11, 8))
                for ax, im, ttl in zip(axs.flat, [g("o0.png"), g("o1.png"), g("r0.png"),
                                                 g("r1.png")],
                                       ["image 0", "image 1", "rectified 0", "rectified 1"]):
                    ax.imshow(plt.imread(im))
                    ax.set_title(ttl)
                    ax.axis("off")
                fig.suptitle("Seed 000 Fig. 6, %s pair, %s: rectification error RMS %s px"
                             % (name, TITLES[meth], km["rect_error_rms_px"]))
                fig.tight_layout()
                fn = "seed000_fig6_%s_%s.png" % (name, meth)
                fig.savefig(os.path.join(rep.out, fn), dpi=70)
                plt.close(fig)
                rep.fig(fn, "%s pair, %s" % (name, TITLES[meth]))
    rep.h("Extension (not a figure of seed 000): the methods compared")
    if not have_cv2:
        rep.p("OpenCV's stereoRectifyUncalibrated column is skipped: cv2 is not importable "
              "from this Python (run with a Python that has opencv-python and matplotlib to "
              "include it; scripts/bench_gt_warped.py compares it on gt-warped).")
    rep.p("")
    rep.p("| pair | method | rect. error RMS (px) | max (px) | orthogonality (deg) | "
          "aspect ratio | area ratio |")
    rep.p("|---|---|---|---|---|---|---|")
    rows = []
    for name, meth, km, err in table:
        if km is None:
            rep.p("| %s | %s | failed: %s | | | | |" % (name, meth, err))
            continue
        rows.append({"pair": name, "method": meth,
                     "rect_error_rms_px": float(km["rect_error_rms_px"]),
                     "rect_error_max_px": float(km["rect_error_max_px"]),
                     "orthogonality_deg": [float(v) for v in km["orthogonality_deg"].split()],
                     "aspect_ratio": [float(v) for v in km["aspect_ratio"].split()],
                     "area_ratio": [float(v) for v in km["area_ratio"].split()]})
        rep.p("| %s | %s | %s | %s | %s | %s | %s |" % (
            name, meth, km["rect_error_rms_px"], km["rect_error_max_px"],
            km["orthogonality_deg"], km["aspect_ratio"], km["area_ratio"]))
    rep.results["comparison"] = rows
    # bar chart: distortion of each method, worst of both images, per pair
    metrics = [("rect_error_rms_px", "rectification error RMS (px)", lambda v: v),
               ("orthogonality_deg", "max |orthogonality - 90| (deg)",
                lambda v: max(abs(a - 90) for a in v)),
               ("aspect_ratio", "max |aspect ratio - 1|", lambda v: max(abs(a - 1) for a in v)),
               ("area_ratio", "max |area ratio - 1|", lambda v: max(abs(a - 1) for a in v))]
    pair_names = sorted(set(r["pair"] for r in rows), key=[p[0] for p in pairs(quick)].index)
    meth_names = [m for m in list(epirect.METHODS) + ["opencv"] if any(r["method"] == m for r in rows)]
    fig, axs = plt.subplots(len(metrics), 1, figsize=(11, 3 * len(metrics)))
    wbar = 0.8 / max(1, len(meth_names))
    for ax, (key, label, fn) in zip(axs, metrics):
        for j, m in enumerate(meth_names):
            vals = []
            for p in pair_names:
                r = [x for x in rows if x["pair"] == p and x["method"] == m]
                vals.append(fn(r[0][key]) if r else 0)
            ax.bar(np.arange(len(pair_names)) + j * wbar, vals, wbar,
                   label=TITLES.get(m, "OpenCV"))
        ax.set_xticks(np.arange(len(pair_names)) + 0.4 - wbar / 2)
        ax.set_xticklabels(pair_names)
        ax.set_ylabel(label, fontsize=8)
    axs[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(rep.out, "seed000_methods_compared.png"), dpi=80)
    plt.close(fig)
    rep.fig("seed000_methods_compared.png", "Rectification error and distortions of every "
            "rectifier on every available pair")
    rep.cmd("for each pair: bin/sift_match --ratio 0.8; bin/orsa_fundamental; "
            "bin/rectify_X; bin/rectify_metrics im0.png im1.png H0.txt H1.txt inliers.txt")


def fig_fundamental(rep, tmp, quick):
    rep.h("Extension (not a figure of seed 000; its §4.2.2 claim): the 8-point algorithm with and without normalization")
    rng = np.random.default_rng(3)
    sigmas = [0.25, 0.5, 1, 2, 3] if not quick else [0.5, 2]
    trials = 3 if quick else 20
    norm, raw = [], []
    mp, Fp = os.path.join(tmp, "syn_m.txt"), os.path.join(tmp, "syn_F.txt")
    for s in sigmas:
        a, b = [], []
        for _ in range(trials):
            clean, noisy, _ = synthetic_matches(rng, 100, s)
            np.savetxt(mp, noisy, fmt="%.6f")
            T.fit_fundamental(mp, Fp)
            a.append(epi_rms(load(Fp), clean))
            T.fit_fundamental(mp, Fp, normalization=False)
            b.append(epi_rms(load(Fp), clean))
        norm.append(float(np.mean(a)))
        raw.append(float(np.mean(b)))
    rep.p("100 noisy matches of a synthetic scene (640x480 images), Gaussian noise sigma on "
          "every coordinate; RMS distance of the noise-free points to the epipolar lines "
          "of the estimated F, mean over %d trials; bin/fit_fundamental with and without "
          "--no-normalization." % trials)
    rep.p("")
    rep.p("| sigma (px) | normalized 8-point (px) | unnormalized (px) |")
    rep.p("|---|---|---|")
    for s, a, b in zip(sigmas, norm, raw):
        rep.p("| %g | %.4f | %.4f |" % (s, a, b))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(sigmas, norm, "o-", label="normalized (Hartley)")
    ax.plot(sigmas, raw, "s--", label="without normalization")
    ax.set_xlabel("noise sigma (px)")
    ax.set_ylabel("epipolar error of noise-free points (px)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(rep.out, "seed000_8point_normalization.png"), dpi=80)
    plt.close(fig)
    rep.fig("seed000_8point_normalization.png", "Normalization lowers the error of the "
            "8-point algorithm at every noise level")
    rep.results["normalization"] = {"sigma": sigmas, "normalized": norm, "unnormalized": raw}
    rep.cmd("bin/fit_fundamental [--no-normalization] matches.txt F.txt")

    rep.h("Extension (not a figure of seed 000): ORSA, recall of the inliers against the outlier ratio")
    ratios = [0, 0.2, 0.4, 0.6, 0.7, 0.8] if not quick else [0, 0.5]
    recall, fpr, iters = [], [], []
    im = tmp_png(tmp)
    for r in ratios:
        nin = 150
        nout = int(round(nin * r / (1 - r)))
        clean, noisy, _ = synthetic_matches(rng, nin, 0.5, nout)
        np.savetxt(mp, noisy, fmt="%.6f")
        ip = os.path.join(tmp, "syn_inl.txt")
        try:
            ko = T.orsa_fundamental(im, im, mp, Fp, ip)
            iters.append(int(ko["iterations"]))
            kept = np.array(epirect.read_matches(ip))
            lines = [tuple(np.round(v, 6)) for v in noisy]
            keptset = set(tuple(np.round(v, 6)) for v in kept)
            tp = sum(1 for v in lines[:nin] if v in keptset)
            fp = sum(1 for v in lines[nin:] if v in keptset)
            recall.append(tp / nin)
            fpr.append(fp / nout if nout else 0.0)
        except epirect.ToolError:
            recall.append(0.0)
            fpr.append(0.0)
    rep.p("150 inliers (noise 0.5 px) and uniformly random outliers, one ORSA trial per "
          "ratio; orsa_fundamental with its defaults (at most 10000 samples; these runs "
          "stopped after %s)." % ("%d-%d" % (min(iters), max(iters)) if iters else "none"))
    rep.p("")
    rep.p("| outlier ratio | recall of the inliers | outliers kept |")
    rep.p("|---|---|---|")
    for r, a, b in zip(ratios, recall, fpr):
        rep.p("| %g | %.3f | %.3f |" % (r, a, b))
    rep.p("")
    rep.p("At 80% outliers a sample of 7 is clean with probability 0.2^7 = 1.3e-5: 10000 "
          "samples find the model only about 12% of the time (test_orsa uses 360000).")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(ratios, recall, "o-", label="recall of the inliers")
    ax.plot(ratios, fpr, "s--", label="fraction of the outliers kept")
    ax.set_xlabel("outlier ratio")
    ax.set_ylim(-0.05, 1.05)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(rep.out, "seed000_orsa_recall.png"), dpi=80)
    plt.close(fig)
    rep.fig("seed000_orsa_recall.png", "ORSA's recall against the outlier ratio")
    rep.results["orsa"] = {"ratios": ratios, "recall": recall, "outliers_kept": fpr}
    rep.cmd("bin/orsa_fundamental im.png im.png matches.txt F.txt inliers.txt")
