"""python -m polarbump_gl.tools.hard_cases: see cli.py."""

from polarbump_gl.tools.hard_cases.cli import main

raise SystemExit(main())
