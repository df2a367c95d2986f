# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The demo: end to end on the default pair, JPEG input, different sizes,
the epipole inside (polarect), unrelated images, a missing file; the IPOL
description; the results page in a real headless browser."""
import json
import os
import re
import shutil
import sys

from testlib import BUILD, DEMO_DATA, ROOT, Skip, run, shared, tmpdir
import epirect  # noqa: E402  (testlib puts demo/ on the path)

DEMO = os.path.join(ROOT, "demo", "run_demo.py")
LEFT = os.path.join(DEMO_DATA, "books", "left.png")
RIGHT = os.path.join(DEMO_DATA, "books", "right.png")
_cache = {}


def demo(*args):
    p = epirect.spawn([sys.executable, DEMO] + list(args), timeout=600)
    return p


def default_run():
    """One demo run on the default pair, shared by the tests."""
    if "out" not in _cache:
        out = os.path.join(tmpdir(), "demo")
        p = demo(LEFT, RIGHT, "--out", out)
        assert p.returncode == 0, p.stdout + p.stderr
        _cache["out"], _cache["stdout"] = out, p.stdout
    return _cache["out"]


def strict_json(path):
    """JSON as JavaScript's JSON.parse reads it: NaN, Infinity refused."""
    def refuse(name):
        raise ValueError("%s: %s is not JSON" % (path, name))
    return json.loads(open(path).read(), parse_constant=refuse)


def test_default_pair_end_to_end():
    out = default_run()
    s = strict_json(os.path.join(out, "summary.json"))
    assert s["image0"] == {"w": 612, "h": 459} and s["image1"] == {"w": 612, "h": 459}
    assert s["matches"] >= 50 and s["inliers"] >= 50
    assert len(s["F"]) == 3 and all(len(r) == 3 for r in s["F"])
    assert set(s["methods"]) == {"hartley", "loop_zhang", "gluckman", "quasi_euclidean", "polar"}
    for name, m in s["methods"].items():
        assert m["status"] == "ok", (name, m["error"])
        keys = ("output_size", "rect_error_px", "disparity_range", "seconds") + (
            ("min_local_scale", "valid_fraction") if name == "polar" else
            ("H0", "H1", "orthogonality_deg", "aspect_ratio", "area_ratio"))
        for key in keys:
            assert key in m, (name, key)
        assert m["rect_error_px"]["rms"] < 1.0, (name, m["rect_error_px"])
        files = ("map0.txt", "map1.txt", "rectified_0.png", "rectified_1.png",
                 "composite.png") if name == "polar" else (
                 "H0.txt", "H1.txt", "rectified_0.png", "rectified_1.png", "original_0.png",
                 "original_1.png", "composite.png")
        for f in files:
            assert os.path.getsize(os.path.join(out, name, f)) > 0, (name, f)
    info = epirect.parse_kv(open(os.path.join(out, "algo_info.txt")).read())
    assert info["loop_zhang_status"] == "ok" and int(info["inliers"]) == s["inliers"]
    # the disparity of each homography method: a preview and its figures, or
    # the reason why not (and IPOL's gallery condition says which)
    with_disp = 0
    for name, m in s["methods"].items():
        if name == "polar":
            continue
        dp = m["disparity"]
        assert info[name + "_disparity_ok"] == ("1" if dp["valid_fraction"] is not None else "0")
        if dp["valid_fraction"] is None:
            assert dp["error"].startswith("disparity: "), dp
            continue
        with_disp += 1
        assert 0.05 < dp["valid_fraction"] <= 1, (name, dp)
        assert os.path.getsize(os.path.join(out, name, "disparity_preview.png")) > 0
        assert not os.path.exists(os.path.join(out, name, "plain_0.png"))  # removed
    assert with_disp >= 2, s["methods"]
    # progress: one line per step with its time
    assert re.search(r"rectify_pair \(matches, F\)\s+ok \(\d+\.\d+ s\)", _cache["stdout"])


