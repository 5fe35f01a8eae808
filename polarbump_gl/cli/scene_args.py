"""From parsed options to the objects that render: the scene (file or built-in, with the
camera, light and material overrides) and the renderer."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin.scenes import DEFAULT_MESH, builtin_scene
from polarbump_gl.errors import InputError
from polarbump_gl.formats.loader import override_normal_map, scene_from_file
from polarbump_gl.gl.context import create_context, describe
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light, check_light_count, parse_light
from polarbump_gl.shading.registry import resolve as resolve_shading


def scene_from_args(args):
    height_map, bump = getattr(args, "height_map", None), getattr(args, "bump_strength", None)
    if args.scene:
        scene = builtin_scene(args.scene)
        override = override_normal_map(args.normal_map, args.normal_scale, args.normal_y, height_map, bump)
        if override is not None:
            for mat in scene.materials:
                mat.normal_map = override
    else:
        path = args.mesh or DEFAULT_MESH
        scene = scene_from_file(
            path,
            args.normal_map,
            args.normal_scale,
            args.normal_y,
            name=None if args.mesh else "default",
            height_map=height_map,
            bump_strength=bump,
            bump_kind=getattr(args, "bump_kind", None),
            smooth_normals=getattr(args, "smooth_normals", False),
        )
    scene.shading = resolve_shading(
        getattr(args, "shading", "auto"), None if args.scene else str(args.mesh or DEFAULT_MESH)
    )
    light, cam = scene.light, scene.camera
    for key in ("kd", "ks", "shininess"):
        if getattr(args, key) is not None:
            for mat in scene.materials:
                setattr(mat, key, getattr(args, key))
    try:
        scene.light = Light(
            args.light_dir if args.light_dir is not None else light.direction,
            light.intensity if args.light_intensity is None else args.light_intensity,
            light.ambient if args.ambient is None else args.ambient,
        )
        specs = getattr(args, "light", None) or []
        if args.light_dir is not None and specs:
            raise InputError("--light-dir", "is one directional light: give it or --light, not both")
        if args.light_dir is not None:
            scene.lights = ()  # the shorthand: its one directional light, whatever the file had
        elif specs:
            try:
                lights = tuple(parse_light(spec) for spec in specs)
                check_light_count(lights, "--light")
            except ValueError as err:
                raise InputError("--light", str(err)) from None
            scene.lights = lights
        if any(x is not None for x in (args.eye, args.target, args.fov)):
            fov = args.fov if args.fov is not None else cam.fov_y
            target = args.target if args.target is not None else cam.target
            if args.eye is not None:
                scene.camera = Camera(args.eye, target, args.up, fov)
            else:
                framed = Camera.framing(scene.given_mesh.positions, fov_y=fov)  # the split's bounds
                eye = framed.eye - framed.target + target if args.target is not None else framed.eye
                scene.camera = Camera(eye, target, args.up, fov)
        elif not np.allclose(args.up, cam.up):
            scene.camera = Camera(cam.eye, cam.target, args.up, cam.fov_y)
    except InputError:  # a CameraError names its value already
        raise
    except ValueError as err:
        raise InputError("camera/light options", str(err)) from None
    return scene


def make_renderer(args) -> Renderer:
    device = getattr(args, "egl_device", None)
    if device is not None and args.backend == "osmesa":
        raise InputError("--egl-device", "applies only to EGL (--backend egl or auto), not to OSMesa")
    r = Renderer(create_context(args.backend, device))
    if args.verbose:
        print(f"OpenGL {describe(r.ctx)}")
    return r
