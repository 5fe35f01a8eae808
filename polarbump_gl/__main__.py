"""python -m polarbump_gl: the render.py command line."""

from polarbump_gl.tools.cli import main

raise SystemExit(main())