def test_rerun_into_used_folder():
    """A second run into the same folder writes a fresh set: the files of the
    first run that the second does not make are gone, other files stay."""
    out = os.path.join(tmpdir(), "rerun")
    p = demo(LEFT, RIGHT, "--out", out, "--method", "all")
    assert p.returncode == 0, p.stderr
    mine = os.path.join(out, "notes.txt")
    open(mine, "w").write("the user's own file\n")
    cb = os.path.join(DEMO_DATA, "chessboard")
    p = demo(os.path.join(cb, "left01.png"), os.path.join(cb, "right01.png"), "--out", out,
             "--method", "calibrated", "--cameras", os.path.join(cb, "P1.txt"),
             os.path.join(cb, "P2.txt"))
    assert p.returncode == 0, p.stderr
    assert open(mine).read() == "the user's own file\n"
    assert not os.path.exists(os.path.join(out, "hartley", "H0.txt"))
    s = json.load(open(os.path.join(out, "summary.json")))
    assert list(s["methods"]) == ["calibrated"]
    # a failed run leaves no stale page of the earlier one
    p = demo(LEFT, os.path.join(cb, "left01.png"), "--out", out)
    assert p.returncode == 1
    assert os.path.exists(os.path.join(out, "demo_failure.txt"))
    for f in ("index.html", "summary.json", "algo_info.txt", "calibrated/H0.txt"):
        assert not os.path.exists(os.path.join(out, f)), f
    assert os.path.exists(mine)


def test_inputs_already_in_place():
    """IPOL's run: the inputs are ./input_0.png and ./input_1.png, --out ."""
    d = tmpdir()
    for k, src in enumerate((LEFT, RIGHT)):
        shutil.copyfile(src, os.path.join(d, "input_%d.png" % k))
    p = epirect.spawn([sys.executable, DEMO, "input_0.png", "input_1.png", "--out", ".",
                       "--method", "hartley"], cwd=d)
    assert p.returncode == 0, p.stdout + p.stderr
    with open(os.path.join(d, "input_0.png"), "rb") as f, open(LEFT, "rb") as g:
        assert f.read() == g.read()
    assert os.path.exists(os.path.join(d, "hartley", "composite.png"))


def test_ipol_mode_failures_exit_0():
    d = tmpdir()
    p = demo("--ipol", os.path.join(d, "nope.png"), RIGHT, "--out", d)
    assert p.returncode == 0, p.stderr
    assert "nope.png" in open(os.path.join(d, "demo_failure.txt")).read()
    p = demo(os.path.join(d, "nope.png"), RIGHT, "--out", d)
    assert p.returncode == 1


