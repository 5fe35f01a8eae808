"""The whole-job page (lab/jobs/run.py, lab/jobs/report.py) from made-up figures: the paired ratios,
the goals met or not, and the tables the page shows."""

import pytest

from polarbump_gl.cli.main import main
from polarbump_gl.lab.jobs import report as jobs_report
from polarbump_gl.lab.jobs import run as jobs


def _result():
    j = {
        "floor-800": [0.3, 0.4, 0.5],
        "default": [0.5, 1.0, 0.9],  # per-round ratios 1.67, 2.5, 1.8: median 1.8
        "tbn-800": [0.5, 0.6, 0.7],
        "pyrender-800": [2.0, 2.0, 2.0],  # ratios 0.25, 0.3, 0.35
        "gltf-4096": [1.4, 1.6, 1.5],
    }
    js = {n: {"cmd": ["python", "x.py"], "seconds": s, "median": sorted(s)[1]} for n, s in j.items()}
    return {
        "machine": {"cpus": 2, "cpu": "test CPU", "load": [1.0, 1.0, 1.0]},
        "python": "3.x",
        "rounds": 3,
        "jobs": js,
        "goals": jobs.goals(js),
        "stages": {"tbn-800": {"wall": {"parse": 0.2, "PNG": 0.1}, "cpu": {"parse": 0.1, "PNG": 0.05}}},
        "png_levels": [{"level": k, "bytes": 1000 - k, "seconds": 0.01 * (k + 1)} for k in range(10)],
        "mipmaps": {"256": {"gl_first_s": 0.2, "gl_again_s": 0.01, "cpu_s": 0.002, "max_level_difference": 6e-8}},
    }


def test_goals_pair_rounds_and_say_whether_they_are_met():
    g = {row["job"]: row for row in _result()["goals"]}
    assert g["default"]["ratio"] == pytest.approx(1.8) and g["default"]["met"] is True  # <= 2.0x the floor
    assert g["tbn-800"]["ratio"] == pytest.approx(0.3) and g["tbn-800"]["met"] is False  # > 0.25x pyrender
    assert g["gltf-4096"]["median_s"] == 1.5 and g["gltf-4096"]["met"] is True  # <= 1.5 s
    assert "obj-1M" not in g and "tbn-1080" not in g  # jobs not run: no row


def test_page_from_json(tmp_path):
    path = tmp_path / "r.json"
    jobs.write_json(_result(), path)
    assert main(["jobs", "--from-json", str(path), "--doc", str(tmp_path / "jobs.md")]) == 0
    text = (tmp_path / "jobs.md").read_text()
    assert "| default `render.py` <= 2.0x the floor | 0.90 | floor-800 | 0.40 | 1.80 | yes |" in text
    assert (
        "| `--method tbn --size 800x600` <= 0.25x pyrender's job | 0.60 | pyrender-800 | 2.00 | 0.30 | **no** |" in text
    )
    assert "| parse | 0.200 | 0.100 |" in text and "| **sum** | 0.300 | 0.150 |" in text
    assert "| 2 | 998 | 1.004 | 30.0 | 0.43 |" in text  # bytes and time against level 6 (994 bytes, 70 ms)
    assert "| 256^2 | 200.0 | 10.0 | 2.0 | 6e-08 |" in text
    assert "2 CPUs (test CPU)" in jobs_report.machine_line(_result())


def test_a_jobs_json_missing_a_key_the_page_reads_is_one_line(tmp_path, capsys):
    result = _result()
    del result["stages"]["tbn-800"]["cpu"]
    path = tmp_path / "r.json"
    jobs.write_json(result, path)
    assert main(["jobs", "--from-json", str(path), "--doc", str(tmp_path / "jobs.md")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"render.py jobs: error: {path}: stages.tbn-800") and err.count("\n") == 1
    assert not (tmp_path / "jobs.md").exists()
