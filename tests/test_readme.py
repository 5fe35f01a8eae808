"""The README is executable: every command in its code blocks runs, as written but at a small
size, in a temporary folder, and what the README says it prints or writes is checked; so are its
Python snippet and its preview script. A command added to the README fails here until it gets
its check in CHECKS (or its reason to be skipped in SKIPPED).

Changes to a command before it runs, and why: --size WxH becomes SMALL (or is added where the
command takes one), so the whole file runs in well under a minute on 2 cores; a preview gets
--frames 2 (it is interactive: without it the window waits for Esc) and runs under xvfb-run.
"""

from __future__ import annotations

import json
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.methods.registry import METHODS

pytestmark = pytest.mark.gl

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()
SMALL = (64, 48)
SIZED = ("render.py", "compare", "bench", "preview")  # what takes --size
UNSIZED = ("batch", "isa", "check")  # batch: its list sets the size; isa: compiles, draws nothing; check: no frame


# -- reading the README ----------------------------------------------------------------------------
def code_blocks(text: str) -> list[tuple[str, str]]:
    """(language, body) of every fenced block and every indented (4-space) block."""
    fenced = [(m[1], m[2]) for m in re.finditer(r"^```(\w*)\n(.*?)^```", text, re.M | re.S)]
    rest = re.sub(r"^```.*?^```", "", text, flags=re.M | re.S)
    indented = [("", re.sub(r"^    ", "", m[0], flags=re.M)) for m in re.finditer(r"(?:^    \S.*\n)+", rest, re.M)]
    return fenced + indented


def commands(text: str = README) -> list[str]:
    """Every shell command of the code blocks: lines that start with a program, `&&` split,
    comments dropped."""
    out = []
    for lang, body in code_blocks(text):
        if lang not in ("", "sh", "bash"):
            continue
        for line in body.splitlines():
            line = re.sub(r"\s+#.*$", "", line).strip()
            if re.match(r"^(python|pip|xvfb-run|bash)\b", line):
                out += [part.strip() for part in line.split("&&")]
    return list(dict.fromkeys(out))


def sized(command: str) -> list[str]:
    words = shlex.split(command)
    if "--size" in words:
        words[words.index("--size") + 1] = "x".join(map(str, SMALL))
    elif any(w in SIZED for w in words) and not any(w in UNSIZED for w in words):
        words += ["--size", "x".join(map(str, SMALL))]
    if "preview" in words:
        if "--script" not in words:  # a script ends the window itself (the README's, with esc)
            words += ["--frames", "2"]
        if words[0] != "xvfb-run":
            words = ["xvfb-run", "-a", *words]
    return [sys.executable if w == "python" else w for w in words]


# -- running one ------------------------------------------------------------------------------------
@pytest.fixture
def folder(tmp_path):
    """A fresh folder that looks like the checkout to a command: render.py and assets/."""
    shutil.copy(ROOT / "render.py", tmp_path / "render.py")
    (tmp_path / "assets").symlink_to(ROOT / "assets")
    return tmp_path


