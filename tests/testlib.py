"""Helpers shared by the Python tests (standard library only)."""
import os
import struct
import subprocess
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
BUILD = os.path.join(ROOT, "build")
DEMO_DATA = os.path.join(ROOT, "demo", "data")
SHARED = os.environ.get("ER_SHARED_DATA",
                        os.path.join(os.path.dirname(ROOT), "shared", "data"))


class Skip(Exception):
    """Raised by a test that cannot run here (e.g. ../shared/data absent)."""


def shared(*parts):
    """Path of a file of ../shared/data; skip the test when it is absent."""
    p = os.path.join(SHARED, *parts)
    if not os.path.exists(p):
        raise Skip("needs %s (../shared/data is absent)" % p)
    return p


def tmpdir():
    return tempfile.mkdtemp(prefix="er_test_")


def run(prog, *args, check=None):
    """Run an executable of bin/ (or build/ for tools); returns CompletedProcess.
    check=0 asserts success; check='fail' asserts exit 1 with one error line."""
    exe = os.path.join(BIN, prog)
    if not os.path.exists(exe):
        exe = os.path.join(BUILD, prog)
    p = subprocess.run([exe] + [str(a) for a in args], capture_output=True,
                       text=True, timeout=600)
    if check == 0:
        assert p.returncode == 0, "%s failed (%d): %s" % (prog, p.returncode, p.stderr)
    return p


def kv(stdout):
    """Parse key=value lines."""
    out = {}
    for line in stdout.splitlines():
        if "=" in line:
            k, v = line.split("=", 1)
            out[k.strip()] = v.strip()
    return out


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


def read_matches(path):
    out = []
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].split()
            if line:
                out.append(tuple(float(v) for v in line))
    return out


def read_matrix(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].split()
            if line:
                rows.append([float(v) for v in line])
    return rows


def write_png(path, w, h, pixels, grey=True, declared=None):
    """Write an 8-bit PNG from a flat list of samples (pure Python).
    declared=(W, H) writes another size into the header (for bad-file tests)."""
    c = 1 if grey else 3
    raw = b"".join(b"\x00" + bytes(pixels[y * w * c:(y + 1) * w * c])
                   for y in range(h))
    W, H = declared or (w, h)

    def chunk(t, data):
        return (struct.pack(">I", len(data)) + t + data +
                struct.pack(">I", zlib.crc32(t + data) & 0xffffffff))
    ihdr = struct.pack(">IIBBBBB", W, H, 8, 0 if grey else 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) +
                chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def apply_h(H, x, y):
    z = H[2][0] * x + H[2][1] * y + H[2][2]
    return ((H[0][0] * x + H[0][1] * y + H[0][2]) / z,
            (H[1][0] * x + H[1][1] * y + H[1][2]) / z)
