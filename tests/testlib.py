# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Helpers shared by the Python tests (standard library only)."""
import os
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# ER_BIN / ER_BUILD: another build of the executables and C tests (make sanitize)
BIN = os.environ.get("ER_BIN") or os.path.join(ROOT, "bin")
BUILD = os.environ.get("ER_BUILD") or os.path.join(ROOT, "build")
DEMO_DATA = os.path.join(ROOT, "demo", "data")
sys.path.insert(0, os.path.join(ROOT, "demo"))
import epirect  # noqa: E402
from epirect import apply_h, parse_kv as kv, read_matches, read_matrix, read_png  # noqa: E402,F401
SHARED = epirect.shared_data()


class Skip(Exception):
    """Raised by a test that cannot run here (e.g. ../shared/data absent)."""


# The data of ../shared/data that its README lets the repository carry
# (books, chess-raw: OpenCV's sample data, licence beside them): tests read
# them from tests/data, so that a public clone runs those tests too
COMMITTED = os.path.join(ROOT, "tests", "data")


def shared(*parts):
    """Path of a file of ../shared/data (or of its committed copy under
    tests/data); skip the test when it is absent."""
    c = os.path.join(COMMITTED, *parts)
    if parts and parts[0] in ("books", "chess-raw") and os.path.exists(c):
        return c
    p = os.path.join(SHARED, *parts)
    if not os.path.exists(p):
        raise Skip("needs %s (../shared/data is absent)" % p)
    return p


def tmpdir():
    return tempfile.mkdtemp(prefix="er_test_")


def run(prog, *args, check=None, timeout=600):
    """Run an executable of bin/ (or build/ for tools) by epirect.spawn;
    returns its Completed (returncode, stdout, stderr, cpu, peak_mb).
    check=0 asserts success."""
    exe = os.path.join(BIN, prog)
    if not os.path.exists(exe):
        exe = os.path.join(BUILD, prog)
    p = epirect.spawn([exe] + list(args), timeout=timeout)
    if check == 0:
        assert p.returncode == 0, "%s failed (%d): %s" % (prog, p.returncode, p.stderr)
    return p


def fit_pair(d, im0, im1, subpixel="affine"):
    """The pair as PNGs in d (converted by to_png when not PNG), its SIFT
    matches (ratio 0.8, sift_match --subpixel) and ORSA's F and inliers:
    (ims, m, F, inliers)."""
    ims = []
    for k, src in enumerate((im0, im1)):
        if src.endswith(".png"):
            ims.append(src)
        else:
            ims.append(os.path.join(d, "in%d.png" % k))
            run("to_png", src, ims[-1], check=0)
    m, F, inl = (os.path.join(d, n) for n in ("m.txt", "F.txt", "i.txt"))
    run("sift_match", "--ratio", 0.8, "--subpixel", subpixel, ims[0], ims[1], m, check=0)
    run("orsa_fundamental", ims[0], ims[1], m, F, inl, check=0)
    return ims, m, F, inl


def assert_error(p, prog, code=1, part=None):
    """A run-time error: exit code, one line 'prog: ...' on stderr."""
    assert p.returncode == code, "expected exit %d, got %d (stderr %r)" % (
        code, p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert lines and lines[0].startswith(prog + ": "), "stderr: %r" % p.stderr
    if code == 1:
        assert len(lines) == 1, "one error line expected: %r" % p.stderr
    if part:
        assert part in p.stderr, "%r not in %r" % (part, p.stderr)


def write_png(path, w, h, pixels, grey=True, declared=None):
    """Write an 8-bit PNG from a flat list of samples (epirect.write_png).
    declared=(W, H) writes another size into the header (for bad-file tests)."""
    epirect.write_png(path, w, h, pixels, 1 if grey else 3, 8, declared)


def write_png16(path, w, h, values):
    """Write a 16-bit grey PNG from a flat list of values in [0, 65535]."""
    epirect.write_png(path, w, h, values, 1, 16)


def write_matrix(path, M):
    with open(path, "w") as f:
        for r in M:
            f.write(" ".join("%.17g" % v for v in r) + "\n")


def committed_pair_matches(d):
    """A real pair a public clone carries (tests/data/chess-raw 06, 640x480),
    as PNGs in d, with its SIFT matches and ORSA's inliers: (ims, m, inliers)."""
    ims = []
    for side in ("left", "right"):
        ims.append(os.path.join(d, "%s06.png" % side))
        run("to_png", shared("chess-raw", "%s06.jpg" % side), ims[-1], check=0)
    m, F, inl = (os.path.join(d, n) for n in ("cm.txt", "cF.txt", "ci.txt"))
    run("sift_match", ims[0], ims[1], m, check=0)
    run("orsa_fundamental", ims[0], ims[1], m, F, inl, check=0)
    return ims, m, inl
