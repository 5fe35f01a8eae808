"""The memory budget (budget.py): each stage that allocates in proportion to a map or a mesh
estimates its peak first and refuses in one line over the budget; the estimates are upper bounds
of the peaks measured here with tracemalloc (NumPy reports its allocations to it)."""

import struct
import tracemalloc
import zlib

import numpy as np
import pytest

from polarbump_gl import budget
from polarbump_gl.errors import InputError
from polarbump_gl.formats.maps.decode import image_bytes_to_array
from polarbump_gl.formats.maps.height import height_from_texels, height_to_normal
from polarbump_gl.formats.maps.png16 import write_png16
from polarbump_gl.geometry.tangents import compute_tangents
from polarbump_gl.lab.scaling.cases import grid
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.tangent_split import tangent_bytes
from tests.cli_run import run_cli
from tests.test_inputs import one_line, textured_obj

W, H = 16000, 3000  # issue 20's map: 48 M texels, within the 8192x8192 pixel limit


def ramp_png16(path, w=W, h=H) -> bytes:
    """A 16-bit grey-as-RGB PNG whose height rises left to right, every row the same: a few
    hundred kB on disk that inflate to w*h*6 bytes (288 MB at 16000x3000). Streamed into zlib
    row by row, so the test never holds the inflated image."""
    ramp = np.rint(np.arange(w) * 65535 / (w - 1)).astype(">u2")
    first = b"\x00" + np.repeat(ramp, 3).tobytes()  # filter None, R = G = B
    same = b"\x02" + bytes(len(first) - 1)  # filter Up: the row above again
    z = zlib.compressobj(9)
    idat = z.compress(first) + b"".join(z.compress(same) for _ in range(h - 1)) + z.flush()

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    data = (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, 2, 0, 0, 0))
        + chunk(b"IDAT", idat)
        + chunk(b"IEND", b"")
    )
    path.write_bytes(data)
    return data


def _bump_obj(tmp_path):
    ramp_png16(tmp_path / "h.png")
    return textured_obj(tmp_path, "newmtl mat\nmap_Bump h.png\n")


@pytest.mark.gl
def test_a_16bit_16000x3000_map_bump_over_the_budget_is_one_line(tmp_path, capsys, monkeypatch):
    """Issue 20, kind 5: it ended in MemoryError from height_to_normal's float64 temporaries. With
    a budget below its decode it is refused from the PNG header, before anything is inflated."""
    obj = _bump_obj(tmp_path)
    assert (tmp_path / "h.png").stat().st_size < 1_000_000  # small on disk, 288 MB inflated
    monkeypatch.setenv(budget.ENV, "256M")
    code, _, err = run_cli(capsys, "--mesh", obj, "--method", "tbn", "--size", "64x48", "-o", tmp_path / "o.png")
    line = one_line(code, err)
    assert line == (
        f"render.py: error: {tmp_path / 'h.png'}: decoding a 16000x3000 16-bit 3-channel image needs about "
        "1.9 GiB, over the memory budget of 256.0 MiB (POLARBUMP_MEMORY_BUDGET=256M); "
        "set POLARBUMP_MEMORY_BUDGET (e.g. 8G) to change it"
    )
    assert not (tmp_path / "o_tbn.png").exists()