def run(command: str, cwd: Path, timeout: int = 120) -> subprocess.CompletedProcess:
    words = sized(command)
    if words[0] == "xvfb-run" and shutil.which("xvfb-run") is None:
        pytest.skip("no xvfb-run on this machine: the preview needs an X display")
    res = subprocess.run(words, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    assert res.returncode == EXIT_CODES.get(command, 0), (command, res.stdout, res.stderr)
    assert "Traceback" not in res.stderr
    return res


def png(path: Path) -> np.ndarray:
    img = np.asarray(Image.open(path).convert("RGB")).astype(int)
    assert img.shape == (SMALL[1], SMALL[0], 3), path
    return img


def frame_line(out: str, method: str, path: str) -> None:
    """render.py's line for one frame: the method, its time and what it timed (the first frame:
    no --time), the size and the PNG written."""
    size = "x".join(map(str, SMALL))
    what = re.escape("first frame (compile, upload, draw)")
    assert re.search(rf"^{re.escape(method)}\s+\d+\.\d\d ms  {what}  {size}  -> {re.escape(path)}$", out, re.M), (
        method,
        out,
    )


def diff_line(out: str, cwd: Path, method: str, ref: str, scene: str, diff_png: str) -> None:
    """`X vs REF: max N levels`: N is the largest difference between the two PNGs written."""
    m = re.search(rf"^{re.escape(method)} vs {ref}: max (\d+) levels, mean [\d.]+ levels over (\d+) covered", out, re.M)
    assert m, out
    a, b = png(cwd / f"out/{scene}_{method}.png"), png(cwd / f"out/{scene}_{ref}.png")
    assert int(m[1]) == np.abs(a - b).max()  # differences are taken over covered pixels only
    assert 0 < int(m[2]) < SMALL[0] * SMALL[1]
    assert Image.open(cwd / diff_png).width > SMALL[0]  # the heatmap, with its colour scale beside it


# -- what each command prints or writes, as the README says -------------------------------------------
def check_default(res, cwd):  # writes out/default_tbn.png, _polar.png and _diff.png; times; the difference
    for m in ("tbn", "polar"):
        frame_line(res.stdout, m, f"out/default_{m}.png")
    diff_line(res.stdout, cwd, "polar", "tbn", "default", "out/default_diff.png")
    assert res.stderr == ""


def check_polar_to_file(res, cwd):
    frame_line(res.stdout, "polar", "out/p.png")
    assert png(cwd / "out/p.png").max() > 100  # lit pixels, not background alone
    assert res.stdout.count("\n") == 1


def check_glb_with_map(res, cwd):  # the shipped GLB, a DirectX-style map over its own
    for m in ("tbn", "polar"):
        frame_line(res.stdout, m, f"out/example_{m}.png")
    diff_line(res.stdout, cwd, "polar", "tbn", "example", "out/example_diff.png")
    assert res.stderr == ""  # the map looks like a normal map: no warning


def check_all_methods(res, cwd):  # every method; the polar pole faces you
    for m in METHODS:
        frame_line(res.stdout, m, f"out/sphere-pole_{m}.png")
    for m in list(METHODS)[1:]:
        assert f"difference heatmap -> out/sphere-pole_diff_{m}.png" in res.stdout
    # the pole faces the camera: polar's frame twists there, so it differs from tbn by many levels
    assert int(re.search(r"^polar vs tbn: max (\d+) levels", res.stdout, re.M)[1]) > 50


def check_height_map(res, cwd):
    for m in ("tbn", "polar"):
        frame_line(res.stdout, m, f"out/default_{m}.png")
    assert res.stderr == ""  # bumps_height.png is grey: no warning


def check_turntable(res, cwd):  # out/example_tbn_000.png ...
    for m in ("tbn", "polar"):
        assert f"{m:<12} 36 frames  -> out/example_{m}_000.png .. example_{m}_035.png" in res.stdout
        first, last = png(cwd / f"out/example_{m}_000.png"), png(cwd / f"out/example_{m}_035.png")
        assert np.abs(first - last).max() > 0  # the camera turned between them
    assert re.search(r"^72 frames in \d+\.\d\d s$", res.stdout, re.M)


def check_compare(res, cwd):  # GL against the float64 reference
    assert res.stdout.startswith(f"scene default, {SMALL[0]}x{SMALL[1]}, GL filter bilinear; errors over ")
    doc = json.loads((cwd / "out/compare/compare.json").read_text())
    assert doc["filter"] == "bilinear" and set(doc["methods"]) == {"tbn", "polar"}
    for m in ("tbn", "polar"):  # the implementation error is within the tolerance, 2 levels
        assert doc["methods"][m]["implementation"]["all"]["max_levels"] < 2.0
        Image.open(cwd / f"out/compare/default_{m}_implementation.png").verify()  # a heatmap with its scale


def check_bench(res, cwd):  # speed against error (320x240 unless --size says otherwise)
    doc = json.loads((cwd / "out/bench/bench.json").read_text())
    assert doc["meta"]["config"]["size"] == list(SMALL) and doc["meta"]["config"]["quick"] is True
    assert list(doc["scenes"]) == ["default", "sphere-pole"]
    for scene in doc["scenes"].values():  # every method checked against the reference, within 2 levels
        assert all(r["verified"] and r["impl"]["max"] < 2.0 for r in scene["results"].values() if r["impl"])
    assert "wrote out/bench/bench.md" in res.stdout


def check_preview(scene: str):
    def check(res, cwd):  # the window opens on the scene, draws two frames and closes
        assert res.stdout.startswith(f"preview: {scene}, methods 1=tbn 2=polar ")
        assert re.search(r"^preview: 2 frames, last: tbn \[1/\d+\]", res.stdout, re.M), res.stdout

    return check


def check_batch(res, cwd):  # the shipped list: a 4-frame turntable of the GLB, two methods of a scene
    assert re.search(
        r"^10 frames written, 0 skipped \(already complete\) in [\d.]+ s with 2 jobs -> out/batch$", res.stdout, re.M
    )
    names = sorted(p.name for p in (cwd / "out/batch").iterdir())
    want = [f"example_{m}_00{i}.png" for m in ("polar", "tbn") for i in range(4)] + [
        "pole_polar-stable.png",
        "pole_tbn.png",
    ]
    assert names == want
    img = Image.open(cwd / "out/batch/pole_tbn.png")
    assert img.size == (320, 240)


def check_isa(res, cwd):  # each method's fragment and vertex cost on RDNA2, from Mesa's ACO
    from polarbump_gl.methods.registry import METHODS

    for stage in ("frag", "vert"):
        assert f"{stage} shaders, navi21 (Null hardware (RADV NAVI21))" in res.stdout
    busy = {}
    for m in re.finditer(r"^(\S+) +\d+ +(\d+) ", res.stdout, re.M):
        busy.setdefault(m[1], int(m[2]))  # the first table is the fragment stage's
    assert set(METHODS) <= set(busy)
    assert busy["polar-world-lean"] < busy["tbn-world"] < busy["tbn"]  # what the README's findings say


def check_lit_rgba(res, cwd):  # a point light, 4x MSAA, coverage as alpha
    for m in ("tbn", "polar"):
        frame_line(res.stdout, m, f"out/example_{m}.png")
        rgba = np.asarray(Image.open(cwd / f"out/example_{m}.png"))
        assert rgba.shape == (SMALL[1], SMALL[0], 4)  # RGBA: --background none
        alpha = rgba[..., 3]
        assert (alpha == 0).any() and (alpha == 255).any()  # background and covered pixels
        assert ((alpha > 0) & (alpha < 255)).sum() > SMALL[0] // 2  # MSAA: partly covered silhouette pixels


CHECK_COMMAND = (
    "python render.py check assets/third_party/NormalTangentMirrorTest/NormalTangentMirrorTest.gltf --normal-y down"
)
EXIT_CODES = {CHECK_COMMAND: 1}  # a finding at error level: a linter's exit code


def check_asset_check(res, cwd):  # the table's lines under its header, as the README prints them
    (shown,) = [body for lang, body in code_blocks(README) if lang == "text" and "green-channel" in body]
    assert res.stdout.splitlines()[2:] == shown.splitlines()


CHECKS = {
    "python render.py": check_default,
    "python render.py --method polar -o out/p.png --size 1280x720": check_polar_to_file,
    "python render.py --mesh assets/example.glb --normal-map assets/bumps_normal.png --normal-y down --light-dir 1,1,0.5": check_glb_with_map,
    "python render.py --scene sphere-pole --method all": check_all_methods,
    "python render.py --mesh assets/default.obj --height-map assets/bumps_height.png --bump-strength 2": check_height_map,
    "python render.py --mesh assets/example.glb --turntable 36": check_turntable,
    "python render.py --mesh assets/example.glb --light point:pos=1,2,3:intensity=10 --samples 4 --background none": check_lit_rgba,
    "python render.py compare": check_compare,
    "python render.py bench --quick": check_bench,
    "python render.py preview": check_preview("default"),
    "xvfb-run -a python render.py preview": check_preview("default"),
    "python render.py batch assets/example_batch.json --jobs 2": check_batch,
    "python render.py isa --family navi21": check_isa,
    CHECK_COMMAND: check_asset_check,
}  # fmt: skip
SKIPPED = {
    'pip install -e ".[dev]"': "installs packages (.ci/run does, before this test)",
    'pip install -e ".[preview]"': "installs packages (in the dev extra, which .ci/run installs)",
    "python -m pytest -q": "the test suite this test is part of",
    "python -m tests.make_goldens": "rewrites the committed goldens (minutes); tests/test_reference.py holds them",
    "python -m tests.make_goldens --methods NAME": "NAME is a placeholder for a method being added",
}
PREVIEW_SCRIPT_COMMAND = "python render.py preview --script demo.json"


def test_every_readme_command_is_run_or_skipped_with_a_reason():
    listed = {*CHECKS, *SKIPPED, PREVIEW_SCRIPT_COMMAND}
    assert set(commands()) == listed


def test_the_readme_opens_with_what_it_is_then_install_and_test():
    top = README.split("## ")[0]
    parts = [p for p in top.split("\n\n") if p.strip()]
    assert parts[0] == "# polarbump_gl" and not parts[1].startswith("```")
    assert parts[2] == '```\npip install -e ".[dev]" && python render.py\n```\n```\npython -m pytest -q\n```'


@pytest.mark.parametrize("command", list(CHECKS))
def test_readme_command(command, folder):
    CHECKS[command](run(command, folder), folder)


def test_readme_preview_script(folder):
    """The README's example script, saved as demo.json: polar, its difference, diff.png, and quit."""
    (script,) = [body for _, body in code_blocks(README) if body.lstrip().startswith('[{"frame"')]
    events = json.loads(script)
    assert events[-1] == {"frame": 4, "key": "esc"}  # the window closes by itself
    (folder / "demo.json").write_text(script)
    res = run(PREVIEW_SCRIPT_COMMAND, folder)
    assert "screenshot -> diff.png" in res.stdout
    assert re.search(r"^preview: 4 frames, last: polar - tbn \(difference\) \[2/\d+\]", res.stdout, re.M), res.stdout
    shot = png(folder / "diff.png")
    corner = shot[-1, -1]  # an uncovered pixel: the heatmap's background colour, not the scene's
    assert tuple(corner) != (31, 31, 36)


def test_readme_python_snippet(folder):
    """The API snippet, at a small size, with checks of what its comments say."""
    (code,) = [body for lang, body in code_blocks(README) if lang == "python"]
    assert code.count("(800, 600)") == 2
    checks = """
import numpy as np
assert frame.color.shape == (48, 64, 3) and frame.color.dtype == np.float32
assert ref.color.dtype == np.float64 and (frame.mask == ref.mask).all()
gap = np.abs(np.clip(frame.color, 0, 1) - np.clip(ref.color, 0, 1))[frame.mask].max() * 255
print(f"{gap:.4f} levels over {frame.mask.sum()} pixels")
"""
    (folder / "snippet.py").write_text(code.replace("(800, 600)", "(64, 48)") + checks)
    res = subprocess.run([sys.executable, "snippet.py"], cwd=folder, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    gap, pixels = res.stdout.split(" levels over ")
    # the README says "to 0.3 levels": measured 0.23 at 800x600 and 0.16 at 160x120 (float32 vs float64)
    assert float(gap) < 0.3 and int(pixels.split()[0]) > 500


def test_the_shipped_glb_has_a_normal_map_and_tangents():
    raw = (ROOT / "assets/example.glb").read_bytes()
    length = int.from_bytes(raw[12:16], "little")  # the JSON chunk follows the 12-byte header
    doc = json.loads(raw[20 : 20 + length])
    assert "TANGENT" in doc["meshes"][0]["primitives"][0]["attributes"]
    assert doc["materials"][0]["normalTexture"]["index"] == 0 and len(doc["images"]) == 1
    assert len(raw) < 100_000  # small enough to ship in the wheel
