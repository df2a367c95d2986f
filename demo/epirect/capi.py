# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.capi - the library in memory, through ctypes (no process, no
file): the rectification of matches given as numpy arrays, the same numbers
as the executables (tests/test_capi.py: byte for byte).

    import numpy as np, epirect
    m = np.loadtxt("m.txt")                       # n x 4: x0 y0 x1 y1
    r = epirect.rectify(m[:, :2], m[:, 2:], (612, 459), (612, 459))
    r["H0"], r["H1"], r["canvas"], r["F"], r["inliers"], r["rows_rms"]

The shared library is build/liber.so of the repository (make), or the one
pip installed inside the package (epirect/lib/liber.so); its call is
er_flat_rectify_matches (src/lib/er_flat.h).  ctypes releases the GIL
during the call.  numpy is needed here only.
"""
import ctypes
import os

from .tools import ROOT

METHODS = {"hartley": 0, "loop_zhang": 1, "gluckman": 2}
FRAMES = {"full": 0, "valid": 1, "input": 2}
DISTORTIONS = {"none": 0, "shared": 1, "each": 2, "auto": 3}


class _Flat(ctypes.Structure):
    """er_flat_rectify of er_flat.h, field by field."""
    _fields_ = [("matches", ctypes.POINTER(ctypes.c_double)), ("n", ctypes.c_int),
                ("w0", ctypes.c_int), ("h0", ctypes.c_int), ("w1", ctypes.c_int),
                ("h1", ctypes.c_int), ("method", ctypes.c_int), ("frame", ctypes.c_int),
                ("have_F", ctypes.c_int), ("F", ctypes.c_double * 9),
                ("seed", ctypes.c_uint64), ("distortion", ctypes.c_int),
                ("inlier", ctypes.POINTER(ctypes.c_ubyte)), ("ninliers", ctypes.c_int),
                ("lens_lambda", ctypes.c_double * 2), ("H0", ctypes.c_double * 9),
                ("H1", ctypes.c_double * 9), ("W", ctypes.c_int), ("H", ctypes.c_int),
                ("rows_rms", ctypes.c_double), ("rows_max", ctypes.c_double),
                ("valid_fraction", ctypes.c_double * 2), ("msg", ctypes.c_char * 512)]


class LibraryError(RuntimeError):
    """The library refused: .message is its own line."""

    def __init__(self, message):
        RuntimeError.__init__(self, message)
        self.message = message


_LIB = []


def library_path():
    """The package's own liber.so (pip), else the repository's build/liber.so."""
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lib", "liber.so")
    repo = os.path.join(ROOT, "build", "liber.so")
    return repo if os.path.exists(repo) else here


def _lib():
    if not _LIB:
        path = library_path()
        if not os.path.exists(path):
            raise LibraryError("%s: not built (run make)" % path)
        lib = ctypes.CDLL(path)
        lib.er_flat_rectify_matches.argtypes = [ctypes.POINTER(_Flat)]
        lib.er_flat_rectify_matches.restype = ctypes.c_int
        _LIB.append(lib)
    return _LIB[0]


def _points(name, p):
    import numpy as np
    a = np.asarray(p)
    if a.dtype.kind not in "fiu":
        raise ValueError("%s: numbers expected, got an array of %s" % (name, a.dtype))
    a = np.ascontiguousarray(a, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError("%s: an n x 2 array of points expected, got shape %s" % (name, a.shape))
    if not np.isfinite(a).all():
        raise ValueError("%s: NaN or infinite coordinates" % name)
    return a


def _size(name, s):
    try:
        w, h = (int(v) for v in s)
    except (TypeError, ValueError):
        raise ValueError("%s: (width, height) expected, got %r" % (name, s))
    if w < 1 or h < 1:
        raise ValueError("%s: positive sizes expected, got %r" % (name, s))
    return w, h


def rectify(p0, p1, size0, size1, method="loop_zhang", frame="valid", F=None, seed=42,
            distortion="none"):
    """The rectification of matches p0 (image 0) <-> p1 (image 1), n x 2
    arrays of pixel coordinates: F estimated as orsa_fundamental does (unless
    given, x1^T F x0 = 0: then every match is an inlier), then the method
    (hartley, loop_zhang, gluckman) framed as asked.  Returns a dict of
    numpy arrays and numbers: F, H0, H1 (3 x 3, original pixels -> canvas),
    canvas (W, H), inliers (n booleans), lens_lambda, rows_rms, rows_max,
    valid_fraction.  ValueError on bad arrays, LibraryError on a refusal."""
    import numpy as np
    a, b = _points("p0", p0), _points("p1", p1)
    if len(a) != len(b):
        raise ValueError("p0 and p1: as many points expected (%d, %d)" % (len(a), len(b)))
    for key, table, v in (("method", METHODS, method), ("frame", FRAMES, frame),
                          ("distortion", DISTORTIONS, distortion)):
        if v not in table:
            raise ValueError("%s: one of %s, not %r" % (key, ", ".join(table), v))
    (w0, h0), (w1, h1) = _size("size0", size0), _size("size1", size1)
    m = np.ascontiguousarray(np.hstack([a, b]))
    flags = np.zeros(len(m), dtype=np.uint8)
    r = _Flat()
    r.matches = m.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    r.n = len(m)
    r.w0, r.h0, r.w1, r.h1 = w0, h0, w1, h1
    r.method, r.frame = METHODS[method], FRAMES[frame]
    r.distortion = DISTORTIONS[distortion]
    r.seed = int(seed)
    if F is not None:
        Fa = np.ascontiguousarray(F, dtype=np.float64).reshape(9)
        if not np.isfinite(Fa).all():
            raise ValueError("F: NaN or infinite entries")
        r.have_F = 1
        r.F[:] = list(Fa)
    r.inlier = flags.ctypes.data_as(ctypes.POINTER(ctypes.c_ubyte))
    if _lib().er_flat_rectify_matches(ctypes.byref(r)) != 0:
        raise LibraryError(r.msg.decode("utf-8", "replace"))
    mat = lambda v: np.array(list(v), dtype=np.float64).reshape(3, 3)  # noqa: E731
    return {"F": mat(r.F), "H0": mat(r.H0), "H1": mat(r.H1), "canvas": (r.W, r.H),
            "inliers": flags.astype(bool), "ninliers": r.ninliers,
            "lens_lambda": (r.lens_lambda[0], r.lens_lambda[1]), "rows_rms": r.rows_rms,
            "rows_max": r.rows_max, "valid_fraction": (r.valid_fraction[0], r.valid_fraction[1])}
