"""pyrender's frame of a glTF file beside ours, both shading glTF metallic-roughness under the
same directional light, camera and size: the mean and p99 of the difference in 8-bit levels
over the pixels both cover.

    python -m polarbump_gl.lab.pbr_peer [GLTF] [--size 320x240]   (the peers extra: pyrender 0.1.45)

The pyrender child is lab/speed_error/peers.py's, given the material's metallic and roughness,
the light's intensity and the ambient level. Where the frames differ by construction:
- pyrender encodes its output with pow(c, 1/2.2), ours with the sRGB curve;
- pyrender builds its tangent frame from screen derivatives (ignoring a file's TANGENT; ours:
  the file's, else MikkTSpace), so `tbn-deriv` is the closer of ours;
- pyrender writes 4x MSAA, ours one sample here, so silhouettes differ;
- pyrender reads no emissive strength and applies occlusion to its ambient differently; the file
  compared has neither, so those do not enter these figures;
- pyrender's ambient adds ambient x base colour, as ours does; its BRDF is the same Appendix B
  family (Schlick, GGX, a Smith G with its own k), not the height-correlated visibility term.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.formats.output.frame import encode_srgb8, to_srgb8
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.lab.method_roles import BASELINE, DERIV_TBN
from polarbump_gl.lab.speed_error.peers import PyrenderPeer, unavailable
from polarbump_gl.resources import CHECKOUT_DIR

DEFAULT_FILE = CHECKOUT_DIR / "assets" / "example.glb"


def compare(path, size=(320, 240), methods=(BASELINE, DERIV_TBN)) -> dict:
    # the file's tangents, and the derivative frame pyrender builds (it ignores TANGENT)
    """{method: {"mean", "p99": levels, "mean_srgb", "p99_srgb": the same with pyrender's
    pow(1/2.2) output re-encoded with the sRGB curve, "pixels": n}} of ours against pyrender's."""
    scene = scene_from_file(path)
    scene.shading = "pbr"
    renderer = Renderer()
    with PyrenderPeer(scene, size, pbr=True) as peer:
        theirs = peer.image().astype(np.float64)
    covered_theirs = theirs.sum(axis=2) > 0  # pyrender's background is black (bg_color 0)
    theirs_srgb = encode_srgb8(((theirs / 255.0) ** 2.2).astype(np.float32)).astype(np.float64)
    out = {}
    for m in methods:
        frame = renderer.render(scene, m, size)
        ours = to_srgb8(frame.color, frame.mask, (0.0, 0.0, 0.0)).astype(np.float64)
        both = frame.mask & covered_theirs
        diff = np.abs(ours - theirs).max(axis=2)[both]
        diff2 = np.abs(ours - theirs_srgb).max(axis=2)[both]
        out[m] = {
            "mean": float(diff.mean()),
            "p99": float(np.percentile(diff, 99)),
            "mean_srgb": float(diff2.mean()),
            "p99_srgb": float(np.percentile(diff2, 99)),
            "pixels": int(both.sum()),
        }
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m polarbump_gl.lab.pbr_peer", description=__doc__.split("\n\n")[0])
    ap.add_argument("gltf", nargs="?", default=str(DEFAULT_FILE))
    ap.add_argument("--size", default="320x240")
    args = ap.parse_args(argv)
    reason = unavailable()
    if reason:
        print(f"pbr_peer: {reason}", file=sys.stderr)
        return 2
    size = tuple(int(x) for x in args.size.lower().split("x"))
    for m, r in compare(args.gltf, size).items():
        print(
            f"{m:10s} mean {r['mean']:.2f} levels, p99 {r['p99']:.1f}; its gamma 2.2 re-encoded as sRGB: mean "
            f"{r['mean_srgb']:.2f}, p99 {r['p99_srgb']:.1f}; over {r['pixels']} pixels both cover"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
