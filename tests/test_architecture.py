# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The layers of src/ (src/README.txt, ARCHITECTURE): the algorithm library never
prints, never exits and needs no C++ (nm); each layer includes only the
layers below it; a plain C program links the library alone (test_lib_plain,
built with cc and -lm)."""
import glob
import os
import re
import shutil
import subprocess

from testlib import BUILD, ROOT, Skip

ORDER = {"lib": {"lib"}, "io": {"lib", "io"}, "glue": {"lib", "io", "glue"},
         "cli": {"lib", "io", "glue", "cli"}}
PRINTING = {"printf", "puts", "putchar", "fprintf", "fputs", "fputc", "vprintf", "vfprintf",
            "perror", "exit", "_exit", "abort", "stdout", "stderr", "fwrite"}


def undefined(archive):
    p = subprocess.run(["nm", "-u", archive], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return {l.split()[-1] for l in p.stdout.splitlines() if l.strip() and ":" not in l}


def test_library_never_prints_nor_needs_cpp():
    if not shutil.which("nm"):
        raise Skip("no nm")
    lib = undefined(os.path.join(BUILD, "liber.a"))
    assert not lib & PRINTING, sorted(lib & PRINTING)
    assert not [s for s in lib if s.startswith(("_Z", "__cxa", "__gxx"))], sorted(lib)
    io = undefined(os.path.join(BUILD, "liberio.a"))
    assert not io & {"printf", "puts", "exit", "abort", "stdout"}, sorted(io)
    assert not [s for s in io if s.startswith(("_Z", "__cxa"))], sorted(io)
    # the C++ glue defines no symbol the library calls
    assert "er_qe_solve" not in lib and "er_fund_refine_sampson" not in lib


def test_layers_include_downwards():
    headers = {}
    for layer in ORDER:
        for h in glob.glob(os.path.join(ROOT, "src", layer, "*.h")):
            headers[os.path.basename(h)] = layer
    for layer, allowed in ORDER.items():
        for f in glob.glob(os.path.join(ROOT, "src", layer, "*.[ch]")) + \
                glob.glob(os.path.join(ROOT, "src", layer, "*.cpp")):
            for inc in re.findall(r'#include "([^"]+)"', open(f).read()):
                assert inc in headers, (f, inc)
                assert headers[inc] in allowed, "%s (%s) includes %s (%s)" % (
                    os.path.relpath(f, ROOT), layer, inc, headers[inc])


def test_plain_c_program_links_the_library():
    exe = os.path.join(BUILD, "test_lib_plain")
    assert os.path.exists(exe), "make builds it with cc and -lm only"
    # the libraries the program itself names (a sanitizer build adds its
    # runtimes, whose own dependencies ldd would list too)
    p = subprocess.run(["readelf", "-d", exe], capture_output=True, text=True)
    needed = [l for l in p.stdout.splitlines() if "(NEEDED)" in l]
    assert needed, p.stdout + p.stderr
    for lib in ("ceres", "glog", "opencv", "png", "stdc++"):
        assert not [l for l in needed if lib in l], (lib, needed)
    p = subprocess.run([exe], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout


def test_constants_named_once():
    """A shared number is written once, where it is named and derived: pi
    (er_constants.h), the anti-aliasing's thresholds (er_warp.h), the
    finite-epipole test (er_fundamental.c); the others use the name.  And no
    public call of the library takes more than 6 parameters (a parameter
    struct, as VLFeat's, when more are needed)."""
    sources = {p: open(p).read() for p in glob.glob(os.path.join(ROOT, "src", "*", "*.[ch]")) +
               glob.glob(os.path.join(ROOT, "src", "*", "*.cpp"))}
    strip = lambda s: re.sub(r"/\*.*?\*/|//[^\n]*", "", s, flags=re.S)  # noqa: E731
    rules = [(r"3\.14159", "er_constants.h"), (r"\b1\.068\b", "er_warp.h"),
             (r"\b1\.06\b", "er_warp.h"), (r"1e-12 \* hypot", "er_fundamental.c")]
    for pattern, home in rules:
        where = sorted(os.path.basename(p) for p, s in sources.items()
                       if re.search(pattern, strip(s)))
        assert where == [home], (pattern, where)
    for p, s in sources.items():
        if not (p.endswith(".h") and os.sep + "lib" + os.sep in p):
            continue
        for m in re.finditer(r"\n[A-Za-z_][\w \*]*?\b(er_\w+)\s*\(([^;{)]*)\)\s*;", strip(s)):
            args = [a for a in m.group(2).split(",") if a.strip() not in ("", "void")]
            assert len(args) <= 6, (os.path.basename(p), m.group(1), len(args))


def test_python_layers():
    """demo/epirect is the one Python library: tests and scripts import it;
    no test imports a script (nor puts scripts/ on its path), no script
    imports a test (nor puts tests/ on its path), and the package imports
    neither."""
    def sources(folder):
        return {p: open(p).read() for p in glob.glob(os.path.join(ROOT, folder, "**", "*.py"),
                                                    recursive=True)}
    scripts = {os.path.splitext(os.path.basename(p))[0]
               for p in glob.glob(os.path.join(ROOT, "scripts", "*.py"))}
    tests = {os.path.splitext(os.path.basename(p))[0]
             for p in glob.glob(os.path.join(ROOT, "tests", "*.py"))}
    imported = lambda s: set(re.findall(r"^\s*(?:from|import)\s+(\w+)", s, re.M))  # noqa: E731
    for folder, banned, path in (("tests", scripts, "scripts"), ("scripts", tests, "tests"),
                                 ("demo", scripts | tests, "")):
        assert sources(folder), folder
        for p, s in sources(folder).items():
            bad = imported(s) & banned
            assert not bad, (os.path.relpath(p, ROOT), sorted(bad))
            if path:
                assert not re.search(r"sys\.path\.\w+\([^)]*[\"']%s[\"']" % path, s), \
                    (os.path.relpath(p, ROOT), "puts %s/ on its path" % path)


def test_top_level_and_readme():
    """The repository's top level holds what the project is made of and
    nothing else (no stray outputs committed); README.txt stays an overview
    a reader finishes (at most 300 lines) whose table names every
    executable, and each reference README it points to exists."""
    p = subprocess.run(["git", "-C", ROOT, "ls-files"], capture_output=True, text=True)
    if p.returncode != 0:
        raise Skip("not a git checkout")
    top = {f.split("/")[0] for f in p.stdout.split()}
    allowed = {"Makefile", "src", "demo", "scripts", "tests", "ipol_description.json",
               "README.txt", ".ci", ".ipol", "LICENSE", ".gitignore", ".dockerignore"}
    assert top <= allowed, sorted(top - allowed)
    text = open(os.path.join(ROOT, "README.txt")).read()
    assert text.count("\n") <= 300, text.count("\n")
    mains = [os.path.splitext(os.path.basename(f))[0]
             for f in glob.glob(os.path.join(ROOT, "src", "cli", "*.c"))
             if "int main(" in open(f).read()]
    assert len(mains) >= 15, mains
    for name in mains:
        assert re.search(r"^    %s\s" % name, text, re.M), name
    for ref in re.findall(r"\b((?:src|demo|scripts)/README\.txt)", text):
        assert os.path.exists(os.path.join(ROOT, ref)), ref