@pytest.mark.slow  # ~2 GB and ~20 s: run with -m slow
@pytest.mark.gl
def test_a_16bit_16000x3000_map_bump_within_the_budget_renders(tmp_path, capsys, monkeypatch):
    from polarbump_gl.formats.loader import scene_from_file

    obj = _bump_obj(tmp_path)
    monkeypatch.setenv(budget.ENV, "4G")
    n = scene_from_file(obj).material.normal_map
    assert n.dtype == np.float32 and n.shape == (H, W, 3)
    # a ramp of 16-bit steps: dh/dx = 1/(W-1) per texel, times the default strength 10; 16-bit
    # rounding of the heights moves each difference by at most 1/65535, so x by 10 * 7.7e-6
    expect = np.array([-10 / (W - 1), 0.0, 1.0]) / np.hypot(10 / (W - 1), 1.0)
    assert np.abs(n[H // 2, 1 : W - 1] - expect).max() <= 10 / 65535 + 2**-24
    del n
    code, out, err = run_cli(capsys, "--mesh", obj, "--method", "tbn", "--size", "64x48", "-o", tmp_path / "o.png")
    assert code == 0, err


def _peak(fn, *args):
    tracemalloc.start()
    try:
        out = fn(*args)
        return out, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_the_estimates_bound_the_measured_peaks(tmp_path, monkeypatch):
    """Each stage's estimate against its peak, measured at 1200x900 (a few MB to tens of MB)."""
    w, h = 1200, 900
    seen = {}
    real_check = budget.check
    monkeypatch.setattr(budget, "check", lambda stage, est, src: seen.__setitem__(stage.split(" a ")[0], est))
    rng = np.random.default_rng(3)
    p16 = tmp_path / "r.png"
    write_png16(p16, rng.integers(0, 65535, (h, w, 3), dtype=np.uint16))
    texels, peak = _peak(image_bytes_to_array, p16.read_bytes(), "r.png")
    assert peak <= seen["decoding"], (peak, seen)
    heights, peak = _peak(height_from_texels, texels, "r.png")
    assert peak <= seen["the heights of"]
    _, peak = _peak(height_to_normal, heights, 10.0)
    assert peak <= seen["height-to-normal of"]
    for side in (60, 400):
        pos, nrm, uv, idx = grid(side)
        _, peak = _peak(compute_tangents, Mesh(pos, nrm, uv, idx))
        assert peak <= tangent_bytes(len(pos), len(idx))
    monkeypatch.setattr(budget, "check", real_check)


def test_the_budget_setting(monkeypatch):
    monkeypatch.delenv(budget.ENV, raising=False)
    assert budget.budget_bytes() == int(budget.DEFAULT_FRACTION * budget.machine_bytes())
    for text, value in (("512M", 512 << 20), ("4G", 4 << 30), ("1.5GiB", 3 << 29), ("1000", 1000)):
        monkeypatch.setenv(budget.ENV, text)
        assert budget.budget_bytes() == value
    monkeypatch.setenv(budget.ENV, "0.25")
    assert budget.budget_bytes() == int(0.25 * budget.machine_bytes())
    monkeypatch.setenv(budget.ENV, "lots")
    with pytest.raises(InputError, match=r"^POLARBUMP_MEMORY_BUDGET: expected bytes \(e.g. 512M, 4G\)"):
        budget.budget_bytes()
    monkeypatch.setenv(budget.ENV, "1K")
    with pytest.raises(InputError, match=r"^height map: height-to-normal of a 64x64 map needs about 452.0 KiB"):
        height_to_normal(np.zeros((64, 64)))


def test_reading_an_input_allocates_its_size_not_the_limit(tmp_path):
    """docs/scaling.md showed a 2,148 MB traced peak loading a 10k-triangle GLB: read_input asked
    read() for the 2 GiB limit plus one byte, and CPython allocates what read() is asked for.
    Now the request is the file's own size plus one; the peak is the file once more, not 2 GiB."""
    from polarbump_gl.formats.files import read_input

    path = tmp_path / "small.bin"
    path.write_bytes(b"x" * 100_000)
    tracemalloc.start()
    try:
        data = read_input(path)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert data == b"x" * 100_000
    assert peak < 1_000_000, peak  # the 100 kB file and its bytes object, with room for Python's own


def test_an_input_over_the_limit_is_still_refused(tmp_path):
    from polarbump_gl.formats.files import read_input

    path = tmp_path / "big.bin"
    path.write_bytes(b"x" * 1000)
    with pytest.raises(InputError, match="is more than 999 bytes"):
        read_input(path, limit=999)