def test_jpeg_input():
    l, r = shared("books", "left.jpg"), shared("books", "right.jpg")
    out = os.path.join(tmpdir(), "jpg")
    p = demo(l, r, "--out", out, "--method", "loop_zhang")
    assert p.returncode == 0, p.stdout + p.stderr
    with open(os.path.join(out, "input_0.png"), "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    s = json.load(open(os.path.join(out, "summary.json")))
    assert s["methods"]["loop_zhang"]["status"] == "ok"


def test_different_sizes():
    d = tmpdir()
    small = os.path.join(d, "small.png")
    run("tool_warp", RIGHT, small, 520, 400, 0.95, 0, -10, 0, 0.95, -8, 0, 0, 1, check=0)
    out = os.path.join(d, "out")
    p = demo(LEFT, small, "--out", out, "--method", "all")
    assert p.returncode == 0, p.stdout + p.stderr
    s = json.load(open(os.path.join(out, "summary.json")))
    assert s["image1"] == {"w": 520, "h": 400}
    assert any(m["status"] == "ok" for m in s["methods"].values()), s["methods"]


def test_epipole_inside_polarect():
    c0, c1 = shared("polarect", "corridor0.jpg"), shared("polarect", "corridor1.jpg")
    out = os.path.join(tmpdir(), "polar")
    p = demo(c0, c1, "--out", out)
    assert p.returncode == 0, p.stdout + p.stderr
    s = json.load(open(os.path.join(out, "summary.json")))
    for name, m in s["methods"].items():
        if name == "polar":   # any geometry: it rectifies this pair
            assert m["status"] == "ok" and m["min_local_scale"] >= 1 - 1e-9, m
            continue
        assert m["status"] == "failed", name
        assert "epipole inside image" in m["error"], (name, m["error"])
    page = open(os.path.join(out, "index.html")).read()
    assert "failed" in page and "epipole inside image" in page


def test_unrelated_images():
    out = os.path.join(tmpdir(), "unrelated")
    p = demo(LEFT, os.path.join(DEMO_DATA, "chessboard", "left01.png"), "--out", out)
    assert p.returncode != 0
    msg = open(os.path.join(out, "demo_failure.txt")).read()
    assert len(msg) > 40 and ("scene" in msg or "matches" in msg), msg


def test_missing_file():
    out = os.path.join(tmpdir(), "missing")
    p = demo(os.path.join(out, "nope.png"), RIGHT, "--out", out)
    assert p.returncode != 0
    assert "nope.png" in open(os.path.join(out, "demo_failure.txt")).read()


def test_truncated_input_named():
    """A truncated PNG: the failure names the user's file, not the demo's copy."""
    d = tmpdir()
    bad = os.path.join(d, "holiday.png")
    with open(LEFT, "rb") as f, open(bad, "wb") as g:
        g.write(f.read()[:3000])
    out = os.path.join(d, "trunc")
    p = demo(bad, RIGHT, "--out", out)
    assert p.returncode != 0
    msg = open(os.path.join(out, "demo_failure.txt")).read()
    assert "the left image (%s)" % bad in msg and "truncated" in msg, msg
    assert "input_0.png" not in msg, msg


def test_calibrated_default():
    cb = os.path.join(DEMO_DATA, "chessboard")
    out = os.path.join(tmpdir(), "calib")
    p = demo(os.path.join(cb, "left01.png"), os.path.join(cb, "right01.png"), "--out", out,
             "--method", "calibrated", "--cameras", os.path.join(cb, "P1.txt"),
             os.path.join(cb, "P2.txt"))
    assert p.returncode == 0, p.stdout + p.stderr
    m = json.load(open(os.path.join(out, "summary.json")))["methods"]["calibrated"]
    assert m["status"] == "ok" and m["rect_error_px"]["rms"] < 1.0, m


def chromium():
    for c in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(c)
        if p:
            return p
    return None


def test_results_page_in_browser():
    exe = chromium()
    if not exe:
        raise Skip("no chromium (scripts/install_deps.sh --test installs it)")
    out = default_run()
    # the page with a check appended: its title says whether every image loaded
    check = os.path.join(out, "_check.html")
    with open(os.path.join(out, "index.html")) as f:
        html = f.read()
    html = html.replace("</body>", "<script>window.addEventListener('load',function(){"
                        "var bad=[],im=document.images;for(var i=0;i<im.length;i++){"
                        "if(!im[i].complete||im[i].naturalWidth===0)"
                        "bad.push(im[i].getAttribute('src'));}"
                        "var r=document.getElementById('recommendation');"
                        "var pos=r?Math.round(r.getBoundingClientRect().bottom):-1;"
                        "var c=document.querySelector('.card');"
                        "var card=c?(c.className+'@'+Math.round(c.getBoundingClientRect().top)"
                        "+'#'+c.querySelector('a').getAttribute('href')):'none';"
                        "document.title=(bad.length?"
                        "'IMAGES BROKEN: '+bad.join(' '):'images ok: '+im.length)+"
                        "' first-card: '+card+' recommendation-bottom: '+pos;});"
                        "</script></body>")
    with open(check, "w") as f:
        f.write(html)
    page = "file://" + check
    prof = tmpdir()
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--user-data-dir=" + prof, "--allow-file-access-from-files",
             "--virtual-time-budget=10000"]
    p = epirect.spawn([exe] + flags + ["--dump-dom", page], timeout=120)
    m = re.search(r"<title>(.*?)</title>", p.stdout)
    assert m, "no page title in the DOM: " + p.stderr[-500:]
    assert m.group(1).startswith("images ok: "), m.group(1)
    # the recommendation visible without scrolling in a 1400x900 window
    # (--dump-dom lays the page out at the default 800x600: as strict)
    bottom = int(m.group(1).split("recommendation-bottom: ")[1])
    assert 0 < bottom <= 600, m.group(1)
    # a card per result, the recommended one first, its top in the first screen
    card = m.group(1).split("first-card: ")[1].split()
    rec = strict_json(os.path.join(out, "summary.json"))["recommendation"]["method"]
    assert card[0] == "card" and card[1].startswith("rec@"), m.group(1)
    top, href = card[1][4:].split("#", 1)
    assert 0 < int(top) <= 600 and href == "#" + rec, m.group(1)
    assert html.count("<div class='card'>") + html.count("<div class='card rec'>") == sum(
        1 for v in strict_json(os.path.join(out, "summary.json"))["methods"].values()
        if v["status"] == "ok")
    assert html.count("disparity_preview.png") >= 2, "no disparity preview on the page"
    assert int(m.group(1).split(": ")[1].split()[0]) >= 10
    shot_dir = os.path.join(BUILD, "screenshots")
    os.makedirs(shot_dir, exist_ok=True)
    shot = os.path.join(shot_dir, "index.png")
    epirect.spawn([exe] + flags + ["--window-size=1400,2400", "--screenshot=" + shot, page],
                  timeout=120)
    assert os.path.getsize(shot) > 10000, "no screenshot"
    os.remove(check)
    print("screenshot: %s" % shot)


