# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""to_png: JPEG input decoded to the same pixels as the embedded PNG (made by
OpenCV from the same JPEG); bad input."""
import os

from testlib import DEMO_DATA, assert_error, kv, read_png, run, shared, tmpdir
import epirect  # noqa: E402  (testlib puts demo/ on the path)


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


def test_header_too_large_refused_before_allocating():
    """A small JPEG whose header declares 30000x30000 (900 Mpx): refused by
    OpenCV's decoder from the header (our limit in its environment), not
    after allocating gigabytes; one line, no output."""
    from testlib import BIN, ROOT
    src = os.path.join(ROOT, "tests", "data", "books", "left.jpg")
    data = bytearray(open(src, "rb").read())
    i, patched = 2, False
    while i + 9 < len(data):  # the frame header: FF Cn, length, precision, height, width
        if data[i] != 0xFF:
            i += 1
            continue
        mk = data[i + 1]
        if 0xC0 <= mk <= 0xCF and mk not in (0xC4, 0xC8, 0xCC):
            data[i + 5:i + 9] = bytes([30000 >> 8, 30000 & 255, 30000 >> 8, 30000 & 255])
            patched = True
            break
        i += 2 + (data[i + 2] << 8 | data[i + 3]) if mk not in (0xD8, 0x01) else 2
    assert patched
    d = tmpdir()
    big, out = os.path.join(d, "big.jpg"), os.path.join(d, "o.png")
    with open(big, "wb") as f:
        f.write(data)
    env = dict(os.environ)
    env.pop("OPENCV_IO_MAX_IMAGE_PIXELS", None)
    q = epirect.spawn([os.path.join(BIN, "to_png"), big, out], env=env)
    err = q.stderr
    assert q.returncode == 1, err
    assert err.startswith("to_png: ") and err.count("\n") == 1 and "100 Mpx" in err, err
    assert q.peak_mb < 300, "peak %d MB" % q.peak_mb
    assert not os.path.exists(out)
    os.remove(big)
