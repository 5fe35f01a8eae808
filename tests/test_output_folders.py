"""Every subcommand's output folder follows the one rule of -o (formats/files.py output_folder):
a file standing where the folder should be, or where a folder above it should be, is one line
naming it, exit 2, before any work, and the file is left as it was (issue 20, kind 1)."""

import json

import pytest

from polarbump_gl.cli.main import main as cli_main
from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import output_folder

pytestmark = pytest.mark.gl  # compare and validate would render if the check came too late

# every subcommand with an output folder, and the option naming it
FOLDER_OPTIONS = {
    "bench": ["bench", "--quick", "--no-peer", "--out"],
    "bench --from-json": ["bench", "--from-json", "{result}", "--out"],
    "compare": ["compare", "--size", "32x24", "-o"],
    "batch": ["batch", "{list}", "--out"],
    "preview": ["preview", "--frames", "1", "--shots"],
    "validate": ["validate", "--images"],
    "render": ["--scene", "plane", "--size", "32x24", "-o"],  # -o as a folder: a name ending in /
}


def _argv(kind, tmp_path, folder):
    (tmp_path / "list.json").write_text(json.dumps([{"scene": "plane", "size": "32x24"}]))
    (tmp_path / "r.json").write_text("{}")  # never read: the folder is refused first
    fill = {"{list}": str(tmp_path / "list.json"), "{result}": str(tmp_path / "r.json")}
    return [fill.get(a, a) for a in FOLDER_OPTIONS[kind]] + [folder]


@pytest.mark.parametrize("kind", sorted(FOLDER_OPTIONS))
@pytest.mark.parametrize("where", ["at", "above"])
def test_a_file_where_the_output_folder_should_be(kind, where, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    afile = tmp_path / "afile"
    afile.write_bytes(b"mine")
    folder = str(afile) + ("/" if kind == "render" else "") if where == "at" else str(afile / "sub") + "/"
    assert cli_main(_argv(kind, tmp_path, folder)) == 2
    err = capsys.readouterr().err.strip()
    prog = "render.py" + ("" if kind == "render" else f" {kind.split()[0]}")
    if where == "at" and kind != "render":
        assert err == f"{prog}: error: {afile}: is a file, not a folder; give a folder for the outputs"
    else:  # -o DIR/ names files inside it: the file in the way is named
        assert err.startswith(f"{prog}: error: {afile}/") and err.endswith(
            f"cannot write: {afile} is a file, not a folder"
        )
    assert "\n" not in err
    assert afile.read_bytes() == b"mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "list.json", "r.json"]  # nothing written


def test_output_folder_creates_what_is_missing_and_checks_without_creating(tmp_path):
    assert not output_folder(tmp_path / "a" / "b", create=False).exists()
    assert output_folder(tmp_path / "a" / "b").is_dir()
    assert output_folder(tmp_path / "a").is_dir()  # an existing folder is fine
    with pytest.raises(InputError, match="a file name in this path is 300 bytes long; the limit is 255"):
        output_folder(tmp_path / ("n" * 300))
