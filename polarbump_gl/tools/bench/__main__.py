"""python -m polarbump_gl.tools.bench: see cli.py."""

from polarbump_gl.tools.bench.cli import main

raise SystemExit(main())
