"""render.py batch --engine ray on a real local Ray cluster (2 CPUs, started once for the module):
the same files as the local engine, a failing item reported, a worker killed mid-batch, the
driver killed with SIGKILL and the batch finished by --resume; and the one-line error without Ray."""

import json
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.cli.batch import engine_ray
from tests.cli_run import run_cli

pytestmark = pytest.mark.gl


@pytest.fixture(scope="module")
def cluster():
    ray = pytest.importorskip("ray")  # the dev extra installs it; without it only the error test runs
    ray.init(num_cpus=2, log_to_driver=False, logging_level="WARNING", include_dashboard=False)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()


def ray_module():
    import ray

    return ray


def write_list(path, items, size="48x36"):
    path.write_text(json.dumps({"defaults": {"size": size, "method": "tbn"}, "items": items}))
    return path


def files(folder):
    """name -> bytes of every file in `folder`, temporaries (dot files) included."""
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_without_ray_one_line_naming_the_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` raises ImportError
    lst = write_list(tmp_path / "l.json", [{"scene": "plane"}])
    code, out, err = run_cli(capsys, "batch", lst, "--out", tmp_path / "o", "--engine", "ray")
    assert code == 2 and out == ""
    assert err == f"render.py batch: error: --engine: {engine_ray.MISSING}\n"
    assert "polarbump_gl[cluster]" in err and not (tmp_path / "o").exists()


def test_engine_options_checked_in_one_line(tmp_path, capsys):
    lst = write_list(tmp_path / "l.json", [{"scene": "plane"}])
    cases = [
        (["--address", "127.0.0.1:6379"], "render.py batch: error: --address/--workers: only for --engine ray"),
        (["--engine", "ray", "--jobs", "2"], "render.py batch: error: --jobs: is for the local engine"),
        (["--engine", "ray", "--workers", "0"], "render.py batch: error: --workers: expected at least 1, got 0"),
        (["--engine", "ray", "--address", "nonsense"], "render.py batch: error: --address: expected HOST:PORT"),
        # a port nobody listens on: refused at once (Ray itself would retry for minutes)
        (
            ["--engine", "ray", "--address", "127.0.0.1:1"],
            "render.py batch: error: --address: cannot reach Ray at 127.0.0.1:1",
        ),
    ]
    pytest.importorskip("ray")
    for extra, start in cases:
        code, out, err = run_cli(capsys, "batch", lst, "--out", tmp_path / "o", *extra)
        assert code == 2 and out == "" and err.startswith(start) and err.count("\n") == 1, (extra, err)
    assert not (tmp_path / "o").exists()


def test_cluster_bound_from_the_measured_costs():
    from polarbump_gl.cli.batch.throughput import cluster_estimate

    costs = {"encode_s": 0.5, "write_s": 0.001, "ray_s": 0.003, "png_bytes": 250_000}
    est = cluster_estimate({"costs": {"big": costs}}, gpus=16, render_s=0.0, link_bytes_s=1.25e9)
    assert est["actors"] == pytest.approx(32.0)  # 16 actors / 0.5 s each
    assert est["driver"] == pytest.approx(250.0)  # 1 / (1 ms write + 3 ms Ray)
    assert est["link"] == pytest.approx(5000.0)  # 1.25 GB/s / 250 kB
    assert est["fps"] == pytest.approx(32.0)
    assert cluster_estimate({"costs": {"big": costs}}, 200, 0.0, 1.25e9)["fps"] == pytest.approx(250.0)


def test_same_files_as_local_and_a_corrupt_mesh_reported(cluster, tmp_path, capsys):
    (tmp_path / "corrupt.glb").write_bytes(b"glTF\x02\x00\x00\x00\x40\x00\x00\x00garbage")
    items = [
        {"scene": "torus", "turntable": 4},
        {"mesh": "corrupt.glb"},
        {"scene": "plane", "method": "tbn,polar", "save-float": "plane.npy"},
    ]
    lst = write_list(tmp_path / "l.json", items)
    local = run_cli(capsys, "batch", lst, "--out", tmp_path / "local")
    code, out, err = run_cli(capsys, "batch", lst, "--out", tmp_path / "ray", "--engine", "ray", "--workers", 2)
    assert local[0] == code == 1  # one item failed
    assert "6 frames written, 0 skipped" in out and "on Ray" in out  # 4 + 2 PNGs, each with its .npy for plane
    # both workers start at once; with 7 small frames the first ready may take them all before
    # the second answers, and the summary then says the second was still starting
    assert re.search(r"Ray: (2 workers \(|1 worker \(.*\); 1 more still starting when the batch ended)", err), err
    assert "0 worker deaths, 0 frames retried" in err
    assert "7/7 frames" in err  # the driver's progress: 4 + 1 (the corrupt mesh's, failed) + 2
    failed = [ln for ln in err.splitlines() if "failed:" in ln]
    assert failed == [ln for ln in local[2].splitlines() if "failed:" in ln]  # the same report, word for word
    assert len(failed) == 1 and "item 2 (corrupt.glb)" in failed[0] and "truncated GLB" in failed[0]
    # the same names and the same bytes: PNGs encoded on the worker, .npy frames too
    want = files(tmp_path / "local")
    assert sorted(want) == sorted(
        [f"torus_tbn_00{i}.png" for i in range(4)]
        + ["plane_tbn.png", "plane_polar.png", "plane_tbn.npy", "plane_polar.npy"]
    )
    assert files(tmp_path / "ray") == want


def test_a_worker_killed_mid_batch(cluster, tmp_path, capsys, monkeypatch):
    lst = write_list(tmp_path / "l.json", [{"scene": "torus", "turntable": 12}])
    assert run_cli(capsys, "batch", lst, "--out", tmp_path / "local")[0] == 0
    killed = []

    def kill_once(engine):
        if not killed and sum(1 for _ in (tmp_path / "ray").glob("*.png")) >= 2:
            pid = next(iter(engine.stats.pids.values()))  # the first worker ready, whichever it is
            killed.append(pid)
            os.kill(pid, signal.SIGKILL)  # it has a frame rendering and one queued

    monkeypatch.setattr(engine_ray.RayEngine, "after_result", kill_once)
    code, out, err = run_cli(capsys, "batch", lst, "--out", tmp_path / "ray", "--engine", "ray", "--workers", 2)
    assert killed and code == 0
    assert "12 frames written, 0 skipped" in out  # each frame written once: nothing lost, nothing twice
    line = next(ln for ln in err.splitlines() if ln.startswith("Ray:"))
    assert "1 worker deaths" in line
    retried = int(line.split(", ")[-1].split()[0])
    assert 1 <= retried <= engine_ray.DEPTH  # the frames the dead worker held, and no others
    assert files(tmp_path / "ray") == files(tmp_path / "local")  # no partial or temporary file either


def test_a_worker_that_keeps_dying_ends_the_batch(cluster, tmp_path, capsys, monkeypatch):
    """Restarts are bounded: a worker killed after every frame is given up, the frames it
    finished are whole, the others are reported, and the batch ends instead of waiting."""
    monkeypatch.setattr(engine_ray, "RESTARTS", 1)
    monkeypatch.setattr(
        engine_ray.RayEngine, "after_result", lambda e: ray_module().kill(e.actors[0], no_restart=False)
    )
    lst = write_list(tmp_path / "l.json", [{"scene": "torus", "turntable": 12}])
    code, out, err = run_cli(capsys, "batch", lst, "--out", tmp_path / "ray", "--engine", "ray", "--workers", 1)
    assert code == 1
    written = int(re.search(r"(\d+) frames written", out).group(1))
    assert 1 <= written < 12  # ray.kill is asynchronous: a queued frame may finish before the kill lands
    deaths = int(re.search(r"(\d+) worker deaths", err).group(1))
    # each of the 2 lives ends in a kill; a kill that lands while the worker is off the rota (being
    # probed after a restart) loses no frame and so is not counted as a death with a frame
    assert 1 <= deaths <= 2, err
    assert "failed: item 1 (torus): no Ray worker is running (each died 2 times)" in err
    names = sorted(p.name for p in (tmp_path / "ray").iterdir())
    assert len(names) == written and all(n.startswith("torus_tbn_0") for n in names)  # no temporary file
    for n in names:
        with Image.open(tmp_path / "ray" / n) as im:
            im.load()
            assert im.size == (48, 36)


def test_driver_killed_then_resume(cluster, tmp_path, capsys):
    frames, size = 40, (160, 120)
    lst = write_list(tmp_path / "l.json", [{"scene": "torus", "turntable": frames}], size="160x120")
    out = tmp_path / "ray"
    cmd = [sys.executable, "-m", "polarbump_gl", "batch", str(lst), "--out", str(out)]
    driver = subprocess.Popen(
        [*cmd, "--engine", "ray", "--address", cluster, "--workers", "2"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 120
    while len(list(out.glob("torus_*.png"))) < 4 and driver.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    before = sorted(out.glob("torus_*.png"))
    assert 4 <= len(before) < frames, "the driver finished before it could be killed: give it more frames"
    # what a power cut after the rename can leave (no fsync): a cut PNG under its final name,
    # and a frame of another size from an earlier run
    before[0].write_bytes(before[0].read_bytes()[:200])
    Image.new("RGB", (16, 12)).save(before[1])
    code, stdout, err = run_cli(capsys, "batch", lst, "--out", out, "--engine", "ray", "--workers", 2, "--resume")
    assert code == 0
    written, skipped = (int(n) for n in re.search(r"(\d+) frames written, (\d+) skipped", stdout).groups())
    assert written + skipped == frames and skipped <= len(before) - 2  # the two broken frames rendered again
    assert run_cli(capsys, "batch", lst, "--out", tmp_path / "local")[0] == 0
    done = files(out)
    assert done == files(tmp_path / "local")  # every frame, whole, with the local engine's bytes
    for name in done:
        with Image.open(out / name) as im:
            im.load()
            assert im.size == size
    assert np.asarray(Image.open(before[0])).shape == (120, 160, 3)


def test_the_summary_says_when_a_worker_was_still_starting():
    """A small batch can end before every worker asked for has answered ready(): the summary
    names the workers that took frames and the ones still starting (the flake this replaced:
    "Ray: 1 worker" after --workers 2, with nothing said)."""
    both = engine_ray.Stats(workers=2, started=2, gl="gl").summary()
    assert both.startswith("Ray: 2 workers (gl), ready ") and "still starting" not in both
    late = engine_ray.Stats(workers=1, started=2, gl="gl").summary()
    assert late.startswith("Ray: 1 worker (gl); 1 more still starting when the batch ended, ready ")
