# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""A failed run leaves every existing file as it was: outputs equal to an
input or to each other, and non-regular or read-only targets, are refused up
front; a write that fails late removes only the run's own temporary files;
SIGINT / SIGTERM remove them too.  Bad data is refused, not turned into
garbage."""
import os
import resource
import shutil
import signal
import stat
import struct
import time
import zlib

from testlib import BIN, DEMO_DATA, SHARED, assert_error, kv, run, tmpdir, write_png
import epirect  # noqa: E402  (testlib puts demo/ on the path)

LEFT = os.path.join(DEMO_DATA, "books", "left.png")
RIGHT = os.path.join(DEMO_DATA, "books", "right.png")


def setup():
    d = tmpdir()
    a, b, m = (os.path.join(d, n) for n in ("a.png", "b.png", "m.txt"))
    for src, dst in ((LEFT, a), (RIGHT, b)):
        with open(src, "rb") as f, open(dst, "wb") as g:
            g.write(f.read())
    run("sift_match", "--ratio", 0.8, a, b, m, check=0)
    I = os.path.join(d, "I.txt")
    open(I, "w").write("1 0 0\n0 1 0\n0 0 1\n")
    return d, a, b, m, I


def snapshot(d):
    """Every file of d with its content."""
    out = {}
    for n in sorted(os.listdir(d)):
        p = os.path.join(d, n)
        if os.path.islink(p):
            out[n] = "link:" + os.readlink(p)
        elif os.path.isfile(p):
            out[n] = open(p, "rb").read()
        else:
            out[n] = "dir"
    return out


def test_outputs_equal_to_inputs_refused():
    d, a, b, m, I = setup()
    before = snapshot(d)
    assert_error(run("sift_match", a, b, a), "sift_match", part="refusing to overwrite the input")
    F, inl = os.path.join(d, "F.txt"), os.path.join(d, "i.txt")
    assert_error(run("orsa_fundamental", a, b, m, m, inl), "orsa_fundamental",
                 part="refusing to overwrite the input")
    assert_error(run("orsa_fundamental", a, b, m, F, F), "orsa_fundamental",
                 part="named for two outputs")
    # the same file through another spelling
    assert_error(run("warp_epipolar", a, I, os.path.join(d, ".", "a.png")), "warp_epipolar",
                 part="refusing to overwrite the input")
    assert_error(run("rectify_hartley", a, b, m, m, os.path.join(d, "H.txt"),
                     os.path.join(d, "H.txt")), "rectify_hartley", part="named for two outputs")
    # two new files that are one: by their folder's inode and their name
    os.mkdir(os.path.join(d, "sub"))
    before = snapshot(d)
    for x, y in (("new.txt", os.path.join(".", "new.txt")),
                 ("a2.txt", os.path.join("sub", "..", "a2.txt"))):
        p = epirect.spawn([os.path.join(BIN, "orsa_fundamental"), a, b, m, x, y], cwd=d)
        assert_error(p, "orsa_fundamental", part="named for two outputs")
    assert snapshot(d) == before


def test_modes_kept_and_umask_honoured():
    """A replaced file keeps its mode; a new one gets 0666 less the umask."""
    d, a, b, m, I = setup()
    F, inl = os.path.join(d, "F.txt"), os.path.join(d, "i.txt")
    open(F, "w").write("old\n")
    os.chmod(F, 0o640)

    def umask027():
        os.umask(0o027)
    p = epirect.spawn([os.path.join(BIN, "orsa_fundamental"), a, b, m, F, inl],
                      preexec_fn=umask027)
    assert p.returncode == 0, p.stderr
    assert stat.S_IMODE(os.stat(F).st_mode) == 0o640, oct(os.stat(F).st_mode)
    assert stat.S_IMODE(os.stat(inl).st_mode) == 0o640, oct(os.stat(inl).st_mode)
    assert open(F).read() != "old\n"
    os.chmod(F, 0o600)
    run("orsa_fundamental", a, b, m, F, inl, check=0)
    assert stat.S_IMODE(os.stat(F).st_mode) == 0o600


def test_sticky_folder_checked_before_any_work():
    """In a sticky folder another user's file cannot be replaced (rename
    fails): refused up front, before any output is written."""
    if os.geteuid() != 0:
        from testlib import Skip
        raise Skip("needs root to run a tool as another user")
    d, a, b, m, I = setup()
    st = os.path.join(d, "st")
    os.mkdir(st)
    os.chmod(st, 0o1777)
    os.chmod(d, 0o755)
    up = os.path.dirname(d)  # the suite's folder (0700): passable for the test
    mode = stat.S_IMODE(os.stat(up).st_mode)
    os.chmod(up, mode | 0o711)
    for n in (a, b, m):
        os.chmod(n, 0o644)
    F, inl = os.path.join(st, "F.txt"), os.path.join(st, "inl.txt")
    open(inl, "w").write("root's\n")
    os.chmod(inl, 0o666)  # writable by all, but in a sticky folder

    def nobody():
        os.setgid(65534)
        os.setuid(65534)
    # the executable copied beside the data: the build folder may be out of
    # another user's reach (a clone in a 0700 folder)
    import shutil
    exe = os.path.join(d, "orsa_fundamental")
    shutil.copy(os.path.join(BIN, "orsa_fundamental"), exe)
    os.chmod(exe, 0o755)
    try:
        p = epirect.spawn([exe, a, b, m, F, inl], preexec_fn=nobody)
    except PermissionError:
        from testlib import Skip
        raise Skip("the temporary folder is out of another user's reach")
    finally:
        os.chmod(up, mode)
    assert_error(p, "orsa_fundamental", part="sticky")
    assert not os.path.exists(F) and open(inl).read() == "root's\n"
    assert sorted(os.listdir(st)) == ["inl.txt"]


def test_special_targets_refused():
    d, a, b, m, I = setup()
    os.mkdir(os.path.join(d, "adir"))
    ro = os.path.join(d, "ro.png")
    open(ro, "w").write("read-only\n")
    os.chmod(ro, stat.S_IRUSR | stat.S_IRGRP)
    os.symlink(ro, os.path.join(d, "link.png"))
    before = snapshot(d)
    for target, part in (("adir", "not a regular file"), ("ro.png", "read-only"),
                         ("link.png", "symbolic link")):
        p = run("warp_epipolar", a, I, os.path.join(d, target))
        assert_error(p, "warp_epipolar", part=part)
    assert_error(run("warp_epipolar", a, I, "/dev/null"), "warp_epipolar",
                 part="not a regular file")
    assert snapshot(d) == before
    os.chmod(ro, stat.S_IRUSR | stat.S_IWUSR)


def test_late_failure_keeps_existing_files():
    """The third output cannot be written (a file-size limit: EFBIG) after the
    first two were: the existing out.png and mask stay as they were, and no
    temporary file is left."""
    d, a, b, m, I = setup()
    out, mask, orig = (os.path.join(d, n) for n in ("out.png", "mask.png", "orig.png"))
    open(out, "w").write("the user's out.png\n")
    open(mask, "w").write("the user's mask\n")
    before = snapshot(d)

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (100000, 100000))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    p = epirect.spawn([os.path.join(BIN, "warp_epipolar"), "--size", "10", "10", "--mask", mask,
                       "--lines", "3", "--original", orig, a, I, out], preexec_fn=limit)
    assert_error(p, "warp_epipolar", part="orig.png")
    assert ".tmp" not in p.stderr, p.stderr   # the message names the user's file
    assert snapshot(d) == before, sorted(snapshot(d))
    # a run that fails in its body (a singular homography): the targets stay
    bad = os.path.join(d, "bad.txt")
    open(bad, "w").write("0 0 0\n0 0 0\n0 0 0\n")
    p = run("warp_epipolar", "--mask", mask, a, bad, out)
    assert p.returncode == 1
    assert open(out).read() == "the user's out.png\n"
    assert open(mask).read() == "the user's mask\n"
    assert not [n for n in os.listdir(d) if ".tmp" in n], os.listdir(d)


def test_signals_remove_temporaries():
    d, a, b, m, I = setup()
    big = os.path.join(d, "zoom.txt")
    open(big, "w").write("8 0 3.5\n0 8 3.5\n0 0 1\n")
    out = os.path.join(d, "out.png")
    open(out, "w").write("before\n")
    for sig in (signal.SIGTERM, signal.SIGINT):
        p = epirect.start([os.path.join(BIN, "warp_epipolar"), "--size", "4896", "3672",
                           "--interp", "spline", "--mask", os.path.join(d, "mask.png"),
                           a, big, out])
        time.sleep(0.4)
        p.send_signal(sig)
        p.communicate(timeout=60)
        assert p.returncode == -sig, (sig, p.returncode)
        left = [n for n in os.listdir(d) if ".tmp" in n]
        assert not left, (sig, left)
        assert open(out).read() == "before\n"
        assert not os.path.exists(os.path.join(d, "mask.png"))


def test_success_replaces_all_outputs_together():
    d, a, b, m, I = setup()
    out, mask = os.path.join(d, "out.png"), os.path.join(d, "mask.png")
    open(out, "w").write("old\n")
    p = run("warp_epipolar", "--mask", mask, a, I, out, check=0)
    assert kv(p.stdout)["output_size"] == "612 459"
    with open(out, "rb") as f, open(mask, "rb") as g:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n" and g.read(8) == b"\x89PNG\r\n\x1a\n"
    assert sorted(os.listdir(d)) == ["I.txt", "a.png", "b.png", "m.txt", "mask.png", "out.png"]


def fit(d, a, b, m):
    F, inl = os.path.join(d, "F.txt"), os.path.join(d, "i.txt")
    run("orsa_fundamental", a, b, m, F, inl, check=0)
    return F, inl


def test_bad_data_refused():
    d, a, b, m, I = setup()
    F, inl = fit(d, a, b, m)
    H0, H1 = os.path.join(d, "H0.txt"), os.path.join(d, "H1.txt")
    # one match repeated 60 times is one match
    dup = os.path.join(d, "dup.txt")
    first = open(inl).readline()
    open(dup, "w").write(first * 60)
    assert_error(run("rectify_hartley", a, b, F, dup, H0, H1), "rectify_hartley",
                 part="1 distinct inliers (of 60)")
    # F of the images in the other order
    rows = [l.split() for l in open(F) if l.strip()]
    Ft = os.path.join(d, "Ft.txt")
    open(Ft, "w").write("\n".join(" ".join(r[j] for r in rows) for j in range(3)) + "\n")
    assert_error(run("rectify_loop_zhang", a, b, Ft, inl, H0, H1), "rectify_loop_zhang",
                 part="other order")
    assert not os.path.exists(H0)
    # F at any scale is F
    big = os.path.join(d, "Fbig.txt")
    open(big, "w").write("\n".join(" ".join("%.17g" % (float(v) * 1e300) for v in r)
                                   for r in rows) + "\n")
    k1 = kv(run("rectify_hartley", a, b, F, inl, H0, H1, check=0).stdout)
    k2 = kv(run("rectify_hartley", a, b, big, inl, H0, H1, check=0).stdout)
    assert k1["rect_error_rms_px"] == k2["rect_error_rms_px"], (k1, k2)
    hbig = os.path.join(d, "Hbig.txt")
    open(hbig, "w").write("1e300 0 0\n0 1e300 0\n0 0 1e300\n")
    run("warp_epipolar", a, hbig, os.path.join(d, "w.png"), check=0)
    # rectify_metrics: no inliers, a 1-pixel-high image
    empty = os.path.join(d, "empty.txt")
    open(empty, "w").write("")
    assert_error(run("rectify_metrics", a, b, I, I, empty), "rectify_metrics",
                 part="no inliers")
    thin = os.path.join(d, "thin.png")
    write_png(thin, 30, 1, [100] * 30)
    one = os.path.join(d, "one.txt")
    open(one, "w").write("1 0 1 0\n")
    assert_error(run("rectify_metrics", thin, thin, I, I, one), "rectify_metrics",
                 part="at least 2x2")
    # text inputs: a device that never ends, a file over the size cap
    for prog, args in (("fit_fundamental", ("/dev/zero", F + ".new")),
                       ("warp_epipolar", (a, "/dev/zero", os.path.join(d, "w2.png")))):
        assert_error(run(prog, *args), prog, part="not a regular file")
    huge = os.path.join(d, "huge.txt")
    with open(huge, "wb") as fh:
        fh.truncate((256 << 20) + 10)  # sparse: no disk used
    assert_error(run("fit_fundamental", huge, F + ".new"), "fit_fundamental",
                 part="larger than 256 MB")
    os.remove(huge)
    assert not os.path.exists(F + ".new")
    # rectify_calibrated: matches outside the images
    cb = os.path.join(DEMO_DATA, "chessboard")
    far = os.path.join(d, "far.txt")
    open(far, "w").write("5000 10 20 30\n")
    assert_error(run("rectify_calibrated", "--matches", far, os.path.join(cb, "left01.png"),
                     os.path.join(cb, "right01.png"), os.path.join(cb, "P1.txt"),
                     os.path.join(cb, "P2.txt"), H0, H1), "rectify_calibrated",
                 part="outside the images")


def test_hostile_images():
    d = tmpdir()
    # a JPEG cut short: libjpeg would fill the rest with grey; one line, no output
    jpg = os.path.join(SHARED, "books", "left.jpg")
    if os.path.exists(jpg):
        src, out = os.path.join(d, "cut.jpg"), os.path.join(d, "cut.png")
        open(src, "wb").write(open(jpg, "rb").read()[:3000])
        assert_error(run("to_png", src, out), "to_png", part="truncated")
        assert not os.path.exists(out)
    # an 80-byte PNG declaring a 1.9 GB iTXt chunk: refused without allocating it
    raw = b"".join(b"\x00" + bytes(4) for _ in range(4))

    def chunk(t, data, length=None):
        n = len(data) if length is None else length
        return (struct.pack(">I", n) + t + data +
                struct.pack(">I", zlib.crc32(t + data) & 0xffffffff))
    bomb = os.path.join(d, "bomb.png")
    open(bomb, "wb").write(b"\x89PNG\r\n\x1a\n" +
                           chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 4, 8, 0, 0, 0, 0)) +
                           chunk(b"iTXt", b"", 1900000000) + chunk(b"IDAT", zlib.compress(raw)) +
                           chunk(b"IEND", b""))
    I = os.path.join(d, "I.txt")
    open(I, "w").write("1 0 0\n0 1 0\n0 0 1\n")

    def limit():  # (AddressSanitizer's shadow memory cannot live under a limit)
        if "ASAN_OPTIONS" not in os.environ:
            resource.setrlimit(resource.RLIMIT_AS, (300 << 20, 300 << 20))
    p = epirect.spawn([os.path.join(BIN, "warp_epipolar"), bomb, I, os.path.join(d, "o.png")],
                      preexec_fn=limit)
    assert_error(p, "warp_epipolar", part="truncated")
    # 100 zTXt chunks, each 8 KB inflating to just under libpng's 8 MB cap (a
    # 0.8 MB file): skipped unread (they were inflated, 18 ms each); the
    # image itself is read
    import time
    z = b"k\x00\x00" + zlib.compress(bytes((8 << 20) - 4096), 9)
    bombs = os.path.join(d, "ztxt.png")
    open(bombs, "wb").write(b"\x89PNG\r\n\x1a\n" +
                            chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 4, 8, 0, 0, 0, 0)) +
                            b"".join(chunk(b"zTXt", z) for _ in range(100)) +
                            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    assert os.path.getsize(bombs) < 1 << 20
    t = time.time()
    run("warp_epipolar", bombs, I, os.path.join(d, "o.png"), check=0)
    assert time.time() - t < 0.5, time.time() - t
    os.remove(os.path.join(d, "o.png"))
    # headers declaring 6000x4000 and 3000x2400 (7.2 Mpx, over SIFT's 7 Mpx:
    # its scale space would take over 2 GB): sift_match refuses before
    # decoding
    for wh in ((6000, 4000), (3000, 2400)):
        huge = os.path.join(d, "huge.png")
        write_png(huge, 2, 2, [0] * 4, declared=wh)
        p = run("sift_match", huge, huge, os.path.join(d, "m.txt"))
        assert_error(p, "sift_match", part="use --max-pixels")


def test_stdout_write_error_fails_the_run():
    """The printed figures are an output: a full standard output (/dev/full)
    fails the run with one line, and no output file is committed."""
    if not os.path.exists("/dev/full"):
        from testlib import Skip
        raise Skip("no /dev/full on this system")
    d = tmpdir()
    left = os.path.join(DEMO_DATA, "books", "left.png")
    right = os.path.join(DEMO_DATA, "books", "right.png")
    m = os.path.join(d, "m.txt")
    run("sift_match", left, right, m, check=0)
    F, inl = os.path.join(d, "F.txt"), os.path.join(d, "i.txt")
    with open("/dev/full", "w") as full:
        p = epirect.spawn([os.path.join(BIN, "orsa_fundamental"), left, right, m, F, inl],
                          stdout=full)
    assert p.returncode == 1, p.stderr
    assert p.stderr.startswith("orsa_fundamental: cannot write the standard output"), p.stderr
    assert not os.path.exists(F) and not os.path.exists(inl)


def test_crafted_files_finish_or_refuse():
    """Every seed of the fuzzers (PNG of every kind, matrices, matches) given
    to the programs that read it: each finishes within 30 s and 2 GB - a
    result or one error line, exit 0 or 1, never a crash."""
    import glob
    from testlib import ROOT
    d = tmpdir()
    I = os.path.join(d, "I.txt")
    open(I, "w").write("1 0 0\n0 1 0\n0 0 1\n")

    def limit():
        if "ASAN_OPTIONS" not in os.environ:
            resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
    runs = 0
    for f in sorted(glob.glob(os.path.join(ROOT, "tests", "fuzz", "corpus_fuzz_*", "*"))):
        cmds = [["warp_epipolar", f, I, os.path.join(d, "o.png")],
                ["sift_match", f, f, os.path.join(d, "m.txt")],
                ["fit_fundamental", f, os.path.join(d, "F.txt")],
                ["rectify_metrics", LEFT, RIGHT, f, f, f]]
        for c in cmds:
            p = epirect.spawn([os.path.join(BIN, c[0])] + c[1:], timeout=30, preexec_fn=limit)
            assert p.returncode in (0, 1), (c, p.returncode, p.stderr[-300:])
            if p.returncode == 1:
                assert p.stderr.startswith(c[0] + ": ") and p.stderr.count("\n") == 1, \
                    (c, p.stderr)
            runs += 1
    assert runs >= 60, runs


def test_long_names_and_stale_temporaries():
    """An output name of 240 characters is written (its temporaries stay
    within NAME_MAX); temporaries a SIGKILLed run left beside a target are
    removed by the next run writing it - only ours by their exact pattern,
    only those untouched for a minute."""
    d, a, b, m, I = setup()
    long_name = os.path.join(d, "F" * 236 + ".txt")
    inl = os.path.join(d, "i.txt")
    run("orsa_fundamental", a, b, m, long_name, inl, check=0)
    assert os.path.getsize(long_name) > 0
    F = os.path.join(d, "F.txt")
    stale = [F + ".tmpAb12Cd", F + ".tmpAb12Cd.tmpZZ9x8y", F + ".oldQ1w2E3"]
    kept = [F + ".tmpFRESH1", F + ".tmp_notours", os.path.join(d, "G.txt.tmpAb12Cd")]
    for p in stale + kept:
        open(p, "w").write("left\n")
    old = time.time() - 3600
    for p in stale + kept[1:]:
        os.utime(p, (old, old))
    run("orsa_fundamental", a, b, m, F, inl, check=0)
    assert not any(os.path.exists(p) for p in stale), [p for p in stale if os.path.exists(p)]
    assert all(os.path.exists(p) for p in kept)


def test_demo_on_crafted_files():
    """The demo given each PNG seed of the fuzzers (every kind, interlaced,
    16-bit, palette, tiny), each truncated to half, an empty file and a text
    file, as image 0 beside a real image 1: a result, or a failure said in
    demo_failure.txt and on stderr - exit 1, no traceback; with --ipol,
    exit 0 and the failure on the page (IPOL's contract)."""
    import glob
    import sys
    from testlib import ROOT
    seeds = sorted(glob.glob(os.path.join(ROOT, "tests", "fuzz", "corpus_fuzz_png", "*")))
    assert len(seeds) >= 10, seeds
    d = tmpdir()
    for i, f in enumerate(list(seeds)):
        data = open(f, "rb").read()
        seeds.append(os.path.join(d, "half%d.png" % i))
        open(seeds[-1], "wb").write(data[:len(data) // 2])
    for name, data in (("empty.png", b""), ("text.png", b"not an image\n")):
        seeds.append(os.path.join(d, name))
        open(seeds[-1], "wb").write(data)
    for k, f in enumerate(seeds):
        for ipol in ([], ["--ipol"]):
            out = os.path.join(tmpdir(), "o%d" % k)
            p = epirect.spawn([sys.executable, os.path.join(ROOT, "demo", "run_demo.py"), f,
                               LEFT, "--out", out, *ipol], timeout=300)
            assert "Traceback" not in p.stderr + p.stdout, (f, p.stderr[-500:])
            assert p.returncode == (0 if ipol else (0, 1)[os.path.exists(
                os.path.join(out, "demo_failure.txt"))]), (f, ipol, p.returncode, p.stderr)
            if os.path.exists(os.path.join(out, "demo_failure.txt")):
                text = open(os.path.join(out, "demo_failure.txt")).read().strip()
                assert text and "\n" not in text.strip("\n").split("\n")[0], (f, text)
            else:
                assert os.path.exists(os.path.join(out, "summary.json")), (f, p.stderr)


def test_a_fifo_is_refused_not_waited_on():
    """Every reader opens its input without blocking and checks its type on
    the opened descriptor: a FIFO (which would wait for a writer forever) is
    refused at once with one line - the text, PNG, decoder and calibration
    readers alike."""
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    for n in ("f.txt", "f.png", "f.yml", "f.jpg"):
        os.mkfifo(f(n))
    with open(f("H.txt"), "w") as fh:
        fh.write("1 0 0\n0 1 0\n0 0 1\n")
    cb = os.path.join(DEMO_DATA, "chessboard")
    cases = [["fit_fundamental", f("f.txt"), f("F.txt")],
             ["warp_epipolar", f("f.png"), f("H.txt"), f("o.png")],
             ["warp_epipolar", LEFT, f("f.txt"), f("o.png")],
             ["to_png", f("f.jpg"), f("o.png")],
             ["rectify_calibrated", os.path.join(cb, "left01.png"),
              os.path.join(cb, "right01.png"), f("f.yml"), f("f.yml"), f("H0.txt"),
              f("H1.txt")]]
    for c in cases:
        p = epirect.spawn([os.path.join(BIN, c[0])] + c[1:], timeout=20)
        assert p.returncode == 1, (c, p.returncode, p.stderr)
        assert "not a regular file" in p.stderr and p.stderr.count("\n") == 1, (c, p.stderr)
    assert sorted(os.listdir(d)) == ["H.txt", "f.jpg", "f.png", "f.txt", "f.yml"]
    shutil.rmtree(d)


def test_calibration_files_bounded_before_opencv_parses_them():
    """OpenCV's FileStorage recurses without a bound and inflates .gz without
    one: nested YAML, JSON and XML (100-210 KB that overflowed its stack), a
    compressed file and an oversized one are refused with one line, at once;
    the rig's real files still read (tests/test_rectify_calibrated.py)."""
    import gzip
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    files = {
        "deep.yml": "%YAML:1.0\n---\nM1: " + "[" * 50000 + "\n",
        "deep_json.yml": '{"M1": ' + "[" * 50000 + "\n",  # JSON by its content
        "deep.xml": '<?xml version="1.0"?>\n<opencv_storage>' + "<a>" * 30000 + "\n",
        "dashes.yml": "%YAML:1.0\n---\nM1:\n  " + "- " * 30000 + "1\n",
        "big.yml": "%YAML:1.0\n---\n" + "# padding\n" * 200000,
    }
    for n, text in files.items():
        with open(f(n), "w") as fh:
            fh.write(text)
    with gzip.open(f("c.yml.gz"), "wb") as fh:
        fh.write(b"%YAML:1.0\n---\n" + b" " * 10000000)
    cb = os.path.join(DEMO_DATA, "chessboard")
    ims = [os.path.join(cb, "left01.png"), os.path.join(cb, "right01.png")]
    for n, part in (("deep.yml", "nested"), ("deep_json.yml", "nested"), ("deep.xml", "nested"),
                    ("dashes.yml", "nested"), ("big.yml", "more than a calibration file"),
                    ("c.yml.gz", "compressed")):
        p = epirect.spawn([os.path.join(BIN, "rectify_calibrated"), *ims, f(n), f(n), f("H0.txt"),
                           f("H1.txt")], timeout=30)
        assert p.returncode == 1, (n, p.returncode, p.stderr[-300:])
        assert part in p.stderr and p.stderr.count("\n") == 1, (n, p.stderr)
    assert not os.path.exists(f("H0.txt"))
    shutil.rmtree(d)


def test_python_readers_and_wrapper_bounded():
    """The wrapper's readers take regular files of bounded size and a PNG
    inflated no further than its header declares; a list value cannot carry
    another option into a command line."""
    def refused(fn, *args, **kw):
        try:
            fn(*args, **kw)
        except ValueError as e:
            return str(e)
        raise AssertionError("%s%r accepted" % (fn.__name__, args))

    assert "regular file" in refused(epirect.read_matches, "/dev/zero")
    assert "regular file" in refused(epirect.read_matrix, "/dev/zero")
    d = tmpdir()
    bomb = os.path.join(d, "bomb.png")
    raw = zlib.compress(b"\x00" * 60000000, 9)  # 60 MB of rows for a 100 x 100 image
    ihdr = struct.pack(">IIBBBBB", 100, 100, 8, 0, 0, 0, 0)
    with open(bomb, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + epirect.png_chunk(b"IHDR", ihdr) +
                epirect.png_chunk(b"IDAT", raw) + epirect.png_chunk(b"IEND", b""))
    t0 = time.time()
    w, h, c, px = epirect.read_png(bomb)
    assert (w, h, c, len(px)) == (100, 100, 1, 10000) and time.time() - t0 < 5
    t = epirect.Tools()
    msg = refused(t.sift_match, LEFT, RIGHT, os.path.join(d, "m.txt"),
                  ratio=["0.8", "--max-pixels", "1000"])
    assert "takes 1 value" in msg, msg
    assert not os.path.exists(os.path.join(d, "m.txt"))
    shutil.rmtree(d)


def test_dense_matcher_bounded_before_it_allocates():
    """disparity on a 20000 x 100 strip with inliers 4283 px apart either way
    (18 KB PNGs and a 94-byte file once took 3.5 GB and 67 s, and aborted
    under a 2 GB cap): refused at once with its memory, under a 2 GB cap."""
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    w, h = 20000, 100
    row = bytes((x * 7) % 251 for x in range(w))
    raw = b"".join(b"\x00" + row for _ in range(h))
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)
    for k in (0, 1):
        with open(f("s%d.png" % k), "wb") as fh:
            fh.write(b"\x89PNG\r\n\x1a\n" + epirect.png_chunk(b"IHDR", ihdr) +
                     epirect.png_chunk(b"IDAT", zlib.compress(raw, 9)) +
                     epirect.png_chunk(b"IEND", b""))
        with open(f("H%d.txt" % k), "w") as fh:
            fh.write("1 0 0\n0 1 0\n0 0 1\n")
    with open(f("i.txt"), "w") as fh:
        fh.write("100 50 4383 50\n5000 50 717 50\n")

    def limit():  # (AddressSanitizer's shadow memory cannot live under a limit)
        if "ASAN_OPTIONS" not in os.environ:
            resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
    t0 = time.time()
    p = epirect.spawn([os.path.join(BIN, "disparity"), f("s0.png"), f("s1.png"), f("H0.txt"),
                       f("H1.txt"), f("i.txt"), f("d.png")], timeout=60, preexec_fn=limit)
    assert p.returncode == 1 and "would need about" in p.stderr, (p.returncode, p.stderr)
    assert p.stderr.count("\n") == 1 and time.time() - t0 < 20
    assert not os.path.exists(f("d.png"))
    shutil.rmtree(d)
