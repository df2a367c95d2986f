# SPDX-License-Identifier: BSD-2-Clause
"""Helpers shared by the benchmark and figure scripts (numpy): the dense
ground-truth errors of ../shared/data/gt-warped, running an executable,
synthetic two-view matches, small image and matrix files."""
import math
import os
import shutil
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "demo"))
import epirect  # noqa: E402

# The framing the benchmarks' rows errors are measured in: full, the
# area-preserving scale the published figures (and OpenCV's, at the input's
# scale) were measured at before valid became every rectifier's default -
# valid zooms to the inliers' own resolution (1.15x on gt-distorted moto),
# and a rows error in its pixels is that much larger for the same geometry
FRAME = "full"

_TOOLS = []


def _tools():
    if not _TOOLS:
        _TOOLS.append(epirect.Tools())
    return _TOOLS[0]


def as_png(src, dst):
    """src at dst as a PNG (epirect.Tools.as_png)."""
    return _tools().as_png(src, dst)


def run(*args):
    """Run a command (epirect.spawn); its key=value output as a dict
    (RuntimeError on failure)."""
    return timed(*args)[0]


def timed(*args):
    """Run a command (epirect.spawn): its key=value output as a dict and the
    CPU seconds of the child (user + system); RuntimeError with its stderr on
    failure."""
    p = epirect.spawn(args)
    if p.returncode != 0:
        raise RuntimeError(p.stderr.strip() or p.stdout[-300:])
    return p.kv(), p.cpu


def mapped(H, p):
    """Points p (n x 2) through the homography H (epirect.apply_h)."""
    return np.column_stack(epirect.apply_h(H, p[:, 0], p[:, 1]))


def dense_vertical(H0, H1, g):
    """RMS of y0' - y1' of the matches g (n x 4: x0 y0 x1 y1) rectified by H0, H1."""
    a, b = mapped(H0, g[:, 0:2]), mapped(H1, g[:, 2:4])
    return float(np.sqrt(np.mean((a[:, 1] - b[:, 1]) ** 2)))


def epi_rms(F, g):
    """RMS distance of the matches g to their epipolar lines (x1^T F x0 = 0),
    both images pooled."""
    x0 = np.c_[g[:, 0:2], np.ones(len(g))]
    x1 = np.c_[g[:, 2:4], np.ones(len(g))]
    l1 = x0 @ F.T
    l0 = x1 @ F
    r = np.abs(np.sum(x1 * l1, axis=1))
    d1 = r / np.hypot(l1[:, 0], l1[:, 1])
    d0 = r / np.hypot(l0[:, 0], l0[:, 1])
    return float(np.sqrt(np.mean(np.r_[d0, d1] ** 2)))


def blank_png(path, w, h):
    epirect.write_png(path, w, h, bytes(w * h))


def save_matrix(path, M):
    np.savetxt(path, np.asarray(M), fmt="%.17g")


def project(P, X):
    q = np.c_[X, np.ones(len(X))] @ np.asarray(P).T
    return q[:, :2] / q[:, 2:3]


def rot(axis, deg):
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# ----------------------------------------------------------------- seed 001


def F_of(P0, P1):
    """F of two cameras, x1^T F x0 = 0, as rectify_calibrated computes it
    (its camera_F= line): one implementation, in src/lib/er_calibrated.c."""
    tmp = tempfile.mkdtemp(prefix="er_fig_F_")
    try:
        f = lambda n: os.path.join(tmp, n)  # noqa: E731
        save_matrix(f("P0.txt"), P0)
        save_matrix(f("P1.txt"), P1)
        im = os.path.join(tmp, "blank.png")
        blank_png(im, 8, 8)
        k = _tools().rectify_calibrated(im, im, f("P0.txt"), f("P1.txt"), f("H0.txt"),
                                        f("H1.txt"), raw=True)
        return np.array([float(v) for v in k["camera_F"].split()]).reshape(3, 3)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def synthetic_matches(rng, n, sigma, outliers=0):
    R = rot("y", 8) @ rot("x", 3)
    Kc = np.array([[700.0, 0, 319.5], [0, 700.0, 239.5], [0, 0, 1]])
    P0 = Kc @ np.c_[np.eye(3), np.zeros(3)]
    P1 = Kc @ np.c_[R, [-1.0, 0.1, 0.05]]
    X = []
    while len(X) < n:
        z = rng.uniform(4, 10)
        p = np.array([(rng.uniform(0, 639) - 319.5) * z / 700, (rng.uniform(0, 479) - 239.5) * z / 700, z])
        b = project(P1, p[None])[0]
        if 0 <= b[0] <= 639 and 0 <= b[1] <= 479:
            X.append(p)
    X = np.array(X)
    clean = np.c_[project(P0, X), project(P1, X)]
    noisy = clean + sigma * rng.standard_normal(clean.shape)
    noisy[:, [0, 2]] = np.clip(noisy[:, [0, 2]], 0, 639)
    noisy[:, [1, 3]] = np.clip(noisy[:, [1, 3]], 0, 479)
    if outliers:
        out = np.c_[rng.uniform(0, 639, outliers), rng.uniform(0, 479, outliers),
                    rng.uniform(0, 639, outliers), rng.uniform(0, 479, outliers)]
        noisy = np.r_[noisy, out]
    return clean, noisy, F_of(P0, P1)


def gt_pairs(shared_dir):
    """The ground-truth pairs of a folder of ../shared/data (gt-warped,
    gt-distorted): (name, im0, im1, dense true matches n x 4), by name."""
    for name in sorted(os.listdir(shared_dir)):
        pdir = os.path.join(shared_dir, name)
        yield (name, os.path.join(pdir, "im0.png"), os.path.join(pdir, "im1.png"),
               np.loadtxt(os.path.join(pdir, "gt_matches.txt")))
