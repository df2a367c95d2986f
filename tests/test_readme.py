# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""README.txt's chain of executables, run exactly as printed (each command
read from README.txt, never re-typed, run by the shell in a folder holding
the pair and a link to bin/): on the books pair, through a lens (the
gt-distorted pair, lens estimated with F) and on a calibrated raw rig
(OpenCV's files).  Each gives a valid rectified pair: the canvas of the
rectification file, at least 99% of it covered by each image (the valid
framing, the default), and corresponding points on the same rows."""
import math
import os
import re
import shutil

from testlib import BIN, DEMO_DATA, ROOT, kv, read_matches, run, shared, tmpdir

import epirect  # noqa: E402


def readme_blocks():
    """The indented command blocks of the paragraph "A user's chain", each
    a list of commands (continuation lines joined)."""
    text = open(os.path.join(ROOT, "README.txt")).read()
    part = text[text.index("A user's chain"):text.index("Each prints its figures")]
    blocks, cur = [], []
    for line in part.splitlines():
        if line.startswith("    "):
            cur.append(line.strip())
        elif cur and line.strip():
            blocks.append(cur)
            cur = []
    if cur:
        blocks.append(cur)
    out = []
    for b in blocks:
        cmds = " \n".join(b).replace("\\ \n", " ").split(" \n")
        out.append([re.sub(r"\s+", " ", c) for c in cmds])
    return out


def run_chain(d, commands):
    """Each command by the shell in d; their standard outputs, in order."""
    os.symlink(BIN, os.path.join(d, "bin"))
    outs = []
    for c in commands:
        p = epirect.spawn(["sh", "-c", c], cwd=d, timeout=600)
        assert p.returncode == 0, (c, p.stderr)
        outs.append(p.stdout)
    return outs


def check_pair(d, commands, outs, truth=None):
    """The rectified pair on the file's canvas, >= 99% valid; with truth
    (matches of the recorded images), their rows equal within 0.5 px RMS."""
    r = epirect.read_rectification(os.path.join(d, "rect.txt"))
    warps = [kv(o) for c, o in zip(commands, outs) if c.startswith("bin/warp_epipolar")]
    assert len(warps) == 2, commands
    for k, w in enumerate(warps):
        assert epirect.png_size(os.path.join(d, "rect%d.png" % k)) == r["images"][k]["canvas"]
        assert float(w["valid_fraction"]) >= 0.99, (k, w, r["method"])
    W, H = r["images"][0]["canvas"]
    assert epirect.png_size(os.path.join(d, "pair.png"))[1] == H
    if truth:
        m = read_matches(truth)[::7]
        q = []
        for k in (0, 1):
            with open(os.path.join(d, "p%d.txt" % k), "w") as f:
                f.writelines("%r %r\n" % (a[2 * k], a[2 * k + 1]) for a in m)
            run("rectify_points", "--side", k, os.path.join(d, "rect.txt"),
                os.path.join(d, "p%d.txt" % k), os.path.join(d, "q%d.txt" % k), check=0)
            q.append([tuple(map(float, l.split())) for l in open(os.path.join(d, "q%d.txt" % k))])
        rms = math.sqrt(sum((a[1] - b[1]) ** 2 for a, b in zip(*q)) / len(m))
        assert rms < 0.5, (rms, r["method"])
    return r


def test_readme_chain_books():
    blocks = readme_blocks()
    assert len(blocks) == 3 and len(blocks[0]) == 6, blocks
    d = tmpdir()
    for n in ("left.png", "right.png"):
        shutil.copy(os.path.join(DEMO_DATA, "books", n), d)
    outs = run_chain(d, blocks[0])
    r = check_pair(d, blocks[0], outs)
    assert r["method"] == "loop_zhang" and r["framing"] == "valid", r
    assert r["images"][0]["lens"] is None and r["images"][1]["lens"] is None
    # the rectifier's own figure: its inliers on equal rows
    assert float(kv(outs[2])["rect_error_rms_px"]) < 1, outs[2]
    shutil.rmtree(d)


def test_readme_one_process_line():
    """The paragraph's rectify_pair command, as printed, writes the chain's
    files byte for byte."""
    text = open(os.path.join(ROOT, "README.txt")).read()
    part = text[text.index("A user's chain"):text.index("Each prints its figures")]
    cmd = re.search(r"`(bin/rectify_pair [^`]*)`", part, re.S).group(1)
    cmd = re.sub(r"\s+", " ", cmd)
    d = tmpdir()
    a, b = os.path.join(d, "chain"), os.path.join(d, "one")
    for x in (a, b):
        os.mkdir(x)
        for n in ("left.png", "right.png"):
            shutil.copy(os.path.join(DEMO_DATA, "books", n), x)
    run_chain(a, readme_blocks()[0])
    run_chain(b, [cmd])
    for n in ("rect.txt", "rect0.png", "rect1.png", "pair.png"):
        assert open(os.path.join(a, n), "rb").read() == open(os.path.join(b, n), "rb").read(), n
    shutil.rmtree(d)


def test_readme_chain_with_a_lens():
    g = shared("gt-distorted", "moto_distorted")
    blocks = readme_blocks()
    chain = blocks[0][:1] + blocks[1] + blocks[0][3:]
    assert len(chain) == 6 and "--distortion" in chain[1], chain
    d = tmpdir()
    shutil.copy(os.path.join(g, "im0.png"), os.path.join(d, "left.png"))
    shutil.copy(os.path.join(g, "im1.png"), os.path.join(d, "right.png"))
    outs = run_chain(d, chain)
    r = check_pair(d, chain, outs, truth=os.path.join(g, "gt_matches.txt"))
    assert r["images"][0]["lens"] and r["images"][0]["lens"][0] == "division", r
    shutil.rmtree(d)


def test_readme_chain_calibrated():
    c = shared("chess-raw")
    blocks = readme_blocks()
    chain = blocks[2] + blocks[0][3:]
    assert len(chain) == 4 and chain[0].startswith("bin/rectify_calibrated"), chain
    d = tmpdir()
    for side in ("left", "right"):
        run("to_png", os.path.join(c, "%s06.jpg" % side), os.path.join(d, side + ".png"), check=0)
    for n in ("intrinsics.yml", "extrinsics.yml"):
        shutil.copy(os.path.join(c, n), d)
    outs = run_chain(d, chain)
    r = check_pair(d, chain, outs, truth=os.path.join(c, "corners06.txt"))
    assert r["method"] == "calibrated" and r["images"][1]["lens"][0] == "opencv", r
    shutil.rmtree(d)
