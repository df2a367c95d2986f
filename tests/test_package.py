# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""pip install . (pyproject.toml, PEP 517, the in-tree backend
scripts/epirect_build.py): in a fresh virtualenv, the package imports from
another folder, finds the executables it carries (epirect/bin/), and its
wrapper rectifies the books pair with the same H0 as the repository's
bin/rectify_loop_zhang, and so does its in-memory call (epirect.rectify,
the library pip put inside it)."""
import os
import shutil
import sys

from testlib import DEMO_DATA, ROOT, Skip, run, tmpdir
import epirect  # noqa: E402  (testlib puts demo/ on the path)

CODE = r'''
import os, sys
import epirect
assert "site-packages" in epirect.__file__, epirect.__file__
t = epirect.Tools()
assert t.bin_dir.startswith(os.path.dirname(epirect.__file__)), t.bin_dir
l, r, F, inl, out = sys.argv[1:6]
t.rectify("loop_zhang", l, r, F, inl, out + "/H0.txt", out + "/H1.txt")
# the library in memory, the package's own liber.so
assert epirect.capi.library_path().startswith(os.path.dirname(epirect.__file__))
import numpy as np
m = np.loadtxt(inl)
res = epirect.rectify(m[:, :2], m[:, 2:], (612, 459), (612, 459), F=np.loadtxt(F))
np.savetxt(out + "/H0_mem.txt", res["H0"], fmt="%.17g")
print(t.bin_dir)
'''


def test_pip_install_then_import_from_anywhere():
    import importlib.util
    for mod, pkg in (("venv", "python3-venv"), ("setuptools", "python3-setuptools"),
                     ("wheel", "python3-wheel"), ("numpy", "python3-numpy")):
        if importlib.util.find_spec(mod) is None:
            raise Skip("needs %s for %s (scripts/install_deps.sh --test)" % (mod, sys.executable))
    d = tmpdir()
    venv = os.path.join(d, "venv")
    env = {k: v for k, v in os.environ.items() if k not in ("ER_BIN", "ER_BUILD")}
    p = epirect.spawn([sys.executable, "-m", "venv", "--system-site-packages", venv], env=env)
    if p.returncode != 0:
        raise Skip("no venv module (python3-venv): %s" % p.stderr.strip()[-200:])
    pip = os.path.join(venv, "bin", "pip")
    if not os.path.exists(pip):
        raise Skip("the virtualenv has no pip (python3-pip)")
    p = epirect.spawn([pip, "install", "--no-build-isolation", "--no-deps", "--no-index", "-q",
                       ROOT], env=env, cwd=d, timeout=900)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    L, R = (os.path.join(DEMO_DATA, "books", n) for n in ("left.png", "right.png"))
    f = lambda n: os.path.join(d, n)  # noqa: E731
    run("sift_match", L, R, f("m.txt"), check=0)
    run("orsa_fundamental", L, R, f("m.txt"), f("F.txt"), f("i.txt"), check=0)
    os.mkdir(f("pkg"))
    with open(f("code.py"), "w") as fh:
        fh.write(CODE)
    p = epirect.spawn([os.path.join(venv, "bin", "python"), f("code.py"), L, R, f("F.txt"),
                       f("i.txt"), f("pkg")], env=env, cwd=f("pkg"))
    assert p.returncode == 0, p.stderr
    run("rectify_loop_zhang", L, R, f("F.txt"), f("i.txt"), f("H0.txt"), f("H1.txt"), check=0)
    assert open(f("H0.txt")).read() == open(f("pkg/H0.txt")).read()
    import numpy as np
    assert np.array_equal(np.loadtxt(f("pkg/H0_mem.txt")), np.loadtxt(f("H0.txt")))
    shutil.rmtree(d)
