"""Every option is honoured or refused: each subcommand's parser is run, and every option it lists
must be read by the run (tests/options_probe.py notes what the run reads from its Namespace), or
refused with a one-line reason where it does not apply. An option listed in --help that the run
never looks at is silently ignored: `compare --filter nearest` reported "GL filter bilinear"."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from polarbump_gl.builtin.primitives import ASSETS_DIR
from polarbump_gl.cli.main import SUBCOMMANDS
from tests.cli_run import run_cli
from tests.options_probe import option_dests, parser_for, probe

pytestmark = pytest.mark.gl

ROOT = Path(__file__).resolve().parent.parent


def probes(tmp: Path) -> dict[str, list[list[str]]]:
    """The cheapest run of each command (and of each of its code paths) that still walks them."""
    (tmp / "list.json").write_text('[{"scene": "plane", "size": "16x12"}]')
    scaling_data = sorted(str(p) for p in (ROOT / "docs/scaling_data").glob("*.json"))
    return {
        "render": [
            ["render", "--size", "16x12", "-o", f"{tmp}/o/", "--save-float", f"{tmp}/f/"],
            ["render", "--size", "16x12", "--method", "tbn", "--turntable", "2", "-o", f"{tmp}/t/"],
        ],
        "compare": [["compare", "--size", "16x12", "-o", str(tmp / "c")]],
        "bench": [
            ["bench", "--quick", "--size", "16x12", "--frames", "1", "--scenes", "default", "--method", "tbn"]
            + ["--no-ops", "--no-opcost", "--no-peer", "--out", str(tmp / "b")]
        ],
        "batch": [["batch", str(tmp / "list.json"), "--out", str(tmp / "batch")]],
        "heightmap": [["heightmap", str(ASSETS_DIR / "bumps_height.png"), str(tmp / "n.png")]],
        "validate": [["validate", "--size", "64x17", "--method", "tbn", "--images", str(tmp / "v")]],
        "hard-cases": [["hard-cases", "--case", "3", "--json", str(tmp / "h.json")]],
        "scaling": [["scaling", "report", *scaling_data, "-o", str(tmp / "s.md")]],
        "isa": [
            ["isa", "--family", "navi21", "--method", "tbn", "--stage", "frag", "--json", str(tmp / "i.json")],
            ["isa", "--family", "navi21", "--dump-isa", "tbn", "--stage", "frag"],
        ],
    }


# batch-bench's only run takes over half a minute (two engines, Ray included), jobs' minutes: their options are held
# by reading the source instead; the preview needs a window: run under Xvfb below.
SOURCE_ONLY = {
    "batch-bench": "polarbump_gl/cli/batch/throughput.py",
    "jobs": "polarbump_gl/cli/jobs.py",  # whole processes, pyrender's among them: minutes
}
IN_A_WINDOW = {"preview"}


def test_every_subcommand_is_probed(tmp_path):
    assert set(probes(tmp_path)) | set(SOURCE_ONLY) | IN_A_WINDOW == {"render", *SUBCOMMANDS}


@pytest.mark.parametrize(
    "command", ["render", "compare", "bench", "batch", "heightmap", "validate", "hard-cases", "scaling", "isa"]
)
def test_every_option_reaches_the_run(command, tmp_path, capsys):
    for argv in probes(tmp_path)[command]:
        code, unread = probe(argv)
        capsys.readouterr()
        assert code == 0 and unread == [], (argv, unread)


@pytest.mark.parametrize("command", list(SOURCE_ONLY))
def test_a_source_only_command_reads_every_option_it_lists(command):
    source = (ROOT / SOURCE_ONLY[command]).read_text()
    parser, _ = parser_for(command)
    for dest, name in option_dests(parser).items():
        assert re.search(rf"\b\w+\.{dest}\b", source), name  # args.frames, a.frames


@pytest.mark.window
def test_preview_reads_every_option_and_starts_on_its_method(tmp_path):
    if shutil.which("xvfb-run") is None:
        pytest.skip("no xvfb-run: the preview needs an X display")
    res = subprocess.run(
        ["xvfb-run", "-a", sys.executable, "-m", "tests.options_probe", "preview"]
        + ["--size", "32x24", "--frames", "1", "--method", "polar", "--screenshot", str(tmp_path / "s.png")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout.splitlines()[-1]) == []
    assert re.search(r"^preview: 1 frames, last: polar \[2/\d+\]", res.stdout, re.M), res.stdout


def test_preview_lists_no_option_it_cannot_honour():
    parser, _ = parser_for("preview")
    names = set(option_dests(parser).values())
    assert "--backend" not in names and "--egl-device" not in names  # the window brings its own context
    assert "--method" in names


def test_compare_filter_reaches_the_gl_side_and_is_reported(capsys, tmp_path):
    out = {}
    for f in ("bilinear", "nearest"):
        code, stdout, _ = run_cli(capsys, "compare", "--size", "48x36", "--filter", f, "-o", tmp_path / f)
        assert code == 0
        out[f] = json.loads((tmp_path / f / "compare.json").read_text())
        against = "" if f == "bilinear" else " against the bilinear reference"
        assert stdout.startswith(f"scene default, 48x36, GL filter {f}{against}; errors over ")
    assert out["nearest"]["filter"] == "nearest" and out["nearest"]["reference_filter"] == "bilinear"
    tbn = {f: out[f]["methods"]["tbn"]["implementation"]["all"]["max_levels"] for f in out}
    # bilinear is what the reference emulates (within the 2-level tolerance); nearest is not, and
    # the figure shows it (measured 90 levels at 64x64)
    assert tbn["bilinear"] < 2 < 10 < tbn["nearest"]


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (["bench", "--budget-s", "5"], "render.py bench: error: --budget-s: applies only with --gpu-report (the timer-query run)"),
        (["--backend", "osmesa", "--egl-device", "0", "--size", "8x8"], "render.py: error: --egl-device: applies only to EGL (--backend egl or auto), not to OSMesa"),
        (["hard-cases", "--case", "3", "--doc", str(ROOT / "docs/hard_cases.md")], "render.py hard-cases: error: --doc: rewrites the whole table: run every case (leave out --case)"),
    ],
)  # fmt: skip
def test_an_option_that_does_not_apply_is_refused_in_one_line(capsys, argv, line):
    code, _, err = run_cli(capsys, *argv)
    assert code == 2 and err.strip() == line
