"""Adding a method is one folder (docs/adding_a_method.md): a toy method written into a temporary
folder, named by POLARBUMP_METHOD_PATH, is discovered, compiles, is mirrored in float64 (GL
against its own reference within the regression tests' bound) and is listed by `bench` and
`isa`, and nothing in the checkout is touched."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from polarbump_gl.methods.registry import METHOD_PATH_ENV
from polarbump_gl.metrics import TOLERANCE

pytestmark = pytest.mark.gl
CHECKOUT = Path(__file__).resolve().parents[1]
NAME = "toy-frame"

# A method on the shared core only: the TBN frame of a fixed tangent +X (tbn_frame re-orthogonalises
# it against N, and takes any_perpendicular(N) where N is +-X), so it needs no vertex attribute.
TOY_GLSL = """// toy-frame: the TBN frame of the fixed tangent +X; nothing per vertex.
#if defined(VERTEX_STAGE)
void method_vertex() {}

#elif defined(FRAGMENT_STAGE)
#include "chunks/tbn_frame.glsl"
struct TangentSpace { mat3 tbn; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(tbn_frame(f.n, vec4(1.0, 0.0, 0.0, 1.0))); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return tbn_to_tangent(ts.tbn, v); }
#include "chunks/light_to_tangent.glsl"
#endif
"""
TOY_KERNELS = '''"""float64 mirror of toy_frame.glsl."""

import numpy as np

from polarbump_gl.methods.shared_kernels import tbn_frame


def toy_space(s, scene):
    return tbn_frame(s.normal, np.broadcast_to([1.0, 0.0, 0.0, 1.0], s.normal.shape[:-1] + (4,)))
'''
TOY_RECORD = f'''"""The toy method's record."""

from pathlib import Path

from polarbump_gl.methods.record import Kernels, Method
from polarbump_gl.methods.shared_kernels import tbn_to_tangent
from polarbump_gl.methods.toy_frame import kernels

METHODS = (
    Method(
        "{NAME}",
        "METHOD_TOY_FRAME",
        Path(__file__).with_name("toy_frame.glsl"),
        (),
        "the TBN frame of a fixed tangent (a test's toy)",
        Kernels(kernels.toy_space, tbn_to_tangent),
        tags=frozenset({{"tangent-space", "implied-frame", "tbn-family"}}),
    ),
)
'''
# Discovered, GL against its own float64 reference on the default scene (bilinear, which the
# reference emulates exactly), and the variant's vertex inputs: printed as JSON.
CHECK = f"""
import json, numpy as np
from polarbump_gl import Renderer, builtin_scene
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.reference import frame as reference
r = Renderer()
scene = builtin_scene("default")
gl = r.render(scene, "{NAME}", (160, 120), "bilinear")
ref = reference.render(r, scene, "{NAME}", (160, 120))
both = gl.mask & ref.mask
print(json.dumps({{"names": list(METHODS), "covered": int(both.sum()), "same_mask": bool((gl.mask == ref.mask).all()),
                  "max": float(np.abs(gl.color[both] - ref.color[both]).max())}}))
"""


def _status() -> str:
    return subprocess.run(
        ["git", "status", "--porcelain", "--untracked-files=all"],
        cwd=CHECKOUT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout


def _run(args: list[str], env: dict, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


def test_a_toy_method_in_a_folder_is_discovered_mirrored_and_listed(tmp_path):
    folder = tmp_path / "extra" / "toy_frame"
    folder.mkdir(parents=True)
    (folder / "__init__.py").write_text('"""A toy method."""\n')
    (folder / "toy_frame.glsl").write_text(TOY_GLSL)
    (folder / "kernels.py").write_text(TOY_KERNELS)
    (folder / "record.py").write_text(TOY_RECORD)
    before = _status()
    env = {**os.environ, METHOD_PATH_ENV: str(tmp_path / "extra"), "PYTHONPATH": str(CHECKOUT)}

    out = _run(["-c", CHECK], env, tmp_path)
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["names"][-1] == NAME and "tbn" in got["names"]  # discovered, listed after the built-ins
    assert got["same_mask"] and got["covered"] > 3000  # the default scene covers 3897 of 160x120 pixels
    assert got["max"] <= TOLERANCE  # the regression tests' bound (metrics.TOLERANCE, 2 levels)

    isa = _run(
        [str(CHECKOUT / "render.py"), "isa", "--family", "navi21", "--method", NAME, "--stage", "frag"], env, tmp_path
    )
    assert isa.returncode == 0, isa.stderr
    assert any(line.split()[:1] == [NAME] for line in isa.stdout.splitlines()), isa.stdout

    bench = _run(
        [
            str(CHECKOUT / "render.py"),
            "bench",
            "--quick",
            "--method",
            NAME,
            "--frames",
            "1",
            "--out",
            str(tmp_path / "b"),
        ],
        env,
        tmp_path,
    )
    assert bench.returncode == 0, bench.stderr
    result = json.loads((tmp_path / "b" / "bench.json").read_text())
    assert NAME in result["methods"]
    for s in result["scenes"].values():
        assert s["results"][NAME]["verified"], s["results"][NAME]["note"]  # implementation p99 under 1 level

    assert _status() == before  # nothing in the checkout was written or changed


@pytest.mark.parametrize(
    "layout,expected",
    [
        ({"tbn/record.py": "METHODS = []\n"}, "POLARBUMP_METHOD_PATH: method folder tbn is in both"),
        (
            {"broken/record.py": "import no_such_module\n"},
            "broken/record.py: cannot load the method: ModuleNotFoundError",
        ),
    ],
)
def test_a_bad_method_path_is_one_line(tmp_path, layout, expected):
    """A folder that clashes with a built-in one, or a record.py that does not import: every command
    says so in one line with exit code 2; `import polarbump_gl` still works, with the built-ins."""
    for rel, text in layout.items():
        (tmp_path / "extra" / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / "extra" / rel).write_text(text)
    env = {**os.environ, METHOD_PATH_ENV: str(tmp_path / "extra"), "PYTHONPATH": str(CHECKOUT)}
    out = _run([str(CHECKOUT / "render.py"), "--size", "32x24", "-o", str(tmp_path / "f.png")], env, tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    (line,) = out.stderr.splitlines()
    assert line.startswith("render.py: error: ") and expected in line
    lib = _run(["-c", "import polarbump_gl; print(len(polarbump_gl.METHODS))"], env, tmp_path)
    assert lib.returncode == 0 and int(lib.stdout) >= 14, lib.stderr  # the built-in methods
