#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""Test runner of the project (make test).

Runs the C unit-test programs build/test_* and every function test_* of the
modules tests/test_*.py.  A test passes, fails (assertion or crash) or is
skipped with a message (testlib.Skip, e.g. when ../shared/data is absent).
Ends with the line "N passed, N failed" (and skips), exit status 1 on any
failure.  Usage: run_tests.py [substring ...] to run only matching tests.
"""
import glob
import importlib.util
import os
import shutil
import sys
import tempfile
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import testlib  # noqa: E402


def main():
    """Every test runs with TMPDIR (and Python's tempfile) pointed at one
    folder of the suite's own, removed at the end; the system temp folder
    must hold nothing new afterwards."""
    system_tmp = tempfile.gettempdir()
    before = set(os.listdir(system_tmp))
    root = tempfile.mkdtemp(prefix="er_suite_")
    os.environ["TMPDIR"] = root
    tempfile.tempdir = root
    try:
        status = run_all(sys.argv[1:])
    finally:
        shutil.rmtree(root, ignore_errors=True)
    # what the suite's own programs would leave if they ignored TMPDIR, by the
    # prefixes they use (other processes of the machine may create files there
    # meanwhile - Python's own "tmp..." names among them: not counted)
    own = ("er_", "test_", ".org.chromium", "demo")
    # (er_suite_*, er_fuzz_*: the root of another run of this suite, the
    # file of a running fuzzer - each removes its own)
    left = sorted(n for n in set(os.listdir(system_tmp)) - before
                  if n.startswith(own) and not n.startswith(("er_suite_", "er_fuzz_")))
    if left:
        print("FAIL the suite left files in %s: %s" % (system_tmp, " ".join(left[:10])))
        status = 1
    return status


def run_all(only):
    tests = []
    for exe in sorted(glob.glob(os.path.join(testlib.BUILD, "test_*"))):
        if os.path.isfile(exe) and os.access(exe, os.X_OK) and not exe.endswith((".o", ".c")):
            tests.append(("C " + os.path.basename(exe), exe))
    for path in sorted(glob.glob(os.path.join(HERE, "test_*.py"))):
        name = os.path.splitext(os.path.basename(path))[0]
        spec = importlib.util.spec_from_file_location(name, path)
        mod = importlib.util.module_from_spec(spec)
        try:
            spec.loader.exec_module(mod)
        except ImportError as e:  # a module this Python lacks: the file's tests skip
            def missing(e=e):
                raise testlib.Skip("needs the Python module %s (%s)" % (e.name, e))
            tests.append(("%s.*" % name, missing))
            continue
        for fname in sorted(dir(mod)):
            if fname.startswith("test_") and callable(getattr(mod, fname)):
                tests.append(("%s.%s" % (name, fname), getattr(mod, fname)))
    passed = failed = skipped = 0
    t_all = time.time()
    for name, t in tests:
        if only and not any(o in name for o in only):
            continue
        t0 = time.time()
        try:
            if isinstance(t, str):
                p = testlib.epirect.spawn([t], timeout=600)
                if p.returncode != 0:
                    raise AssertionError(p.stdout + p.stderr)
                detail = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else ""
            else:
                t()
                detail = ""
            passed += 1
            print("PASS %-55s %6.2fs %s" % (name, time.time() - t0, detail))
        except testlib.Skip as e:
            skipped += 1
            print("SKIP %-55s %s" % (name, e))
        except Exception:  # noqa: BLE001 - report any failure, go on
            failed += 1
            print("FAIL %-55s %6.2fs" % (name, time.time() - t0))
            print("     " + traceback.format_exc().strip().replace("\n", "\n     "))
        sys.stdout.flush()
    print("(%d skipped, %.1f s)" % (skipped, time.time() - t_all))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