def test_distorted_pair_lens_found():
    """A pair recorded through a radial distortion (../shared gt-distorted):
    the demo finds the lens, every method rectifies through it, polar
    included (inlier rows error well under the pinhole's 0.3-0.5 px), the
    page says so; the default pair keeps no lens."""
    pdir = shared("gt-distorted", "cones_distorted")
    out = os.path.join(tmpdir(), "dist")
    p = demo(os.path.join(pdir, "im0.png"), os.path.join(pdir, "im1.png"), "--out", out)
    assert p.returncode == 0, p.stdout + p.stderr
    s = strict_json(os.path.join(out, "summary.json"))
    assert s["lens"]["lambda"] < -0.05, s["lens"]
    assert os.path.exists(os.path.join(out, "lens.txt"))
    for name in ("hartley", "loop_zhang", "gluckman", "quasi_euclidean"):
        m = s["methods"][name]
        assert m["status"] == "ok" and m.get("lens"), (name, m)
        assert m["rect_error_px"]["rms"] < 0.2, (name, m["rect_error_px"])
    m = s["methods"]["polar"]
    assert m["status"] == "ok" and m.get("lens"), m
    assert m["rect_error_input_rms_px"] < 0.2, m
    assert "Lens distortion found" in open(os.path.join(out, "index.html")).read()
    sd = json.load(open(os.path.join(default_run(), "summary.json")))
    assert sd["lens"]["lambda"] == 0, sd["lens"]
    assert not os.path.exists(os.path.join(default_run(), "lens.txt"))


def test_an_input_at_a_demo_name_is_never_replaced():
    """The user's own u/input_1.png given as image 0 with --out u: refused
    (the demo would write image 1's copy there, then list the user's file as
    its own and delete it on the next run); the file untouched."""
    d = tmpdir()
    u = os.path.join(d, "u")
    os.mkdir(u)
    mine = os.path.join(u, "input_1.png")
    shutil.copy(LEFT, mine)
    before = open(mine, "rb").read()
    p = demo(mine, RIGHT, "--out", u, "--method", "hartley")
    assert p.returncode == 1 and "give another output folder" in p.stderr, p.stderr
    assert open(mine, "rb").read() == before
    assert sorted(n for n in os.listdir(u) if n != ".run_demo.lock") == ["input_1.png"]
    shutil.rmtree(d)


def test_no_write_through_a_link_in_the_folder():
    """A symbolic link where the demo once staged its input copies
    (.input_0.tmp.png) pointing outside --out: the run succeeds and the file
    it points to is untouched (the copies get names of their own, O_EXCL)."""
    d = tmpdir()
    u = os.path.join(d, "u")
    os.mkdir(u)
    victim = os.path.join(d, "victim.txt")
    with open(victim, "w") as f:
        f.write("mine\n")
    for k in (0, 1):
        os.symlink(victim, os.path.join(u, ".input_%d.tmp.png" % k))
    p = demo(LEFT, RIGHT, "--out", u, "--method", "hartley")
    assert p.returncode == 0, p.stdout + p.stderr
    assert open(victim).read() == "mine\n"
    assert os.path.islink(os.path.join(u, ".input_0.tmp.png"))
    assert not [n for n in os.listdir(u) if n.endswith(".tmp.png") and
                not os.path.islink(os.path.join(u, n))]
    shutil.rmtree(d)


