# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.formats - the project's text formats read from Python (README.txt,
FILE FORMATS): key=value output, matrices, matches, the PNG header."""


def parse_kv(text):
    """key=value lines into a dict of strings."""
    out = {}
    for line in text.splitlines():
        if "=" in line:
            k, v = line.split("=", 1)
            out[k.strip()] = v.strip()
    return out


def floats(value):
    """'1.5 2' -> [1.5, 2.0]; 'at_infinity dx dy' -> None."""
    if value is None or value.startswith("at_infinity"):
        return None
    return [float(v) for v in value.split()]


def read_matrix(path):
    """A matrix file (plain or bracket form) as a list of rows of floats."""
    rows = []
    with open(path) as f:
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
    with open(path) as f:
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
