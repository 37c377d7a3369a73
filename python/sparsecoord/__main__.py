"""``python -m sparsecoord``: the ``sparsecoord`` command line itself (sparsecoord.cli), for an
environment whose scripts directory is not on PATH. The C++ package's directories are
``python -m sparsecoord config --cmake-dir | --include-dir | --lib-dir | --layouts-dir`` (docs/cpp.md)."""

from __future__ import annotations

import sys

from sparsecoord.cli import main

if __name__ == "__main__":
    sys.exit(main())
