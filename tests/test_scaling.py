"""The scaling table's tools: the fitted exponent, the generated inputs read back, the report."""

import numpy as np
import pytest

from polarbump_gl.formats.loader import load_mesh_file
from polarbump_gl.lab.scaling.cases import grid, make_meshes, side_for
from polarbump_gl.lab.scaling.report import dominant, exponent, write_report


def test_exponent_is_the_log_log_slope():
    n = np.array([1e4, 1e5, 1e6])
    assert exponent(n, 3e-7 * n) == pytest.approx(1.0, abs=1e-12)  # linear
    assert exponent(n, 2e-9 * n**1.5) == pytest.approx(1.5, abs=1e-12)
    assert exponent(n, [0.2, 0.2, 0.2]) == pytest.approx(0.0, abs=1e-12)  # a fixed cost
    assert exponent(n, [None, 0.0, 1.0]) is None  # one usable point fits nothing


def test_generated_meshes_read_back_as_the_grid(tmp_path):
    n = side_for(200)
    pos, nrm, uv, idx = grid(n)
    files = make_meshes(tmp_path, 200, ["obj+vn", "obj", "glb+n", "glb+nt", "glb"])
    for kind, path in files.items():
        mesh = load_mesh_file(path).mesh
        corners = mesh.indices.reshape(-1)
        assert len(mesh.indices) == len(idx) == 2 * (n - 1) ** 2
        # OBJ keeps 6 decimals, GLB float32: positions back within those roundings
        tol = 5e-7 if kind.startswith("obj") else 1e-7
        assert np.abs(mesh.positions[corners] - pos[idx.reshape(-1)]).max() <= tol
        if kind in ("obj+vn", "glb+n", "glb+nt"):
            assert np.abs(mesh.normals[corners] - nrm[idx.reshape(-1)]).max() <= 1e-6
        assert (mesh.tangents is not None) == (kind == "glb+nt")


def test_report_names_the_dominant_stage_and_the_goals(tmp_path):
    rows = [
        {
            "size": s,
            "kind": "obj+vn",
            "triangles": t,
            "vertices": t // 2,
            "load_s": 1e-6 * t,
            "tangents_s": 2e-6 * t,
            "upload_s": 1e-8 * t,
            "first_frame_s": 0.5,
            "frame_s": 0.3,
            "traced_peak_bytes": 200 * t,
            "mesh_bytes": 72 * t,
            "maxrss_bytes": 10**8,
        }
        for s, t in (("100k", 100_000), ("1M", 1_000_000))
    ]
    assert dominant(rows[1]) == "tangents (2.00 s)"
    data = {
        "meshes": rows,
        "goals": [{"job": "1M-triangle OBJ (vt + vn), tbn at 1920x1080", "new": 3.5, "baseline": 14.0}],
    }
    write_report(data, tmp_path / "s.md")
    text = (tmp_path / "s.md").read_text()
    row = next(line for line in text.splitlines() if line.startswith("| **exponent** |"))
    cells = [c.strip() for c in row.strip("|").split("|")][2:-3]
    assert "-0.00" not in row  # a constant stage's slope is 0 whatever the sign of its last bits
    # the slopes of exact power laws, within the two printed decimals (the fit's last bits vary
    # with BLAS and SIMD rounding, far below 0.005)
    expected = [1.00, None, 1.00, 1.00, 0.00, 0.00, 1.00]
    assert [None if c == "-" else float(c) for c in cells] == [
        None if e is None else pytest.approx(e, abs=0.005) for e in expected
    ]
    assert "3.50 s median (goal <= 3.0 s): **not met**; baseline 14.00 s. Stages at 1M" in text
    assert "tangents 2.00 s, parse/read 1.00 s" in text
    assert "Peak memory <= 3x the mesh's own arrays at 1M and 4M: worst 2.8x" in text
    assert "1.0x: **met**" in text  # the steady frame did not grow


def test_a_constant_stage_prints_zero_without_a_sign():
    from polarbump_gl.lab.scaling.report import _exp

    assert [_exp(b) for b in (-1e-17, -0.004, 0.0, 1e-17, -0.006, None)] == [
        "0.00",
        "0.00",
        "0.00",
        "0.00",
        "-0.01",
        "-",
    ]
