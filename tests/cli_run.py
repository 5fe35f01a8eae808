"""The command line run in this process, as the tests call it: exit code, stdout and stderr."""

from __future__ import annotations

from polarbump_gl.cli.main import main as cli_main


def run_cli(capsys, *argv) -> tuple[int | None, str, str]:
    try:
        code = cli_main([str(a) for a in argv])
    except SystemExit as exit_:  # argparse's usage errors and --help exit directly
        code = exit_.code
    out, err = capsys.readouterr()
    return code, out, err
