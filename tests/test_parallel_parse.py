"""The OBJ reader's numbers parsed in a worker process (formats/obj/parallel_numbers.py): the same bits
as the serial parse, and every check still made on the blocks the worker parsed."""

import multiprocessing
import os

import numpy as np
import pytest

from polarbump_gl.formats.obj import parallel_numbers, reader
from polarbump_gl.lab.scaling.cases import grid
from polarbump_gl.parallel_rows import for_bands

needs_two = pytest.mark.skipif(
    parallel_numbers.workers() < 2 or "fork" not in multiprocessing.get_all_start_methods(),
    reason="the worker process runs only with two cores and fork",
)


def _pid_and_numbers(text: bytes, dtype) -> np.ndarray:
    return np.r_[os.getpid(), np.fromstring(text, dtype=dtype, sep=" ")]


@needs_two
def test_later_blocks_are_parsed_in_another_process(monkeypatch):
    monkeypatch.setattr(parallel_numbers, "PARALLEL_BYTES", 0)
    monkeypatch.setattr(parallel_numbers, "REQUIRE_IDLE_CORE", False)  # whatever else runs here
    texts = [f"{i} {i + 1}\n".encode() for i in range(6)]
    got = parallel_numbers.parse_blocks(_pid_and_numbers, texts, np.int64)
    pids = [int(g[0]) for g in got]
    assert pids[0] == os.getpid() and pids[-1] != os.getpid()  # the first half here, the rest there
    assert [g[1:].tolist() for g in got] == [[i, i + 1] for i in range(6)]  # in order


def _obj(n: int, normals: bool, tail: str = "") -> bytes:
    pos, nrm, uv, idx = grid(n)
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in pos] + [f"vt {u:.6f} {v:.6f}" for u, v in uv]
    if normals:
        lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in nrm]
        lines += ["f " + " ".join(f"{a}/{a}/{a}" for a in f) for f in (idx + 1).tolist()]
    else:
        lines += ["f " + " ".join(f"{a}/{a}" for a in f) for f in (idx + 1).tolist()]
    return ("\n".join(lines) + "\n" + tail).encode()


def _parse(data: bytes, monkeypatch, parallel: bool):
    with monkeypatch.context() as m:
        m.setattr(reader, "_LINES", 16)  # many blocks, so the worker gets some of every kind
        m.setattr(parallel_numbers, "PARALLEL_BYTES", 0 if parallel else 1 << 62)
        m.setattr(parallel_numbers, "REQUIRE_IDLE_CORE", False)
        return reader.parse_obj(data)


@needs_two
@pytest.mark.parametrize("normals", [True, False])
def test_worker_parse_is_the_serial_parse_bit_for_bit(monkeypatch, normals):
    data = _obj(12, normals)
    serial, worker = _parse(data, monkeypatch, False), _parse(data, monkeypatch, True)
    a, b = serial.parts[0], worker.parts[0]
    for key in ("positions", "uvs", "normals", "indices"):
        assert np.array_equal(getattr(a, key), getattr(b, key)), key
    assert len(a.indices) == 2 * 11 * 11


@needs_two
@pytest.mark.parametrize(
    "tail",
    [
        "f 1/1/1 2/2/2 99999/1/1\n",  # an index past the end, in the last block: trimesh words it
        "f 1/1/1 2/2/2\n",  # a ragged face line
        "f -1/-1/-1 -2/-2/-2 -3/-3/-3\n",  # relative indices, left to trimesh
        "v 0 0 nan\n",  # a word where a number stands
    ],
)
def test_worker_blocks_are_checked_as_serial_ones_are(monkeypatch, tail):
    data = _obj(12, True, tail)
    assert _parse(data, monkeypatch, False) is None
    assert _parse(data, monkeypatch, True) is None


def test_no_worker_while_every_core_is_busy(monkeypatch):
    monkeypatch.setattr(parallel_numbers, "PARALLEL_BYTES", 0)
    monkeypatch.setattr(parallel_numbers.os, "getloadavg", lambda: (float(parallel_numbers.workers()), 0.0, 0.0))
    got = parallel_numbers.parse_blocks(_pid_and_numbers, [b"1 2\n", b"3 4\n"], np.int64)
    assert [int(g[0]) for g in got] == [os.getpid()] * 2  # both here


def test_bands_cover_every_row_once_and_raise_a_bands_error():
    seen = np.zeros(103, int)

    def work(a, b):
        seen[a:b] += 1

    for_bands(work, 103, 10)
    assert seen.tolist() == [1] * 103

    def fail(a, b):
        if a == 50:
            raise ValueError("band 50")

    with pytest.raises(ValueError, match="band 50"):
        for_bands(fail, 103, 10)
