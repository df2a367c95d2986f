# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Outputs declared like inputs: every key=value line each program prints
(over runs that reach its optional outputs) is declared beside its options
- in --help-options ("# keys:") and in --help ("stdout keys:")."""
import os
import re

from testlib import DEMO_DATA, ROOT, kv, run, tmpdir

L = os.path.join(DEMO_DATA, "books", "left.png")
R = os.path.join(DEMO_DATA, "books", "right.png")
CB = os.path.join(DEMO_DATA, "chessboard")


def declared(prog):
    p = run(prog, "--help-options", check=0)
    line = [l for l in p.stdout.splitlines() if l.startswith("# keys:")]
    assert line, "%s declares no keys" % prog
    keys = set(line[0][len("# keys:"):].split())
    h = run(prog, "--help", check=0).stdout
    for k in keys:
        assert re.search(r"\b%s=" % re.escape(k), h), "%s --help omits %s=" % (prog, k)
    return keys


SIZE = object()  # placeholder: the rectifier's output size


def test_every_printed_key_is_declared():
    d = tmpdir()
    f = lambda n: os.path.join(d, n)  # noqa: E731
    with open(f("pts.txt"), "w") as fh:
        fh.write("1 2\n3 4\n")
    runs = [
        ("sift_match", L, R, f("m.txt")),
        ("sift_match", "--subpixel", "none", L, R, f("m0.txt")),
        ("orsa_fundamental", "--distortion", "shared", "--lens", f("Ls.txt"), L, R, f("m.txt"),
         f("F.txt"), f("i.txt")),
        ("orsa_fundamental", L, R, f("m.txt"), f("F.txt"), f("i.txt")),
        ("rectify_hartley", L, R, f("F.txt"), f("i.txt"), f("H0.txt"), f("H1.txt")),
        ("rectify_gluckman", L, R, f("F.txt"), f("i.txt"), f("G0.txt"), f("G1.txt")),
        ("rectify_quasi_euclidean", L, R, f("F.txt"), f("i.txt"), f("Q0.txt"), f("Q1.txt")),
        ("rectify_loop_zhang", L, R, f("F.txt"), f("i.txt"), f("H0.txt"), f("H1.txt")),
        ("rectify_metrics", L, R, f("H0.txt"), f("H1.txt"), f("i.txt")),
        ("warp_epipolar", "--timing", "--plain", f("p0.png"), "--size", SIZE, L, f("H0.txt"),
         f("w0.png")),
        ("warp_epipolar", "--size", SIZE, R, f("H1.txt"), f("w1.png")),
        ("compose_pair", f("w0.png"), f("w1.png"), f("c.png")),
        ("rectify_polar", "--disparity", f("pd.png"), "--disparity-flow", f("pf.png"),
         "--composite", f("pc.png"), L, R, f("F.txt"), f("i.txt"), f("o0.png"), f("o1.png")),
        ("rectify_calibrated", "--matches", os.path.join(CB, "corners01.txt"),
         os.path.join(CB, "left01.png"), os.path.join(CB, "right01.png"),
         os.path.join(CB, "P1.txt"), os.path.join(CB, "P2.txt"), f("C0.txt"), f("C1.txt")),
        ("disparity", "--flow", f("fl.png"), "--size0", 612, 459, "--size1", 612, 459,
         f("w0.png"), f("w1.png"), f("H0.txt"), f("H1.txt"), f("i.txt"), f("d.png")),
        ("rectify_points", f("H0.txt"), f("pts.txt"), f("q.txt")),
        ("fit_fundamental", f("i.txt"), f("F3.txt")),
        ("to_png", L, f("t.png")),
        ("rectify_pair", "--method", "all", "--distortion", "shared", L, R, f("r.txt"),
         f("r0.png"), f("r1.png")),
    ]
    seen, size = {}, None
    for args in runs:
        # SIZE: the output size of the last rectifier (Loop-Zhang's framing)
        args = sum(([a] if a is not SIZE else size.split() for a in args), [])
        p = run(*args, check=0)
        k = kv(p.stdout)
        if args[0].startswith("rectify_") and "output_size" in k:
            size = k["output_size"]
        seen.setdefault(args[0], set()).update(k)
    progs = set(n for n in os.listdir(os.path.join(ROOT, "bin")))
    assert progs <= set(seen), "programs not exercised: %s" % sorted(progs - set(seen))
    for prog, keys in seen.items():
        missing = keys - declared(prog)
        assert not missing, "%s prints undeclared keys: %s" % (prog, sorted(missing))
