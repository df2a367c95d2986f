# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""IPOL's run step replayed exactly, from ipol_description.json: the inputs
named as IPOL names them (input_0.png, input_1.png, input_2.txt, ...) in a
fresh working directory, the run line substituted with string.Template and
split without a shell (the classic demo runner), or given to bash -c with the
parameters in the environment (the Docker demo runner), the DDL's timeout;
then every file that a visible result names must exist, the page must link
no missing file, and a failure must be demo_failure.txt with exit status 0."""
import json
import os
import re
import shlex
import shutil
import string

from testlib import BIN, DEMO_DATA, ROOT, kv, run, shared, tmpdir

import epirect  # noqa: E402 (on the path through testlib)

DDL = json.load(open(os.path.join(ROOT, "ipol_description.json")))
BOOKS = [os.path.join(DEMO_DATA, "books", n) for n in ("left.png", "right.png")]
CHESS = os.path.join(DEMO_DATA, "chessboard")


def js_eval(expr, info, params):
    """The few JavaScript forms the DDL's visibility conditions use (info.k,
    params.k, .length, ==, >, &&, ||), with JavaScript's loose comparison of
    the strings of algo_info.txt to numbers."""
    def value(d, k):
        v = d.get(k)
        if isinstance(v, str):
            try:
                return float(v)
            except ValueError:
                return v
        return v
    py = re.sub(r"\b(info|params)\.(\w+)\.length", r"len(str(value(\1, '\2') or ''))", expr)
    py = re.sub(r"(?<!')\b(info|params)\.(\w+)", r"value(\1, '\2')", py)
    py = py.replace("&&", " and ").replace("||", " or ")
    return bool(eval(py, {"value": value, "len": len, "str": str},
                     {"info": info, "params": params}))


def read_info(work):
    p = os.path.join(work, "algo_info.txt")
    if not os.path.exists(p):
        return {}
    return kv(open(p).read())


def replay(inputs, overrides=None, docker=False):
    """Run the DDL's run line as IPOL does; returns (work dir, exit status, info)."""
    work = tmpdir()
    for k, src in enumerate(inputs):
        if src is not None:
            ext = DDL["inputs"][k]["ext"]
            shutil.copyfile(src, os.path.join(work, "input_%d%s" % (k, ext)))
    params = {}
    for p in DDL["params"]:
        params[p["id"]] = p["default_value"] if "default_value" in p else p["values"]["default"]
    params.update(overrides or {})
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([BIN, os.path.join(ROOT, "demo"), env.get("PATH", "")])
    timeout = DDL["general"]["timeout"]
    if docker:  # bash -c, the parameters as environment variables
        env.update({k: str(v) for k, v in params.items()})
        cmd = ["/bin/bash", "-c", DDL["run"]]
    else:       # string.Template, then split as run_demo_base does
        line = string.Template(DDL["run"]).substitute(
            dict({k: str(v) for k, v in params.items()}, bin=BIN + "/"))
        cmd = shlex.split(" ".join(line.split()))
    p = epirect.spawn(cmd, cwd=work, env=env, timeout=timeout)
    with open(os.path.join(work, "stdout.txt"), "w") as f:
        f.write(p.stdout)
    return work, p.returncode, read_info(work), params, p.stderr


def named_files(info, params):
    """The files named by the results that are visible for this run."""
    out = []
    for r in DDL["results"]:
        if "visible" in r and not js_eval(r["visible"], info, params):
            continue
        c = r["contents"]
        if r["type"] == "gallery":
            for entry in c.values():
                if "visible" in entry and not js_eval(entry["visible"], info, params):
                    continue
                out += entry["img"] if isinstance(entry["img"], list) else [entry["img"]]
        elif r["type"] in ("html_file", "text_file"):
            out.append(c)
        elif r["type"] == "file_download":
            out += list(c.values()) if isinstance(c, dict) else [c]
    return out


def check_success(work, code, info, params, stderr):
    assert code == 0, stderr
    assert not os.path.exists(os.path.join(work, "demo_failure.txt")), \
        open(os.path.join(work, "demo_failure.txt")).read()
    for f in named_files(info, params):
        assert os.path.isfile(os.path.join(work, f)), "%s: named by a visible result, absent" % f
    page = open(os.path.join(work, "index.html")).read()
    links = re.findall(r"(?:src|href)='([^']+)'", page)
    assert links, "no image on the page"
    for f in links:
        if f.startswith("#"):  # an anchor of the page itself
            assert ("id='%s'" % f[1:]) in page, "the page links a missing anchor: " + f
            continue
        assert os.path.isfile(os.path.join(work, f)), "the page links a missing file: " + f


