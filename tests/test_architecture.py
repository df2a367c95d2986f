# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The architecture (src/README.txt, ARCHITECTURE): the algorithm library
never prints, never exits and needs no C++ (nm); each layer includes only
the layers below it; a plain C program links the library alone
(test_lib_plain, built with cc and -lm); numbers are named once and public
calls take at most 6 parameters; the Python layers (tests and scripts use
demo/epirect, never each other); the top level and README.txt; the test
runner's skip of a missing module."""
import glob
import os
import re
import shutil
import sys

from testlib import BUILD, ROOT, Skip
import epirect  # noqa: E402  (testlib puts demo/ on the path)

ORDER = {"lib": {"lib"}, "io": {"lib", "io"}, "glue": {"lib", "io", "glue"},
         "cli": {"lib", "io", "glue", "cli"}}
PRINTING = {"printf", "puts", "putchar", "fprintf", "fputs", "fputc", "vprintf", "vfprintf",
            "perror", "exit", "_exit", "abort", "stdout", "stderr", "fwrite"}


def undefined(archive):
    p = epirect.spawn(["nm", "-u", archive])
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
    p = epirect.spawn(["readelf", "-d", exe])
    needed = [l for l in p.stdout.splitlines() if "(NEEDED)" in l]
    assert needed, p.stdout + p.stderr
    for lib in ("ceres", "glog", "opencv", "png", "stdc++"):
        assert not [l for l in needed if lib in l], (lib, needed)
    p = epirect.spawn([exe])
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
    p = epirect.spawn(["git", "-C", ROOT, "ls-files"])
    if p.returncode != 0:
        raise Skip("not a git checkout")
    top = {f.split("/")[0] for f in p.stdout.split()}
    allowed = {"Makefile", "src", "demo", "scripts", "tests", "ipol_description.json",
               "README.txt", ".ci", ".ipol", "LICENSE", ".gitignore", ".dockerignore",
               "pyproject.toml"}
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


# Numbers written in more than one source file that are not one quantity:
# each a coincidence of values (what it is in each place), reviewed once.
# Any other number written in two files must be named once and used by name.
_COINCIDENT = {
    "0.01": "the --band minimum, the scale ratio of er_warp, ORSA's epsilon, a QE bound",
    "0.8": "the ratio test's default, the ZNCC bound, Gauss-Legendre nodes' digits",
    "10000": "option ranges, ORSA's samples",
    "11": "bit shifts of the RNG, percentages and digits in comments",
    "12.0": "the variance of a uniform variable (Loop-Zhang's moments, the area term)",
    "128": "SIFT's descriptor length against text buffer sizes",
    "14": "OpenCV's 14 coefficients against a column of the usage text",
    "15": "tolerances 1e-15 and polynomial coefficients",
    "160": "the Sport pair's shift against a colour and a framing sample count",
    "180": "degrees in a half turn",
    "1e-10": "relative singular-value thresholds of two different solvers",
    "27": "the cubic's discriminant against an RNG shift",
    "31": "equation numbers, SGBM's largest block, an RNG shift",
    "4.0": "the area-ratio limit, a line length, the Cauchy scale's factor",
    "4096": "read chunks against path buffers",
    "500": "iteration caps of different solvers, the escapes' half reserve",
    "512": "message buffers",
    "54": "the cubic's constant, an offset into a Jacobian, PNG chunk sizes",
    "60": "sweeps of Jacobi SVD and other iteration caps, seconds of a stale file",
    "80": "the usage text's width, a search's iterations, milliseconds in a comment",
    "81": "a 9 x 9 matrix of entries",
    "8192": "buffer sizes",
}


def test_no_unnamed_shared_numbers():
    """No number is written in two source files without a name (a #define
    is a name): the ones that are (outside 0-10 and a few round values) are
    coincidences of
    different quantities, listed above with what they are; a new one fails
    here until it is named once (er_constants.h, or the header of its
    concept) or listed, and a listed one that is no longer shared fails
    too."""
    sources = {p: open(p).read() for p in glob.glob(os.path.join(ROOT, "src", "*", "*.[ch]")) +
               glob.glob(os.path.join(ROOT, "src", "*", "*.cpp"))}
    strip = lambda s: re.sub(r'"(?:\\.|[^"\\])*"', '""',  # noqa: E731
                             re.sub(r"/\*.*?\*/|//[^\n]*", "", s, flags=re.S))
    round_values = {"0.5", "1.0", "2.0", "0.0", "3.0", "0.25", "0.1", "255", "256", "10", "12", "16",
                    "20", "24", "30", "32", "64", "100", "1000", "1e6", "1e9", "1e-3", "1e-6",
                    "1e-9", "1e-12", "1e-300"}
    where = {}
    for p, s in sources.items():
        body = re.sub(r"^\s*#\s*define[^\n]*", "", strip(s), flags=re.M)  # names
        for m in re.finditer(r"(?<![\w.])(\d+\.\d*(?:e[-+]?\d+)?|\d+e[-+]?\d+|\d{2,})(?![\w.])",
                             body):
            v = m.group(1)
            if v not in round_values:
                where.setdefault(v, set()).add(os.path.basename(p))
    shared = {v: sorted(f) for v, f in where.items() if len(f) > 1}
    unnamed = {v: f for v, f in shared.items() if v not in _COINCIDENT}
    assert not unnamed, unnamed
    stale = sorted(v for v in _COINCIDENT if v not in shared)  # the list stays current
    assert not stale, stale


def test_runner_skips_a_missing_module():
    """A test file that needs a module this Python lacks (numpy on a bare
    python3) makes its tests skip with the module's name; the runner does
    not crash, and the suite still passes."""
    from testlib import tmpdir
    d = tmpdir()
    os.makedirs(os.path.join(d, "tests"))
    for f in ("run_tests.py", "testlib.py"):
        shutil.copy(os.path.join(ROOT, "tests", f), os.path.join(d, "tests", f))
    os.symlink(os.path.join(ROOT, "demo"), os.path.join(d, "demo"))
    with open(os.path.join(d, "tests", "test_fake.py"), "w") as fh:
        fh.write("import no_such_module_of_er\n\n\ndef test_x():\n    pass\n")
    with open(os.path.join(d, "tests", "test_fine.py"), "w") as fh:
        fh.write("def test_y():\n    assert 1 + 1 == 2\n")
    env = dict(os.environ, ER_BUILD=os.path.join(d, "build"))
    p = epirect.spawn([sys.executable, os.path.join(d, "tests", "run_tests.py")], env=env,
                      timeout=120)
    shutil.rmtree(d)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "SKIP test_fake.*" in p.stdout and "no_such_module_of_er" in p.stdout, p.stdout
    assert "PASS test_fine.test_y" in p.stdout and "1 passed, 0 failed" in p.stdout, p.stdout
