# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.tools - the executables of one bin/ folder, called from Python.

One tested way of calling the binaries, shared by the demo and the figure
scripts: each function builds the command line, runs the executable, parses
its key=value output, and raises ToolError carrying the executable's own
error line when it fails.  Standard library only.

    import epirect
    t = epirect.Tools()                      # binaries of ../bin, or Tools("path/bin")
    k = t.sift_match("a.png", "b.png", "m.txt", ratio=0.8)
    print(k["matches"])                      # values are strings ...
    k = t.orsa_fundamental("a.png", "b.png", "m.txt", "F.txt", "inl.txt")
    print(epirect.floats(k["epipole0"]))     # ... helpers convert them
    t.rectify("loop_zhang", "a.png", "b.png", "F.txt", "inl.txt", "H0.txt", "H1.txt")
    F = epirect.read_matrix("F.txt")         # list of rows
"""
import os
import subprocess

from .formats import parse_kv

PACKAGE_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = os.path.dirname(PACKAGE_PARENT)


def default_bin_dir():
    """bin/ of the repository; or, when the package was installed beside the
    executables (IPOL's flat bin/ folder, the Docker image), that folder;
    $ER_BIN when set (the test suite on another build)."""
    if os.environ.get("ER_BIN"):
        return os.environ["ER_BIN"]
    if os.path.exists(os.path.join(PACKAGE_PARENT, "sift_match")):
        return PACKAGE_PARENT
    return os.path.join(ROOT, "bin")

METHODS = ("hartley", "loop_zhang", "gluckman", "quasi_euclidean")


class ToolError(RuntimeError):
    """An executable failed: .program, .returncode, .message (its own line)."""

    def __init__(self, program, returncode, message):
        RuntimeError.__init__(self, message)
        self.program = program
        self.returncode = returncode
        self.message = message


class Tools:
    """The executables of one bin/ folder."""

    def __init__(self, bin_dir=None):
        self.bin_dir = bin_dir or default_bin_dir()

    def run(self, program, *args):
        """Run bin/program with args; returns its key=value output."""
        exe = os.path.join(self.bin_dir, program)
        if not os.path.exists(exe):
            raise ToolError(program, -1, "%s: not built (run make)" % exe)
        p = subprocess.run([exe] + [str(a) for a in args], capture_output=True, text=True)
        if p.returncode != 0:
            lines = p.stderr.strip().splitlines()
            raise ToolError(program, p.returncode, lines[0] if lines else
                            "%s failed with status %d" % (program, p.returncode))
        return parse_kv(p.stdout)

    @staticmethod
    def _opt(args, name, value, default=None):
        if value is not None and value is not False and value != default:
            args.append("--" + name)
            if value is not True:
                if isinstance(value, (list, tuple)):
                    args.extend(value)
                else:
                    args.append(value)

    def sift_match(self, im0, im1, matches, ratio=None, mutual=False, max_features=None,
                   max_pixels=None):
        a = []
        self._opt(a, "max-pixels", max_pixels)
        self._opt(a, "ratio", ratio)
        self._opt(a, "mutual", mutual)
        self._opt(a, "max-features", max_features)
        return self.run("sift_match", *(a + [im0, im1, matches]))

    def orsa_fundamental(self, im0, im1, matches, F, inliers, precision=None, ransac=None,
                         iterations=None, seed=None, refine=False, allow_degenerate=False):
        a = []
        self._opt(a, "precision", precision)
        self._opt(a, "ransac", ransac)
        self._opt(a, "iterations", iterations)
        self._opt(a, "seed", seed)
        self._opt(a, "refine", refine)
        self._opt(a, "allow-degenerate", allow_degenerate)
        return self.run("orsa_fundamental", *(a + [im0, im1, matches, F, inliers]))

    def rectify(self, method, im0, im1, F, inliers, H0, H1, frame=None, margin=None):
        """method: one of METHODS."""
        if method not in METHODS:
            raise ValueError("unknown method %r (one of %s)" % (method, ", ".join(METHODS)))
        a = []
        self._opt(a, "frame", frame)
        self._opt(a, "margin", margin)
        return self.run("rectify_" + method, *(a + [im0, im1, F, inliers, H0, H1]))

    def rectify_polar(self, im0, im1, F, inliers, out0, out1, map0=None, map1=None, lines=None,
                      interp=None):
        a = []
        self._opt(a, "lines", lines)
        self._opt(a, "interp", interp)
        files = [im0, im1, F, inliers, out0, out1] + ([map0, map1] if map0 else [])
        return self.run("rectify_polar", *(a + files))

    def rectify_calibrated(self, im0, im1, P0, P1, H0, H1, Pn0=None, Pn1=None, frame=None,
                           matches=None, raw=False, paper_typo=False, shift_u0=None):
        a = []
        self._opt(a, "frame", frame)
        self._opt(a, "matches", matches)
        self._opt(a, "raw", raw)
        self._opt(a, "paper-typo", paper_typo)
        self._opt(a, "shift-u0", shift_u0)
        files = [im0, im1, P0, P1, H0, H1] + ([Pn0, Pn1] if Pn0 else [])
        return self.run("rectify_calibrated", *(a + files))

    def rectify_metrics(self, im0, im1, H0, H1, inliers):
        return self.run("rectify_metrics", im0, im1, H0, H1, inliers)

    def warp_epipolar(self, im, H, out, size=None, interp=None, lines=None, matches=None,
                      inliers=None, side=None, original=None, mask=None, fill=None):
        a = []
        self._opt(a, "size", size)
        self._opt(a, "interp", interp)
        self._opt(a, "lines", lines)
        self._opt(a, "matches", matches)
        self._opt(a, "inliers", inliers)
        self._opt(a, "side", side)
        self._opt(a, "original", original)
        self._opt(a, "mask", mask)
        self._opt(a, "fill", fill)
        return self.run("warp_epipolar", *(a + [im, H, out]))

    def compose_pair(self, left, right, out, lines=None, gap=None, max_pixels=None):
        a = []
        self._opt(a, "max-pixels", max_pixels)
        self._opt(a, "lines", lines)
        self._opt(a, "gap", gap)
        return self.run("compose_pair", *(a + [left, right, out]))

    def fit_fundamental(self, matches, F, normalization=True):
        a = [] if normalization else ["--no-normalization"]
        return self.run("fit_fundamental", *(a + [matches, F]))

    def to_png(self, src, out):
        return self.run("to_png", src, out)