def test_ddl_is_ipol_shaped():
    g = DDL["general"]
    assert g["requirements"] == "docker" and 60 <= g["timeout"] <= 600
    b = DDL["build"]
    assert set(b) == {"url", "rev", "dockerfile"}
    assert os.path.isfile(os.path.join(ROOT, b["dockerfile"]))
    assert "PLACEHOLDER" in b["url"]   # documented in README.txt until the repository is public
    for i in DDL["inputs"]:
        assert i["type"] in ("image", "data") and i["ext"]
        if i["type"] == "image":
            assert eval(i["max_pixels"]) == 6000 * 4000 and i["dtype"] == "3x8i"
    ids = [p["id"] for p in DDL["params"]]
    for i in ids:
        assert "$" + i in DDL["run"], i
    methods = next(p for p in DDL["params"] if p["id"] == "method")["values"].values()
    assert set(methods) == {"all", "hartley", "loop_zhang", "gluckman", "quasi_euclidean",
                            "polar", "calibrated"}
    for r in DDL["results"]:
        assert r["type"] in ("gallery", "html_file", "text_file", "file_download", "message")
    assert any(r["type"] == "message" for r in DDL["results"])


def test_replay_default_pair_every_method():
    for method in ("all", "hartley", "loop_zhang", "gluckman", "quasi_euclidean", "polar"):
        work, code, info, params, err = replay(BOOKS, {"method": method})
        check_success(work, code, info, params, err)
        for m in ("hartley", "loop_zhang", "gluckman", "quasi_euclidean", "polar"):
            want = "1" if method in ("all", m) else "0"
            assert info[m + "_ok"] == want, (method, m, info)
        assert info["calibrated_ok"] == "0"
        shutil.rmtree(work)


def test_replay_docker_runner():
    work, code, info, params, err = replay(BOOKS, {"method": "loop_zhang", "frame": "valid"},
                                           docker=True)
    check_success(work, code, info, params, err)
    assert info["loop_zhang_ok"] == "1"
    s = json.load(open(os.path.join(work, "summary.json")))
    assert s["methods"]["loop_zhang"]["status"] == "ok"
    shutil.rmtree(work)


def test_replay_calibrated_with_camera_files():
    ins = [os.path.join(CHESS, n) for n in ("left01.png", "right01.png", "P1.txt", "P2.txt")]
    for method in ("calibrated", "all"):
        work, code, info, params, err = replay(ins, {"method": method})
        check_success(work, code, info, params, err)
        assert info["calibrated_ok"] == "1", info
        shutil.rmtree(work)
    # the calibrated method chosen without the cameras: a message, exit 0
    work, code, info, params, err = replay(ins[:2], {"method": "calibrated"})
    assert code == 0, err
    msg = open(os.path.join(work, "demo_failure.txt")).read()
    assert "camera matrices" in msg, msg
    shutil.rmtree(work)


def test_replay_failing_pair():
    work, code, info, params, err = replay([BOOKS[0], os.path.join(CHESS, "left01.png")])
    assert code == 0, err
    msg = open(os.path.join(work, "demo_failure.txt")).read().strip()
    assert len(msg) > 40 and "\n" not in msg, msg
    shutil.rmtree(work)


def test_replay_epipole_inside():
    pair = [shared("polarect", "corridor0.jpg"), shared("polarect", "corridor1.jpg")]
    work = tmpdir()
    ins = []
    for k, src in enumerate(pair):   # IPOL converts uploads to the DDL's PNG
        dst = os.path.join(work, "in%d.png" % k)
        run("to_png", src, dst, check=0)
        ins.append(dst)
    w, code, info, params, err = replay(ins)
    assert code == 0, err
    assert not os.path.exists(os.path.join(w, "demo_failure.txt"))
    for m in ("hartley", "loop_zhang", "gluckman", "quasi_euclidean"):
        assert info[m + "_ok"] == "0", info
    assert info["polar_ok"] == "1", info
    assert "epipole inside image" in info["message"], info["message"]
    assert "polar rectification is shown" in info["message"], info["message"]
    for f in named_files(info, params):
        assert os.path.isfile(os.path.join(w, f)), f
    shutil.rmtree(w)
    shutil.rmtree(work)


def test_js_eval():
    info = {"a_ok": "1", "n": "0", "message": ""}
    assert js_eval("info.a_ok == 1", info, {}) and not js_eval("info.n > 0", info, {})
    assert not js_eval("info.message && info.message.length > 0", info, {})
    assert js_eval("info.message && info.message.length > 0", {"message": "x"}, {})


