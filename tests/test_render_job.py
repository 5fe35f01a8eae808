"""The render command does only what it keeps: one frame per method unless --time asks for a
steady time, and the printed line says which time it is."""

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.cli.main import main
from polarbump_gl.gl.renderer import Renderer

pytestmark = pytest.mark.gl


@pytest.mark.parametrize("timed", [False, True])
def test_frames_drawn_and_the_time_printed(tmp_path, capsys, monkeypatch, timed):
    calls = []
    real = Renderer.render

    def counting(self, *args, **kwargs):
        calls.append(args[1] if len(args) > 1 else kwargs.get("method"))
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Renderer, "render", counting)
    argv = ["--method", "tbn", "--size", "64x48", "-o", str(tmp_path / "f.png")] + (["--time"] if timed else [])
    assert main(argv) == 0
    assert len(calls) == (2 if timed else 1)  # the warm-up frame only when a steady time is asked for
    line = capsys.readouterr().out.splitlines()[0]
    what = "steady frame (draw + finish)" if timed else "first frame (compile, upload, draw)"
    assert line.startswith("tbn") and what in line and line.endswith(str(tmp_path / "f.png"))
    px = np.asarray(Image.open(tmp_path / "f.png"))
    assert px.shape == (48, 64, 3) and (px != px[0, 0]).any(axis=2).sum() > 100  # a lit mesh, not background


def test_png_is_written_at_the_chosen_level(tmp_path, monkeypatch):
    """save_png passes PNG_LEVEL to Pillow: the level is chosen in formats/output/frame.py (docs/jobs.md)."""
    from polarbump_gl.formats.output import frame

    seen = {}
    real = Image.Image.save

    def spy(self, fp, format=None, **params):
        seen.update(params)
        return real(self, fp, format=format, **params)

    monkeypatch.setattr(Image.Image, "save", spy)
    frame.save_png(tmp_path / "a.png", np.zeros((4, 4, 3), np.uint8))
    assert seen == {"compress_level": frame.PNG_LEVEL} and frame.PNG_LEVEL == 2
