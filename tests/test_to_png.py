# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""to_png: JPEG input decoded to the same pixels as the embedded PNG (made by
OpenCV from the same JPEG); bad input."""
import os

from testlib import DEMO_DATA, assert_error, kv, read_png, run, shared, tmpdir


def test_jpeg_to_png():
    src = shared("books", "left.jpg")
    d = tmpdir()
    out = os.path.join(d, "l.png")
    k = kv(run("to_png", src, out, check=0).stdout)
    assert (k["width"], k["height"], k["channels"]) == ("612", "459", "3")
    a = read_png(out)
    b = read_png(os.path.join(DEMO_DATA, "books", "left.png"))
    assert a[:3] == b[:3]
    diff = max(abs(x - y) for x, y in zip(a[3], b[3]))
    assert diff <= 1, diff


def test_bad_input():
    d = tmpdir()
    out = os.path.join(d, "o.png")
    bad = os.path.join(d, "x.jpg")
    with open(bad, "w") as f:
        f.write("not a jpeg")
    for src, part in ((bad, "cannot read"), (os.path.join(d, "missing.jpg"), "cannot open")):
        assert_error(run("to_png", src, out), "to_png", 1, part)
        assert not os.path.exists(out)
    assert_error(run("to_png", os.path.join(DEMO_DATA, "books", "left.png"),
                     "/nonexistent/o.png"), "to_png", 1, "cannot write")