def test_archive_holds_what_the_page_refers_to():
    """IPOL's archive view shows the archived files only: every file the
    results page refers to (images and links) is archived, and the camera
    files are kept as hidden files for Reconstruct."""
    arch = DDL["archive"]
    names = set(arch["files"]) | set(arch.get("hidden_files", {}))
    assert {"input_2.txt", "input_3.txt"} <= set(arch.get("hidden_files", {}))
    for ins in ([BOOKS[0], BOOKS[1]],):
        work, code, info, params, err = replay(ins, {"method": "all"})
        check_success(work, code, info, params, err)
        page = open(os.path.join(work, "index.html")).read()
        for f in re.findall(r"(?:src|href)='([^'#][^']*)'", page):
            assert f in names, "the archived page would miss " + f


def test_parameters_cannot_split_or_escape():
    """A parameter holding spaces and options stays one argument (the run
    line quotes each), and run_demo --ipol refuses a value outside the DDL
    as a demo failure (exit 0, demo_failure.txt), writing nothing outside the
    work folder - in both runners."""
    for docker in (False, True):
        for over in ({"method": "all --out ../evil_out"}, {"ratio": "0.8 --bin /tmp"},
                     {"ratio": "0.99"}, {"frame": "valid --ratio 0.5"}):
            work, code, info, params, err = replay(BOOKS, over, docker=docker)
            assert code == 0, (over, err)
            fail = os.path.join(work, "demo_failure.txt")
            assert os.path.exists(fail), (over, os.listdir(work))
            assert "not valid" in open(fail).read(), open(fail).read()
            assert not os.path.exists(os.path.join(os.path.dirname(work), "evil_out"))
            assert not os.path.exists(os.path.join(work, "index.html")), over


def test_messages_name_the_inputs_as_the_user_knows_them():
    """IPOL names the uploads input_k: a bad camera file is said to be the
    camera file P0 / P1, an image the left / right image."""
    d = tmpdir()
    bad = os.path.join(d, "P0.txt")
    with open(bad, "w") as f:
        f.write("1 2 3\n")
    work, code, info, params, err = replay(BOOKS + [bad, os.path.join(CHESS, "P2.txt")],
                                           {"method": "calibrated"})
    assert code == 0, err
    msg = info["message"]
    assert "camera file P0 (input_2.txt)" in msg, msg


def test_replay_24_mpx_within_budget():
    """A 24 Mpx upload through the replayed run: what the run writes (IPOL's
    own input_k.png aside) at most 60 MB, every image a gallery shows at most
    2 Mpx, the full-size pair of the recommended method downloadable.  The
    pair: carcassonne (../shared) upsampled, else the books."""
    from testlib import SHARED
    carc = [os.path.join(SHARED, "ipol-orsa", "carcassonne%d.jpg" % k) for k in (1, 2)]
    srcs = carc if all(os.path.exists(p) for p in carc) else [
        os.path.join(DEMO_DATA, "books", n) for n in ("left.png", "right.png")]
    d = tmpdir()
    big = []
    for k, src in enumerate(srcs):
        png = os.path.join(d, "s%d.png" % k)
        kk = kv(run("to_png", src, png, check=0).stdout)
        w, h = int(kk["width"]), int(kk["height"])
        s = (24e6 / (w * h)) ** 0.5
        W, H = int(w * s), int(h * s)
        up = os.path.join(d, "up.txt")
        with open(up, "w") as f:
            f.write("%.17g 0 %.17g\n0 %.17g %.17g\n0 0 1\n" % (W / w, 0.5 * W / w - 0.5, H / h,
                                                            0.5 * H / h - 0.5))
        big.append(os.path.join(d, "b%d.png" % k))
        run("warp_epipolar", "--size", W, H, "--no-antialias", png, up, big[-1], check=0)
    work, code, info, params, err = replay(big + [None, None])
    check_success(work, code, info, params, err)
    written = 0
    for root, _, files in os.walk(work):
        for n in files:
            p = os.path.join(root, n)
            if os.path.relpath(p, work) not in ("input_0.png", "input_1.png", "stdout.txt"):
                written += os.path.getsize(p)
    print("24 Mpx (%s): %.1f MB written" % (os.path.basename(srcs[0]), written / 1e6))
    assert written <= 60e6, written
    shown = [e["img"] for r in DDL["results"] if r["type"] == "gallery" and
             ("visible" not in r or js_eval(r["visible"], info, params))
             for e in r["contents"].values()]
    assert len(shown) >= 20, shown
    for f in shown:
        w, h = epirect.png_size(os.path.join(work, f))
        assert w * h <= 2.1e6, (f, w, h)
    rec = info["recommended"]
    assert rec != "none" and info[rec + "_full"] == "1", info
    assert os.path.getsize(os.path.join(work, rec, "rectified_0.png")) > 1e6
    shutil.rmtree(work)
    shutil.rmtree(d)
