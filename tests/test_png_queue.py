"""PngQueue (formats/output/png_queue.py): PNGs written on a background thread keep their order and
their pixels, a failed write reaches the caller as its one-line error, and at most `depth`
writes wait."""

import threading

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.errors import InputError
from polarbump_gl.formats.output import png_queue
from polarbump_gl.formats.output.png_queue import PngQueue
from tests.cli_run import run_cli


def _pixels(k: int) -> np.ndarray:
    return np.full((4, 5, 3), k, np.uint8)


def test_every_png_is_written_with_its_pixels(tmp_path):
    with PngQueue() as q:
        for k in range(6):
            q.put(tmp_path / f"f{k}.png", _pixels(10 * k))
    for k in range(6):
        assert np.array_equal(np.asarray(Image.open(tmp_path / f"f{k}.png")), _pixels(10 * k))


def test_writes_run_on_another_thread_in_order(tmp_path, monkeypatch):
    seen = []

    def record(path, pixels):
        seen.append((path.name, threading.current_thread().name))

    monkeypatch.setattr(png_queue, "save_png", record)
    with PngQueue() as q:
        for k in range(5):
            q.put(tmp_path / f"f{k}.png", _pixels(k))
    assert [n for n, _ in seen] == [f"f{k}.png" for k in range(5)]
    assert all(t.startswith("png") for _, t in seen)


def test_a_failed_write_is_raised_in_the_caller(tmp_path):
    (tmp_path / "a_folder.png").mkdir()
    with pytest.raises(InputError, match="is a folder; give a file name"):
        with PngQueue() as q:
            q.put(tmp_path / "a_folder.png", _pixels(1))
    assert not list(tmp_path.glob(".pb-*"))  # no temporary file left


def test_at_most_depth_writes_wait(tmp_path, monkeypatch):
    gate, waiting = threading.Event(), []

    def slow(path, pixels):
        gate.wait(5)

    monkeypatch.setattr(png_queue, "save_png", slow)
    q = PngQueue(depth=2)
    q.put(tmp_path / "a.png", _pixels(0))
    q.put(tmp_path / "b.png", _pixels(0))
    waiting.append(len(q._pending))
    t = threading.Thread(target=q.put, args=(tmp_path / "c.png", _pixels(0)))
    t.start()
    t.join(0.3)
    assert t.is_alive() and waiting == [2]  # the third put waits for the first write
    gate.set()
    t.join(5)
    q.finish()


@pytest.mark.gl
def test_a_write_failing_in_the_background_is_one_line_and_exit_2(capsys, tmp_path, monkeypatch):
    def full_disk(path, pixels):
        raise InputError(path, "cannot write (No space left on device)")

    monkeypatch.setattr(png_queue, "save_png", full_disk)
    code, _, err = run_cli(capsys, "--size", "32x24", "-o", tmp_path / "x.png")
    lines = [ln for ln in err.strip().splitlines() if ": warning: " not in ln]
    assert code == 2 and len(lines) == 1 and "Traceback" not in err
    assert lines[0].endswith("x_tbn.png: cannot write (No space left on device)"), lines
