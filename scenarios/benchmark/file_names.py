"""Names of the files a benchmark writes per scenario: a scenario's name made safe to be part of a file name."""

from __future__ import annotations

import re


def file_stem(name: str) -> str:
    """``name`` as a file-name stem: letters, digits and ``_.-`` kept, anything else (``/`` included) as ``_``.

    So a scenario named ``/tmp/x`` or ``../../x`` writes inside the output directory, like any other.
    """
    stem = re.sub(r"[^A-Za-z0-9_.-]", "_", name)
    return "_" if stem in ("", ".", "..") else stem
