"""python -m polarbump_gl: the render.py command line."""

from polarbump_gl.cli.main import main

raise SystemExit(main())
