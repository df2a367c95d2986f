# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.formats - the project's formats from Python (src/README.txt, FILE
FORMATS): key=value output, matrices, matches, the PNG header; a small PNG
reader and writer and the homography of a point, for the tests and the
scripts."""
import io
import os
import struct
import zlib


def parse_kv(text):
    """key=value lines into a dict of strings ('#' comment lines skipped)."""
    out = {}
    for line in text.splitlines():
        if "=" in line and not line.lstrip().startswith("#"):
            k, v = line.split("=", 1)
            out[k.strip()] = v.strip()
    return out


def read_rectification(path):
    """The rectification file of a rectifier's --rect (src/io/er_rectfile.h)
    as a dict: version, method, framing, F (3x3 rows), and images, two dicts
    of size (w, h), lens (None for a pinhole, else its line's words), H (3x3
    rows, None for polar) and canvas (W, H).  ValueError on another
    version."""
    k = parse_kv(open(path).read())
    if k.get("rectification") != "1":
        raise ValueError("%s: not a rectification file of version 1" % path)
    rows = lambda v: [[float(a) for a in v.split()][3 * i:3 * i + 3] for i in range(3)]  # noqa: E731
    images = []
    for i in (0, 1):
        p = "image%d_" % i
        images.append({
            "size": tuple(int(v) for v in k[p + "size"].split()),
            "lens": None if k[p + "lens"] == "pinhole" else k[p + "lens"].split(),
            "H": None if k[p + "H"] == "none" else rows(k[p + "H"]),
            "canvas": tuple(int(v) for v in k[p + "canvas"].split())})
    return {"version": 1, "method": k["method"], "framing": k["framing"], "F": rows(k["F"]),
            "images": images}


def floats(value):
    """'1.5 2' -> [1.5, 2.0]; 'at_infinity dx dy' -> None."""
    if value is None or value.startswith("at_infinity"):
        return None
    return [float(v) for v in value.split()]


# The largest input these readers take (the executables' ER_TEXT_MAX_BYTES,
# and ER_IMAGE_MAX_PIXELS for a PNG): a device or a bomb is refused, not read
# until the memory runs out.
TEXT_MAX_BYTES = 256 << 20
IMAGE_MAX_PIXELS = 100000000


def _regular(path, limit):
    """path opened for reading when it is a regular file of at most limit
    bytes (O_NONBLOCK: a FIFO is refused, not waited on); ValueError."""
    import stat
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode) or st.st_size > limit:
        os.close(fd)
        raise ValueError("%s: not a regular file of at most %d MB" % (path, limit >> 20))
    os.set_blocking(fd, True)
    return os.fdopen(fd, "rb")


def read_matrix(path):
    """A matrix file (plain or bracket form) as a list of rows of floats."""
    rows = []
    with _regular(path, TEXT_MAX_BYTES) as fb, io.TextIOWrapper(fb) as f:
        for line in f:
            line = line.split("#")[0].replace("[", " ").replace("]", " ").replace(",", " ")
            for part in line.split(";"):
                vals = part.split()
                if vals:
                    rows.append([float(v) for v in vals])
    return rows


def read_matches(path):
    """A match file as a list of (x0, y0, x1, y1)."""
    out = []
    with _regular(path, TEXT_MAX_BYTES) as fb, io.TextIOWrapper(fb) as f:
        for line in f:
            vals = line.split("#")[0].split()
            if vals:
                out.append(tuple(float(v) for v in vals))
    return out


def png_size(path):
    """(width, height) of a PNG file from its header."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s: not a PNG file" % path)
    return (int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big"))


def png_chunk(kind, data):
    """One PNG chunk: length, type, data, CRC."""
    return (struct.pack(">I", len(data)) + kind + data +
            struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))


def read_png(path):
    """Decode an 8- or 16-bit grey or RGB non-interlaced PNG (what the
    project writes): returns (w, h, c, samples), a bytearray for 8 bits, a
    list of ints for 16."""
    with _regular(path, TEXT_MAX_BYTES) as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat = 8, b""
    while pos < len(data):
        n = struct.unpack(">I", data[pos:pos + 4])[0]
        t = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + n]
        if t == b"IHDR":
            w, h, depth, ctype, _, _, il = struct.unpack(">IIBBBBB", body)
            assert depth in (8, 16) and ctype in (0, 2) and il == 0
        elif t == b"IDAT":
            idat += body
        pos += 12 + n
    c = 1 if ctype == 0 else 3
    bpp = c * depth // 8
    if w * h > IMAGE_MAX_PIXELS:
        raise ValueError("%s: %dx%d is more than %d pixels" % (path, w, h, IMAGE_MAX_PIXELS))
    need = h * (w * bpp + 1)  # a bomb inflates beyond what its header declares: cut there
    raw = zlib.decompressobj().decompress(idat, need)
    stride = w * bpp
    out = bytearray(h * stride)
    prev = bytearray(stride)
    for y in range(h):
        ft = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            cc = prev[i - bpp] if i >= bpp else 0
            if ft == 1:
                line[i] = (line[i] + a) & 255
            elif ft == 2:
                line[i] = (line[i] + b) & 255
            elif ft == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ft == 4:
                p = a + b - cc
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - cc)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else cc)
                line[i] = (line[i] + pr) & 255
        out[y * stride:(y + 1) * stride] = line
        prev = line
    if depth == 16:
        return w, h, c, [out[2 * i] << 8 | out[2 * i + 1] for i in range(len(out) // 2)]
    return w, h, c, out


def write_png(path, w, h, samples, channels=1, depth=8, declared=None):
    """A grey (channels 1) or RGB (3) PNG of 8 or 16 bits from a flat
    sequence of samples, row by row (pure Python).  declared=(W, H) writes
    another size into the header (bad-file tests)."""
    fmt = ">H" if depth == 16 else ">B"
    row = w * channels
    raw = b"".join(b"\x00" + b"".join(struct.pack(fmt, int(v)) for v in
                                      samples[y * row:(y + 1) * row]) for y in range(h))
    W, H = declared or (w, h)
    ihdr = struct.pack(">IIBBBBB", W, H, depth, 0 if channels == 1 else 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) +
                png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b""))


def apply_h(H, x, y):
    """The point (x, y) through the homography H (3 rows of 3)."""
    z = H[2][0] * x + H[2][1] * y + H[2][2]
    return ((H[0][0] * x + H[0][1] * y + H[0][2]) / z,
            (H[1][0] * x + H[1][1] * y + H[1][2]) / z)