def test_crash_in_the_options_probe_is_a_runtime_error():
    """An executable that crashes (SIGSEGV) or cannot start (exit 127: a
    missing library) when the wrapper first asks for its options is a crash
    too, not a refusal: run_demo --ipol exits 1 naming it, and writes no
    demo_failure.txt that would hide it from IPOL's editors."""
    d = tmpdir()
    real = os.path.join(ROOT, "bin")
    for tag, body in (("segv", "kill -SEGV $$"), ("127", "exit 127")):
        fake = os.path.join(d, "bin_" + tag)
        os.makedirs(fake)
        for name in os.listdir(real):
            os.symlink(os.path.join(real, name), os.path.join(fake, name))
        os.remove(os.path.join(fake, "rectify_pair"))
        with open(os.path.join(fake, "rectify_pair"), "w") as f:
            f.write("#!/bin/sh\n%s\n" % body)
        os.chmod(os.path.join(fake, "rectify_pair"), 0o755)
        out = os.path.join(d, "o_" + tag)
        p = demo(LEFT, RIGHT, "--out", out, "--ipol", "--bin", fake)
        assert p.returncode == 1, (tag, p.returncode, p.stdout + p.stderr)
        assert "rectify_pair" in p.stderr, (tag, p.stderr)
        assert not os.path.exists(os.path.join(out, "demo_failure.txt")), tag
    shutil.rmtree(d)


def test_crash_is_a_runtime_error():
    """An executable killed by a signal is not a refusal: run_demo --ipol
    exits 1 (IPOL's runtime error, mailed to the editors) and says which
    program; a clean refusal stays demo_failure.txt with exit 0."""
    d = tmpdir()
    fake = os.path.join(d, "bin")
    os.makedirs(fake)
    real = os.path.join(ROOT, "bin")
    for name in os.listdir(real):
        os.symlink(os.path.join(real, name), os.path.join(fake, name))
    os.remove(os.path.join(fake, "rectify_hartley"))
    with open(os.path.join(fake, "rectify_hartley"), "w") as f:
        f.write("#!/bin/sh\n[ \"$1\" = --help-options ] && exec %s \"$@\"\nkill -SEGV $$\n"
                % os.path.join(real, "rectify_hartley"))
    os.chmod(os.path.join(fake, "rectify_hartley"), 0o755)
    out = os.path.join(d, "o")
    p = demo(LEFT, RIGHT, "--out", out, "--ipol", "--bin", fake)
    assert p.returncode == 1, p.stdout + p.stderr
    assert "rectify_hartley: killed by SIGSEGV" in p.stderr, p.stderr
    assert not os.path.exists(os.path.join(out, "demo_failure.txt"))
    # the others still ran and the page says why Hartley has no result
    s = json.load(open(os.path.join(out, "summary.json")))
    assert s["methods"]["loop_zhang"]["status"] == "ok"
    assert "SIGSEGV" in s["methods"]["hartley"]["error"]


def test_output_folder_owned():
    """The demo removes only what its manifest says it wrote, and never
    writes or removes through a symbolic link (issue: it deleted the user's
    index.html, and v/H0.txt through a linked method folder)."""
    d = tmpdir()
    u = os.path.join(d, "u")
    os.makedirs(u)
    with open(os.path.join(u, "index.html"), "w") as f:
        f.write("mine\n")
    p = demo("/nonexistent.png", RIGHT, "--out", u)
    assert p.returncode == 1 and "did not write" in p.stderr, p.stderr
    assert open(os.path.join(u, "index.html")).read() == "mine\n"
    # a linked method folder: refused, the target untouched
    s, v = os.path.join(d, "s"), os.path.join(d, "v")
    os.makedirs(s)
    os.makedirs(v)
    with open(os.path.join(v, "H0.txt"), "w") as f:
        f.write("theirs\n")
    os.symlink(v, os.path.join(s, "hartley"))
    p = demo(LEFT, RIGHT, "--out", s)
    assert p.returncode == 1 and "symbolic link" in p.stderr, p.stderr
    assert open(os.path.join(v, "H0.txt")).read() == "theirs\n"
    # a link named index.html: not written through
    t = os.path.join(d, "t")
    os.makedirs(t)
    target = os.path.join(d, "target.html")
    with open(target, "w") as f:
        f.write("keep\n")
    os.symlink(target, os.path.join(t, "index.html"))
    p = demo(LEFT, RIGHT, "--out", t)
    assert p.returncode == 1, p.stdout
    assert open(target).read() == "keep\n"
    # a run writes its manifest; the next run removes only what it lists
    w = os.path.join(d, "w")
    assert demo(LEFT, RIGHT, "--out", w, "--method", "hartley").returncode == 0
    listed = json.load(open(os.path.join(w, ".run_demo_manifest.json")))
    assert "index.html" in listed and os.path.join("hartley", "H0.txt") in listed
    with open(os.path.join(w, "notes.txt"), "w") as f:
        f.write("mine\n")
    assert demo(LEFT, RIGHT, "--out", w, "--method", "gluckman").returncode == 0
    assert not os.path.exists(os.path.join(w, "hartley", "H0.txt"))
    assert open(os.path.join(w, "notes.txt")).read() == "mine\n"


