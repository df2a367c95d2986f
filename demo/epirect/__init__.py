# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect - the Python wrapper of the project's executables (standard library only).

    epirect.tools    Tools: one method per executable, ToolError
    epirect.formats  the text formats: key=value output, matrices, matches, PNG size
    epirect.page     the demo's results page (from page.html)

    import epirect
    t = epirect.Tools()                      # binaries of bin/, or Tools("path/bin")
    k = t.sift_match("a.png", "b.png", "m.txt", ratio=0.8)
    F = epirect.read_matrix("F.txt")
"""
from .formats import floats, parse_kv, png_size, read_matches, read_matrix  # noqa: F401
from .tools import METHODS, ROOT, Tools, ToolError, default_bin_dir  # noqa: F401
