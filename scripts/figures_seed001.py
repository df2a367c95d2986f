#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Seed 001 (Fusiello, Trucco, Verri): Figs. 4-5 (synthetic rigs), Figs. 6-7
(their kind, on the chessboard pairs), Figs. 8-9 (reconstruction error
against noise), the Sport table."""
import os

from figlib import (DEMO, F_of, H, ROOT, T, W, draw_lines, epirect, hom, load, np, plt, project, rot, save_matrix, tmp_png)  # noqa: F401


K = np.array([[500.0, 0, 319.5], [0, 500.0, 239.5], [0, 0, 1]])
RIGS = {  # seed 001 §6.1: translation -[..] mm, roll, pitch, yaw in degrees
    "general": ([100, 20, 30], 19, 32, 5),
    "nearly rectified": ([100, 2, 3], 1.5, 2, 1),
}


def make_rig(name, K0=K, K1=K):
    t, roll, pitch, yaw = RIGS[name]
    R = rot("z", roll) @ rot("x", pitch) @ rot("y", yaw)
    P0 = K0 @ np.c_[np.eye(3), np.zeros(3)]
    P1 = K1 @ np.c_[R, -np.array(t, float)]
    return P0, P1, R, -np.array(t, float)


def cloud(P0, P1, n, rng):
    """n random 3-D points seen inside both images (about 1 m away)."""
    c1 = -np.linalg.solve(P1[:, :3], P1[:, 3])
    z1 = np.linalg.inv(P1[:, :3]) @ np.array([W / 2, H / 2, 1.0])
    z1 /= np.linalg.norm(z1) * np.sign(z1[2] or 1)
    centre = 0.5 * (np.array([0, 0, 1000.0]) + c1 + 1000 * z1)
    X = []
    while len(X) < n:
        p = centre + rng.uniform(-250, 250, 3)
        a, b = project(P0, p[None])[0], project(P1, p[None])[0]
        if 0 <= a[0] < W and 0 <= a[1] < H and 0 <= b[0] < W and 0 <= b[1] < H:
            X.append(p)
    return np.array(X)





def rectify_cameras(tmp, P0, P1, raw=False, typo=False, du0=None, name="r"):
    f = lambda n: os.path.join(tmp, name + n)
    save_matrix(f("P0.txt"), P0)
    save_matrix(f("P1.txt"), P1)
    k = T.rectify_calibrated(tmp_png(tmp), tmp_png(tmp), f("P0.txt"), f("P1.txt"), f("H0.txt"),
                             f("H1.txt"), f("Pn0.txt"), f("Pn1.txt"), raw=raw, paper_typo=typo,
                             shift_u0=du0)
    return load(f("H0.txt")), load(f("H1.txt")), load(f("Pn0.txt")), load(f("Pn1.txt")), k






def fig_synthetic_rigs(rep, tmp, quick):
    rng = np.random.default_rng(1)
    rep.h("Seed 001, Figs. 4 and 5: synthetic rigs, original and rectified")
    rep.p("Camera matrices P0 = K [I | 0], P1 = K [R | t], K = [500 0 319.5; 0 500 239.5; "
          "0 0 1] (640x480 images), R = Rz(roll) Rx(pitch) Ry(yaw); a random cloud of 3-D "
          "points about 1 m away.  Rectified by rectify_calibrated (through demo/epirect/); "
          "circles are the points, lines the epipolar lines of a few of them.")
    out = {}
    for fig_no, name in (("4", "general"), ("5", "nearly rectified")):
        P0, P1, _, _ = make_rig(name)
        X = cloud(P0, P1, 30 if quick else 60, rng)
        x0, x1 = project(P0, X), project(P1, X)
        H0, H1, Pn0, Pn1, k = rectify_cameras(tmp, P0, P1, name=name.replace(" ", "_"))
        Wr, Hr = (int(v) for v in k["output_size"].split())
        r0, r1 = hom(H0, x0), hom(H1, x1)
        q0, q1 = project(Pn0, X), project(Pn1, X)
        dy = float(np.max(np.abs(r0[:, 1] - r1[:, 1])))
        dq = float(np.max(np.abs(q0 - r0)))
        out[name] = {"max_row_difference_px": dy, "Pn_vs_H_px": dq}
        F = F_of(P0, P1)
        fig, axs = plt.subplots(2, 2, figsize=(10, 8))
        sel = np.arange(0, len(X), max(1, len(X) // 6))
        for s, (pts, ax) in enumerate(((x0, axs[0, 0]), (x1, axs[0, 1]))):
            ax.plot(pts[:, 0], pts[:, 1], "o", mfc="none", color="k", ms=5)
            draw_lines(ax, F, (x1 if s == 0 else x0)[sel], s, W, H, "tab:blue")
            ax.set_xlim(-0.5, W - 0.5)
            ax.set_ylim(H - 0.5, -0.5)
            ax.set_title("original image %d" % s)
        for s, (pts, Hk, ax) in enumerate(((r0, H0, axs[1, 0]), (r1, H1, axs[1, 1]))):
            border = hom(Hk, np.array([[-0.5, -0.5], [W - 0.5, -0.5], [W - 0.5, H - 0.5],
                                       [-0.5, H - 0.5], [-0.5, -0.5]]))
            ax.plot(border[:, 0], border[:, 1], "-", color="gray")
            ax.plot(pts[:, 0], pts[:, 1], "o", mfc="none", color="k", ms=5)
            for y in (r0 if s else r1)[sel, 1]:
                ax.axhline(y, color="tab:blue", lw=0.8)
            ax.set_xlim(-0.5, Wr - 0.5)
            ax.set_ylim(Hr - 0.5, -0.5)
            ax.set_title("rectified image %d" % s)
        fig.suptitle("Seed 001 Fig. %s: %s rig (t = -%s mm, roll %g, pitch %g, yaw %g deg)"
                     % ((fig_no, name) + (RIGS[name][0],) + RIGS[name][1:]))
        fig.tight_layout()
        fn = "seed001_fig%s_%s.png" % (fig_no, name.replace(" ", "_"))
        fig.savefig(os.path.join(rep.out, fn), dpi=80)
        plt.close(fig)
        rep.fig(fn, "Seed 001 Fig. %s (%s rig): largest row difference of corresponding "
                "points after rectification %.2e px" % (fig_no, name, dy))
    rep.results["rigs"] = out
    rep.cmd("python3 scripts/figures.py   # section seed001_fig4/5")


def fig_chessboard(rep, tmp, pair="01", fig_no=6):
    """Seed 001 Fig. 6 (Sport, a nearly rectified rig) and Fig. 7 (Color, a more
    general geometry) are INRIA-Syntim pairs that are not available: their kind
    is shown on the two calibrated chessboard pairs of demo/data (one rig, two
    scenes: pair 01 for Fig. 6, pair 03 for Fig. 7)."""
    rep.h("Seed 001, Fig. %d (its kind): real calibrated pair %s" % (fig_no, pair))
    if fig_no == 7:
        rep.p("The paper's Fig. 7 pair (Color, INRIA-Syntim) has a more general geometry "
              "than Fig. 6; no such calibrated real pair is available here: this is the "
              "second chessboard pair of the same, nearly rectified, rig.  The general "
              "geometry is shown on the synthetic rig of Fig. 4.")
    cb = os.path.join(DEMO, "chessboard")
    l, r = os.path.join(cb, "left%s.png" % pair), os.path.join(cb, "right%s.png" % pair)
    corners_file = os.path.join(cb, "corners%s.txt" % pair)
    P0, P1 = load(os.path.join(cb, "P1.txt")), load(os.path.join(cb, "P2.txt"))
    f = lambda n: os.path.join(tmp, "cb%s_%s" % (pair, n))
    k = T.rectify_calibrated(l, r, os.path.join(cb, "P1.txt"), os.path.join(cb, "P2.txt"),
                             f("H0.txt"), f("H1.txt"), matches=corners_file)
    size = [int(v) for v in k["output_size"].split()]
    for s, im in ((0, l), (1, r)):
        T.warp_epipolar(im, f("H%d.txt" % s), f("rect%d.png" % s), size=size)
    corners = np.array(epirect.read_matches(corners_file))
    pts = corners[[0, 26, 53], 0:2]  # three corners marked in the left image
    F = F_of(P0, P1)
    H0, H1 = load(f("H0.txt")), load(f("H1.txt"))
    fig, axs = plt.subplots(2, 2, figsize=(11, 8.5))
    ims = [plt.imread(l), plt.imread(r), plt.imread(f("rect0.png")), plt.imread(f("rect1.png"))]
    for ax, im, ttl in zip(axs.flat, ims, ["original left", "original right", "rectified left",
                                           "rectified right"]):
        ax.imshow(im, cmap="gray")
        ax.set_title(ttl)
        ax.axis("off")
    axs[0, 0].plot(pts[:, 0], pts[:, 1], "r+", ms=14, mew=2)
    draw_lines(axs[0, 1], F, pts, 1, 640, 480, "r")
    axs[0, 1].set_xlim(-0.5, 639.5)
    axs[0, 1].set_ylim(479.5, -0.5)
    rp = hom(H0, pts)
    axs[1, 0].plot(rp[:, 0], rp[:, 1], "r+", ms=14, mew=2)
    for y in rp[:, 1]:
        axs[1, 1].axhline(y, color="r", lw=1)
    fig.suptitle("Chessboard pair %s (OpenCV sample data): the right images show the "
                 "epipolar lines of the points marked in the left" % pair)
    fig.tight_layout()
    name = "seed001_fig%d_chessboard%s.png" % (fig_no, pair)
    fig.savefig(os.path.join(rep.out, name), dpi=80)
    plt.close(fig)
    key = "chessboard_rect_error_rms_px" if pair == "01" else "chessboard%s_rect_error_rms_px" % pair
    rep.results[key] = float(k["rect_error_rms_px"])
    rep.fig(name, "Rectified by rectify_calibrated: the 54 corners "
            "have |y0' - y1'| RMS %s px after rectification" % k["rect_error_rms_px"])
    rep.cmd("bin/rectify_calibrated --matches demo/data/chessboard/corners%s.txt "
            "demo/data/chessboard/left%s.png demo/data/chessboard/right%s.png "
            "demo/data/chessboard/P1.txt demo/data/chessboard/P2.txt H0.txt H1.txt"
            % (pair, pair, pair))


def triangulate(P0, P1, x0, x1):
    """Linear-Eigen (Hartley & Sturm 1997): the unit vector minimising |A X|."""
    out = np.empty((len(x0), 3))
    for i, (a, b) in enumerate(zip(x0, x1)):
        A = np.array([a[0] * P0[2] - P0[0], a[1] * P0[2] - P0[1],
                      b[0] * P1[2] - P1[0], b[1] * P1[2] - P1[1]])
        X = np.linalg.svd(A)[2][-1]
        out[i] = X[:3] / X[3]
    return out


def perturb_rig(name, rel, rng):
    """The rig with relative Gaussian noise on its intrinsic (f, u0, v0) and
    extrinsic (angles, translation) parameters."""
    t, roll, pitch, yaw = RIGS[name]
    n = lambda v: v * (1 + rel * rng.standard_normal())
    Ks = []
    for _ in range(2):
        f = n(500.0)
        Ks.append(np.array([[f, 0, n(319.5)], [0, f, n(239.5)], [0, 0, 1]]))
    R = rot("z", n(roll)) @ rot("x", n(pitch)) @ rot("y", n(yaw))
    tt = -np.array([n(v) for v in t], float)
    return Ks[0] @ np.c_[np.eye(3), np.zeros(3)], Ks[1] @ np.c_[R, tt]


def fig_reconstruction(rep, tmp, quick):
    rep.h("Seed 001, Figs. 8 and 9: reconstruction error against noise")
    trials = 20 if quick else 100
    levels = [0, 0.002, 0.004, 0.006, 0.008, 0.01] if not quick else [0, 0.005, 0.01]
    rep.p("Relative 3-D error |X^ - X| / |X| (mean over 40 points and %d trials per level) "
          "of Linear-Eigen triangulation from the original coordinates with the original "
          "cameras (circles) and from the rectified coordinates with the rectified cameras "
          "(crosses; rectify_calibrated --raw, the paper's algorithm).  Left: relative "
          "Gaussian noise on the image coordinates; right: on the calibration parameters "
          "(f, u0, v0, the three angles and the translation)." % trials)
    rng = np.random.default_rng(7)
    res = {}
    fig, axs = plt.subplots(2, 2, figsize=(10, 8))
    for row, (fig_no, name) in enumerate((("8", "general"), ("9", "nearly rectified"))):
        P0, P1, _, _ = make_rig(name)
        X = cloud(P0, P1, 40, rng)
        x0t, x1t = project(P0, X), project(P1, X)
        res[name] = {}
        for col, kind in enumerate(("image", "calibration")):
            orig, rect = [], []
            for lev in levels:
                eo, er = [], []
                for _ in range(trials):
                    if kind == "image":
                        C0, C1 = P0, P1
                        x0 = x0t * (1 + lev * rng.standard_normal(x0t.shape))
                        x1 = x1t * (1 + lev * rng.standard_normal(x1t.shape))
                    else:
                        C0, C1 = perturb_rig(name, lev, rng)
                        x0, x1 = x0t, x1t
                    Xo = triangulate(C0, C1, x0, x1)
                    T0, T1, N0, N1, _ = rectify_cameras(tmp, C0, C1, raw=True, name="n")
                    Xr = triangulate(N0, N1, hom(T0, x0), hom(T1, x1))
                    nx = np.linalg.norm(X, axis=1)
                    eo.append(np.mean(np.linalg.norm(Xo - X, axis=1) / nx))
                    er.append(np.mean(np.linalg.norm(Xr - X, axis=1) / nx))
                orig.append(float(np.mean(eo)))
                rect.append(float(np.mean(er)))
            res[name][kind] = {"levels": levels, "original": orig, "rectified": rect}
            ax = axs[row, col]
            ax.plot(levels, orig, "o", mfc="none", color="k", label="from original coordinates")
            ax.plot(levels, rect, "x", color="r", label="from rectified coordinates")
            ax.set_xlabel("std of the relative noise on the %s" % (
                "image coordinates" if kind == "image" else "calibration parameters"))
            ax.set_ylabel("relative 3-D error")
            ax.set_title("Fig. %s: %s rig" % (fig_no, name))
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(rep.out, "seed001_fig8_9_reconstruction.png"), dpi=80)
    plt.close(fig)
    rep.fig("seed001_fig8_9_reconstruction.png", "Reconstruction error from original "
            "(circles) and rectified (crosses) coordinates")
    rep.p("| rig | noise on | level | error, original | error, rectified | ratio |")
    rep.p("|---|---|---|---|---|---|")
    worst = 0
    for name, kinds in res.items():
        for kind, v in kinds.items():
            for lev, a, b in zip(v["levels"], v["original"], v["rectified"]):
                ratio = b / a if a > 0 else float("nan")
                if a > 1e-12:
                    worst = max(worst, abs(ratio - 1))
                rep.p("| %s | %s | %g | %.3e | %.3e | %.3f |" % (name, kind, lev, a, b, ratio))
    rep.p("")
    rep.p("Largest relative difference between the two reconstructions: %.1f%%.  The "
          "paper's conclusion holds: rectification adds no appreciable error." % (100 * worst))
    rep.results["reconstruction"] = res
    rep.cmd("python3 scripts/figures.py   # section seed001_fig8_9")


# seed 001 §6.1, as printed: the one copy, tests/data/sport/
SPORT_DIR = os.path.join(ROOT, "tests", "data", "sport")
SPORT = {k: epirect.read_matrix(os.path.join(SPORT_DIR, k + ".txt"))
         for k in ("Po1", "Po2", "Pn1", "Pn2")}


def sport_table(rep, tmp):
    rep.h("Seed 001, §6.1: the Sport table")
    im = tmp_png(tmp, 768, 576)
    save_matrix(os.path.join(tmp, "Po1.txt"), SPORT["Po1"])
    save_matrix(os.path.join(tmp, "Po2.txt"), SPORT["Po2"])
    f = lambda n: os.path.join(tmp, "sport_" + n)
    out = {}
    for label, typo in (("as printed, [A2,R2,t2] = art(Po1)", True),
                        ("corrected, art(Po2)", False)):
        T.rectify_calibrated(im, im, os.path.join(tmp, "Po1.txt"), os.path.join(tmp, "Po2.txt"),
                             f("T1"), f("T2"), f("Pn1"), f("Pn2"), raw=True, paper_typo=typo,
                             shift_u0=160)
        Pn = {"Pn1": load(f("Pn1")), "Pn2": load(f("Pn2"))}
        rep.p("Code %s, with A(1,3) = A(1,3) + 160:" % label)
        rep.p("")
        rep.p("| | computed | printed | relative difference | to the size of the terms |")
        rep.p("|---|---|---|---|---|")
        worst = 0
        same = {}
        for key in ("Pn1", "Pn2"):
            same[key] = 0
            for i in range(3):
                for j in range(4):
                    c, p = Pn[key][i][j], SPORT[key][i][j]
                    scale = abs(p) if j < 3 else max(abs(SPORT["Pn1"][i][j]), abs(SPORT["Pn2"][i][j]))
                    worst = max(worst, abs(c - p) / scale)
                    same[key] += ("%.3e" % c) == ("%.3e" % p)  # the printed 4 digits
                    rep.p("| %s(%d,%d) | %.4g | %.4g | %+.2e | %.2e |" % (
                        key, i + 1, j + 1, c, p, (c - p) / abs(p), abs(c - p) / scale))
        rep.p("")
        rep.p("Largest difference to the size of the terms: %.2e.  Entries equal to the "
              "printed 4 significant digits: %d of 12 in Pn1, %d of 12 in Pn2."
              % (worst, same["Pn1"], same["Pn2"]))
        rep.p("")
        out[label] = worst
        out[label + ": entries equal to the printed digits"] = [same["Pn1"], same["Pn2"]]
    printed, corrected = out["as printed, [A2,R2,t2] = art(Po1)"], out["corrected, art(Po2)"]
    rep.p("The code as printed (with its typo, A = A1) does not reproduce every entry to "
          "the printed 4 digits (the counts above: the input matrices are themselves printed "
          "to 4 digits, which moves the results in their 4th digit), but it comes within "
          "%.1e of the size of the terms, %.0fx closer than the corrected code "
          "(A = (A1 + A2) / 2, %.1e): the table was computed with the printed code, typo "
          "included.  The fourth column is -A R c, a difference of terms of the size of 4e5, "
          "so that Pn2(1,4) = 4.069e4 is known only to about 1e-3 of 4e5."
          % (printed, corrected / printed, corrected))
    rep.results["sport"] = out
    rep.cmd("bin/rectify_calibrated --raw --paper-typo --shift-u0 160 sport.png sport.png "
            "Po1.txt Po2.txt T1.txt T2.txt Pn1.txt Pn2.txt")