def test_display_sizes_and_full_size_pairs():
    """The page's images at display size, made from display copies of the
    inputs, and the full-size pair: on a 2.5 Mpx pair (books upsampled) every
    image the galleries show is within its budget, the full-size rectified
    images are those warp_epipolar makes from the full inputs; above the
    budget only the recommended method's pair is written."""
    sys.path.insert(0, os.path.join(ROOT, "demo"))
    import epirect
    import run_demo
    d = tmpdir()
    big = []
    for k, src in enumerate((LEFT, RIGHT)):
        Hm = os.path.join(d, "up.txt")
        with open(Hm, "w") as f:  # 3x about pixel centres
            f.write("3 0 1\n0 3 1\n0 0 1\n")
        big.append(os.path.join(d, "big%d.png" % k))
        run("warp_epipolar", "--size", "1836", "1377", src, Hm, big[-1], check=0)
    out = os.path.join(d, "out")
    p = demo(big[0], big[1], "--out", out, "--method", "loop_zhang", "--frame", "input")
    assert p.returncode == 0, p.stdout + p.stderr
    s = strict_json(os.path.join(out, "summary.json"))
    m = s["methods"]["loop_zhang"]
    assert m["status"] == "ok" and m["full_size"], m
    px = lambda f: epirect.png_size(os.path.join(out, f))  # noqa: E731
    for k in (0, 1):
        w, h = px("input_%d_preview.png" % k)
        assert w * h <= run_demo.SOURCE_MAX_PIXELS and w < 1836, (w, h)
        w, h = px("loop_zhang/preview_%d.png" % k)
        assert w * h <= run_demo.PREVIEW_MAX_PIXELS and w < m["output_size"][0], (w, h)
        w, h = px("loop_zhang/original_%d.png" % k)
        assert w * h <= run_demo.PREVIEW_MAX_PIXELS and w < 1836, (w, h)
        assert list(px("loop_zhang/rectified_%d.png" % k)) == m["output_size"]
        # the full-size image: the warp of the full input, byte for byte
        ref = os.path.join(d, "ref%d.png" % k)
        run("warp_epipolar", "--size", *m["output_size"], "--lines", run_demo.LINES,
            "--compression", run_demo.FULL_SIZE_COMPRESSION,
            "--inliers", os.path.join(out, "inliers.txt"), "--side", k,
            os.path.join(out, "input_%d.png" % k), os.path.join(out, "loop_zhang",
                                                                "H%d.txt" % k), ref, check=0)
        with open(ref, "rb") as a, open(os.path.join(out, "loop_zhang",
                                                     "rectified_%d.png" % k), "rb") as b:
            assert a.read() == b.read(), k
    for f in ("inputs_matches.png", "loop_zhang/composite.png"):
        w, h = px(f)
        assert w * h <= run_demo.COMPOSITE_MAX_PIXELS + 4 * h, (f, w, h)
    # the rule above the budget: the recommended method alone, or none
    class A:
        full_size = "auto"
    big_s = {"image0": {"w": 4000, "h": 3000}, "image1": {"w": 4000, "h": 3000},
             "methods": {n: {"status": "ok", "_full": {}} for n in ("hartley", "loop_zhang")},
             "recommendation": {"method": "loop_zhang"}}
    assert run_demo.full_size_methods(A, big_s) == ["loop_zhang"]
    big_s["recommendation"] = {"method": None}
    assert run_demo.full_size_methods(A, big_s) == []
    A.full_size = "all"
    assert run_demo.full_size_methods(A, big_s) == ["hartley", "loop_zhang"]
    shutil.rmtree(d)


