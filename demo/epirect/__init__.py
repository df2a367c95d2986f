# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect - the Python wrapper of the project's executables (standard library only).

    epirect.tools    Tools: one method per executable, ToolError; spawn, the one
                     way a program is run (its output, CPU time and peak memory);
                     shared_data, the test data folder ($ER_SHARED_DATA)
    epirect.formats  the formats: key=value output, matrices, matches, PNG size;
                     a PNG reader and writer and apply_h for the tests and scripts
    epirect.page     the demo's results page (from page.html)

    import epirect
    t = epirect.Tools()                      # binaries of bin/, or Tools("path/bin")
    k = t.sift_match("a.png", "b.png", "m.txt", ratio=0.8)
    F = epirect.read_matrix("F.txt")
"""
from .formats import (apply_h, floats, parse_kv, png_chunk, png_size, read_matches,  # noqa: F401
                      read_matrix, read_png, read_rectification, write_png)
from .tools import (METHODS, ROOT, Completed, Tools, ToolError, default_bin_dir,  # noqa: F401
                    shared_data, spawn, start)
from .capi import LibraryError, rectify  # noqa: F401,E402  (numpy needed when called)
