#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""What the figure scripts of both papers share: the report, the executables
(through demo/epirect/), small drawing and file helpers."""
import json
import math  # noqa: F401
import os
import sys
import shutil  # noqa: F401
import tempfile  # noqa: F401

import numpy as np

# re-exported for figures_seed000.py and figures_seed001.py
from benchlib import F_of, blank_png, project, rot, save_matrix, synthetic_matches  # noqa: E402,F401
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "demo"))
import epirect  # noqa: E402

SHARED = epirect.shared_data()
DEMO = os.path.join(ROOT, "demo", "data")
T = epirect.Tools()
from epirect.page import TITLES  # noqa: E402 (one spelling: the page's)


class Report:
    def __init__(self, out):
        self.out, self.lines, self.results = out, [], {}

    def h(self, title):
        self.lines += ["", "## " + title, ""]

    def p(self, text=""):
        self.lines.append(text)

    def cmd(self, text):
        self.lines += ["", "    " + text, ""]

    def fig(self, name, caption):
        self.lines += ["", "![%s](%s)" % (caption, name), "", "*%s*" % caption, ""]

    def write(self):
        with open(os.path.join(self.out, "REPORT.md"), "w") as f:
            f.write("\n".join(self.lines) + "\n")
        with open(os.path.join(self.out, "results.json"), "w") as f:
            json.dump(self.results, f, indent=1)


def load(path):
    return np.array(epirect.read_matrix(path))


def hom(H, pts):
    q = np.c_[pts, np.ones(len(pts))] @ np.asarray(H).T
    return q[:, :2] / q[:, 2:3]


W, H = 640, 480


_blank = {}


def tmp_png(tmp, w=W, h=H):
    key = (tmp, w, h)
    if key not in _blank:
        p = os.path.join(tmp, "blank_%dx%d.png" % (w, h))
        blank_png(p, w, h)
        _blank[key] = p
    return _blank[key]


def draw_lines(ax, F, pts, side, w, h, colour):
    """Epipolar lines in image `side` of the points (of the other image)."""
    for p in pts:
        l = (F @ np.r_[p, 1]) if side == 1 else (F.T @ np.r_[p, 1])
        xs = np.array([-0.5, w - 0.5])
        if abs(l[1]) > 1e-12:
            ax.plot(xs, -(l[0] * xs + l[2]) / l[1], "-", color=colour, lw=0.8)
