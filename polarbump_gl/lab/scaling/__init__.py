"""How each cost grows with the mesh and the map (docs/scaling.md): run.py the commands, cases.py the
inputs and one case in a child process, report.py the page."""
