"""Regenerate the committed golden files: python -m tests.make_goldens

- tests/goldens/SCENE_METHOD.png: GL frames (160x120, trilinear, sRGB) that the golden test
  compares against, so a change in the GL path shows even when the reference moves with it;
- tests/goldens/method_bounds.json: the measured error of every method on every scene, the
  bounds tests/test_reference.py holds each method to, so they cannot grow silently (the
  scenes under punctual lights and pbr, regress.LIT_SCENES: tests/test_lit_scenes.py);
- tests/goldens/third_party_NAME_tbn.png and third_party_errors.json: the same for the
  third-party assets in assets/third_party/ (tests/test_third_party.py); --third-party
  regenerates only these.
Run it only after a deliberate change, and say why in the commit message.
"""

import argparse
import json

from PIL import Image

from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.methods.registry import METHODS

from . import regress, third_party


def bound_entry(st: dict) -> dict:
    keep = ("max_levels", "p99_9_levels", "mean_levels")
    out = {f"{k}": round(st["all"][k], 4) for k in keep}
    if "silhouette" in st:
        out["silhouette_max_levels"] = round(st["silhouette"]["max_levels"], 4)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m tests.make_goldens", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--methods", help="comma list: only re-measure these methods' bounds and rewrite their goldens (others kept)"
    )
    ap.add_argument("--third-party", action="store_true", help="only the third-party assets' goldens and errors")
    args = ap.parse_args(argv)
    renderer = Renderer()
    regress.GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
    third_party_goldens(renderer)
    if args.third_party:
        return 0
    chosen = args.methods.split(",") if args.methods else list(METHODS)
    for scene_name, method in regress.GOLDEN_CASES:
        if method in chosen:
            path = regress.golden_path(scene_name, method)
            Image.fromarray(regress.golden_render(renderer, scene_name, method)).save(path, optimize=True)
            print(f"wrote {path}")
    for scene_name, method in regress.LIT_GOLDEN_CASES:
        if method in chosen:
            path = regress.golden_path(scene_name, method)
            Image.fromarray(regress.golden_render(renderer, scene_name, method)).save(path, optimize=True)
            print(f"wrote {path}")
    bounds = regress.load_bounds()
    for scene_name in regress.SCENES + regress.LIT_SCENES:
        for method in chosen:
            if not regress.lights_fit(scene_name, METHODS[method]):
                continue
            m = regress.measure(renderer, scene_name, method)
            bounds.setdefault(scene_name, {})[method] = {
                "implementation": bound_entry(m["implementation"]),
                "method": bound_entry(m["method"]),
            }
            print(
                f"{scene_name:15s} {method:22s} impl max {m['implementation']['all']['max_levels']:8.3f}  "
                f"method p99.9 {m['method']['all']['p99_9_levels']:8.3f} levels"
            )
    regress.BOUNDS_FILE.write_text(json.dumps(bounds, indent=1, sort_keys=True) + "\n")
    print(f"wrote {regress.BOUNDS_FILE}")
    return 0


def third_party_goldens(renderer) -> None:
    Image.fromarray(regress.pbr_model_render(renderer)).save(regress.PBR_MODEL_GOLDEN, optimize=True)
    print(f"wrote {regress.PBR_MODEL_GOLDEN}")
    Image.fromarray(regress.boombox_render(renderer)).save(regress.BOOMBOX_GOLDEN, optimize=True)
    print(f"wrote {regress.BOOMBOX_GOLDEN}")
    errors = {}
    for name in third_party.ASSETS:
        path = third_party.golden_path(name)
        Image.fromarray(third_party.golden_render(renderer, name)).save(path, optimize=True)
        print(f"wrote {path}")
        errors[name] = third_party.measure(renderer, name)
        for method, e in errors[name].items():
            print(f"{name:22s} {method:22s} method p99 {e['method']['p99_levels']:8.3f} levels")
    third_party.ERRORS_FILE.write_text(json.dumps(errors, indent=1, sort_keys=True) + "\n")
    print(f"wrote {third_party.ERRORS_FILE}")


if __name__ == "__main__":
    raise SystemExit(main())
