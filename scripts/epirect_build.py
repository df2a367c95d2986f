# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The PEP 517 build backend of pyproject.toml: setuptools' own, after `make`
has built the executables and the shared library, copied into the package
(demo/epirect/bin/, demo/epirect/lib/liber.so; ignored by git), so that the
wheel carries them."""
import os
import shutil
import sys

from setuptools import build_meta as _setuptools
from setuptools.build_meta import *  # noqa: F401,F403 (the hooks not overridden)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _executables():
    """make (the executables of bin/), then bin/* into demo/epirect/bin/."""
    sys.path.insert(0, os.path.join(ROOT, "demo"))
    from epirect.tools import spawn  # the project's one runner
    p = spawn(["make", "-C", ROOT, "all"])
    if p.returncode != 0:
        raise RuntimeError("make failed:\n" + p.stdout[-2000:] + p.stderr[-2000:])
    src, dst = os.path.join(ROOT, "bin"), os.path.join(ROOT, "demo", "epirect", "bin")
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(src, dst)
    lib = os.path.join(ROOT, "demo", "epirect", "lib")  # the library, for epirect.capi
    os.makedirs(lib, exist_ok=True)
    shutil.copy(os.path.join(ROOT, "build", "liber.so"), lib)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    _executables()
    return _setuptools.build_wheel(wheel_directory, config_settings, metadata_directory)


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    _executables()
    return _setuptools.build_editable(wheel_directory, config_settings, metadata_directory)
