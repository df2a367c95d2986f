# SPDX-License-Identifier: BSD-2-Clause
"""Helpers shared by the benchmark scripts (numpy): the dense ground-truth
errors of ../shared/data/gt-warped, and running an executable."""
import subprocess

import numpy as np


def run(*args):
    """Run a command; its key=value output as a dict (RuntimeError on failure)."""
    p = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(p.stderr.strip() or p.stdout[-300:])
    return dict(l.split("=", 1) for l in p.stdout.splitlines() if "=" in l)


def apply_h(H, p):
    """Points p (n x 2) through the homography H."""
    q = np.c_[p, np.ones(len(p))] @ H.T
    return q[:, :2] / q[:, 2:3]


def dense_vertical(H0, H1, g):
    """RMS of y0' - y1' of the matches g (n x 4: x0 y0 x1 y1) rectified by H0, H1."""
    a, b = apply_h(H0, g[:, 0:2]), apply_h(H1, g[:, 2:4])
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
