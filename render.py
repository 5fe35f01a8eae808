#!/usr/bin/env python3
"""Render normal-mapped meshes headlessly; see `python render.py --help`."""

import sys

from polarbump_gl.cli.main import main

if __name__ == "__main__":
    sys.exit(main())