def test_swapped_copies_lock_and_signals():
    """The demo's own copies given swapped are both read before either is
    written; a second demo into a folder in use says it is busy and touches
    nothing; SIGTERM ends the running executable before the demo exits."""
    import fcntl
    import signal
    import time
    d = tmpdir()
    sw = os.path.join(d, "sw")
    p = demo(LEFT, RIGHT, "--out", sw, "--method", "hartley")
    assert p.returncode == 0, p.stderr
    a, b = (open(os.path.join(sw, "input_%d.png" % k), "rb").read() for k in (0, 1))
    p = demo(os.path.join(sw, "input_1.png"), os.path.join(sw, "input_0.png"), "--out", sw,
             "--method", "hartley")
    assert p.returncode == 0, p.stderr
    assert open(os.path.join(sw, "input_0.png"), "rb").read() == b
    assert open(os.path.join(sw, "input_1.png"), "rb").read() == a
    assert not [n for n in os.listdir(sw) if n.startswith(".input_")]
    # busy: the lock held by another run (here, this process)
    before = {n: os.path.getmtime(os.path.join(sw, n)) for n in os.listdir(sw)}
    fd = os.open(os.path.join(sw, ".run_demo.lock"), os.O_RDWR)
    fcntl.flock(fd, fcntl.LOCK_EX)
    try:
        p = demo(LEFT, RIGHT, "--out", sw)
    finally:
        os.close(fd)
    assert p.returncode == 1 and "busy" in p.stderr, (p.returncode, p.stderr)
    assert {n: os.path.getmtime(os.path.join(sw, n)) for n in os.listdir(sw)} == before
    # SIGTERM while an executable runs: it is ended, the demo exits 143
    out = os.path.join(d, "term")
    q = epirect.start([sys.executable, DEMO, LEFT, RIGHT, "--out", out])
    t0 = time.time()
    while time.time() - t0 < 20:  # until the first executable has started
        if os.path.exists(os.path.join(out, "input_0.png")):
            break
        time.sleep(0.02)
    time.sleep(0.2)
    q.send_signal(signal.SIGTERM)
    _, err = q.communicate(timeout=60)
    assert q.returncode == 128 + signal.SIGTERM, (q.returncode, err)
    assert "stopped by SIGTERM" in err, err
    time.sleep(0.1)
    alive = running_in(out)
    assert not alive, alive
    shutil.rmtree(d)


def running_in(folder):
    """The command lines of the processes still running that name folder."""
    alive = []
    for pid in os.listdir("/proc"):
        try:
            cmd = open("/proc/%s/cmdline" % pid, "rb").read().decode(errors="replace")
        except OSError:
            continue
        if folder in cmd:
            alive.append(cmd)
    return alive


def test_killed_runs_then_a_rerun():
    """SIGKILL at several moments of a run (nothing of the demo's own can
    react), then a run into the same folder: it succeeds, no executable of
    the killed run outlives it (ER_DIE_WITH_PARENT), and the user's own file
    in the folder is untouched."""
    import signal
    import time
    d = tmpdir()
    out = os.path.join(d, "k")
    os.mkdir(out)
    mine = os.path.join(out, "notes.txt")
    with open(mine, "w") as f:
        f.write("mine\n")
    for delay in (0.05, 0.3, 0.6, 1.0):
        q = epirect.start([sys.executable, DEMO, LEFT, RIGHT, "--out", out])
        time.sleep(delay)
        q.send_signal(signal.SIGKILL)
        q.communicate(timeout=60)
        time.sleep(0.3)  # the children's SIGTERM
        alive = running_in(out)
        assert not alive, (delay, alive)
    p = demo(LEFT, RIGHT, "--out", out, "--method", "hartley")
    assert p.returncode == 0, p.stdout + p.stderr
    assert open(mine).read() == "mine\n"
    s = json.load(open(os.path.join(out, "summary.json")))
    assert s["methods"]["hartley"]["status"] == "ok"
    assert not [n for n in os.listdir(out) if n.endswith(".tmp") or ".tmp" in n], os.listdir(out)
    shutil.rmtree(d)
