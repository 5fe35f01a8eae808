"""The preview window: a moderngl-window pyglet window, drawn with the offscreen renderer on
the window's own context, and its mouse and key handlers."""

from __future__ import annotations

import os
import sys
import time
from collections import deque
from pathlib import Path

import numpy as np

from polarbump_gl.cli.preview.controls import (
    DIFF_REFERENCE,
    LIGHT_DEG_PER_KEY,
    LIGHT_DEG_PER_PX,
    ORBIT_DEG_PER_PX,
    TITLE_EVERY_S,
    ZOOM_PER_STEP,
    ZOOM_RANGE,
    NormalScale,
)
from polarbump_gl.cli.preview.overlay import diff_colors, fitted_picture, help_rows
from polarbump_gl.cli.preview.script import Event, replay
from polarbump_gl.errors import ContextError, PolarbumpError
from polarbump_gl.formats.output.frame import save_png
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene import orbit
from polarbump_gl.scene.light import Light


def _no_display_message() -> str:
    return (
        "preview needs a display and there is none (DISPLAY is not set); "
        "run it under a virtual X server: xvfb-run -a python render.py preview ..."
    )


def open_window(size, title: str):
    """A moderngl-window pyglet window with an OpenGL 3.3 core context, or a one-line error."""
    try:
        import moderngl_window
        import pyglet  # noqa: F401  (the backend; its import alone needs no display)
    except ImportError as err:
        raise PolarbumpError(
            f"preview needs the `preview` extra ({err.name} is missing): pip install -e '.[preview]'"
        ) from None
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        raise ContextError(_no_display_message())
    try:
        cls = moderngl_window.get_local_window_cls("pyglet")
        # vsync off: the title's frame time should measure the method, not the monitor's refresh
        return cls(title=title, size=size, gl_version=(3, 3), resizable=True, vsync=False, aspect_ratio=None)
    except Exception as err:  # pyglet: NoSuchDisplayException; a GLX failure: its own types
        if type(err).__name__ == "NoSuchDisplayException":
            raise ContextError(
                f"preview cannot open the display {os.environ.get('DISPLAY')!r} ({err}); "
                "run it under a virtual X server: xvfb-run -a python render.py preview ..."
            ) from None
        raise ContextError(f"preview cannot open an OpenGL 3.3 window: {str(err).splitlines()[0]}") from None


class Preview:
    def __init__(self, wnd, scene, args):
        import moderngl
        from pyglet.window import key, mouse

        self.moderngl, self.K, self.mouse = moderngl, key, mouse
        self.wnd, self.ctx = wnd, wnd.ctx
        self.ctx.backend_name = "window"
        self.renderer = Renderer(ctx=self.ctx)  # the offscreen path's renderer, on the window's context
        self.scene, self.home = scene, scene.camera
        self.filter, self.diff_max = args.filter, float(args.diff_max)
        self.samples = self.renderer.check_samples(getattr(args, "samples", 1))  # MSAA of the plain view
        self.background = np.rint(np.asarray(args.background, dtype=np.float64) * 255.0) / 255.0
        self.methods = list(METHODS.values())  # read now: other modules may register more
        self.method = [m.name for m in self.methods].index(args.method)
        self.diff = self.show_help = self.quit = self.gone = False
        self.scales = NormalScale(getattr(scene, "materials", [scene.material]), args.normal_scale)
        self.shots_dir, self.pending_shots = args.shots, []
        self.size = None
        self.frames = 0
        self._progs = {
            mode: self.renderer.program(defines, "present.vert", "present.frag")
            for mode, defines in (
                ("float", ("FLOAT_FRAME",)),
                ("blended", ("FLOAT_FRAME", "BLENDED_FRAME")),
                ("diff", ("DIFF_FRAME",)),
                ("rgba", ()),
            )
        }
        self._vaos = {mode: self.ctx.vertex_array(p, []) for mode, p in self._progs.items()}
        self._colors = self._rgba_texture(None, diff_colors(self.diff_max)[None])
        self._reference = None  # float copy of the tbn frame, for the difference view
        self._overlays = {}  # name -> (text, RGBA texture)
        self.times = deque(maxlen=60)  # the last frames' end times: ms and FPS average over them

        wnd.exit_key = None  # Esc is handled here, so the last frame can still be read back
        wnd.key_event_func = self.on_key
        wnd.mouse_drag_event_func = self.on_drag
        wnd.mouse_scroll_event_func = self.on_scroll
        wnd.close_func = self.on_close

    # -- state ---------------------------------------------------------------------------
    @property
    def method_name(self) -> str:
        return self.methods[self.method].name

    def on_key(self, symbol, action, modifiers) -> None:
        K = self.K
        if action != self.wnd.keys.ACTION_PRESS:
            return
        digits = [getattr(K, f"_{i}") for i in range(1, 10)]
        numpad = [getattr(K, f"NUM_{i}") for i in range(1, 10)]
        if symbol in digits or symbol in numpad:
            i = digits.index(symbol) if symbol in digits else numpad.index(symbol)
            if i < len(self.methods):
                self.method = i
        elif symbol == K.TAB:  # every method, also past the ninth
            self.method = (self.method + (-1 if modifiers.shift else 1)) % len(self.methods)
        elif symbol == K.D:
            self.diff = not self.diff
        elif symbol in (K.PLUS, K.EQUAL, K.NUM_ADD):
            self.scales.change(+1)
        elif symbol in (K.MINUS, K.NUM_SUBTRACT, K.UNDERSCORE):
            self.scales.change(-1)
        elif symbol in (K.LEFT, K.RIGHT, K.UP, K.DOWN):
            right = {K.LEFT: -1, K.RIGHT: 1}.get(symbol, 0) * LIGHT_DEG_PER_KEY
            up = {K.DOWN: -1, K.UP: 1}.get(symbol, 0) * LIGHT_DEG_PER_KEY
            self.turn_light(right, up)
        elif symbol == K.S:
            self.pending_shots.append(None)  # saved after the next frame is drawn
        elif symbol == K.R:
            self.scene.camera = self.home
        elif symbol == K.H:
            self.show_help = not self.show_help
        elif symbol == K.ESCAPE:
            self.quit = True

    def on_drag(self, x, y, dx, dy) -> None:
        states = self.wnd.mouse_states
        if states.left:
            self.scene.camera = orbit.orbit(self.scene.camera, -dx * ORBIT_DEG_PER_PX, dy * ORBIT_DEG_PER_PX)
        elif states.right:
            self.turn_light(dx * LIGHT_DEG_PER_PX, -dy * LIGHT_DEG_PER_PX)

    def on_scroll(self, x_offset, y_offset) -> None:
        home = np.linalg.norm(self.home.eye - self.home.target)
        self.scene.camera = orbit.zoom(
            self.scene.camera, ZOOM_PER_STEP**y_offset, home * ZOOM_RANGE[0], home * ZOOM_RANGE[1]
        )

    def on_close(self) -> None:
        self.quit = self.gone = True  # the window manager closed it: nothing left to read back

    def turn_light(self, right: float, up: float) -> None:
        lt = self.scene.light
        d = orbit.turn_light(lt.direction, self.scene.camera, right, up)
        self.scene.light = Light(d, lt.intensity, lt.ambient)

    # -- drawing -------------------------------------------------------------------------
    def _present(self, mode, viewport, textures, target=None, **values) -> None:
        ctx, prog = self.ctx, self._progs[mode]
        (target or ctx.screen).use()
        ctx.viewport = viewport
        ctx.disable(self.moderngl.DEPTH_TEST)
        for unit, (name, tex) in enumerate(textures.items()):
            tex.use(unit)
            prog[name].value = unit
        prog["u_origin"].value = (int(viewport[0]), int(viewport[1]))
        for name, v in values.items():
            prog[name].value = v
        self._vaos[mode].render(self.moderngl.TRIANGLES, vertices=3)

    def _rgba_texture(self, old, pixels: np.ndarray):
        """Upload (H, W, 3|4) uint8, row 0 = top, into a reused RGBA8 texture."""
        h, w = pixels.shape[:2]
        if pixels.shape[2] == 3:
            pixels = np.dstack([pixels, np.full((h, w), 255, np.uint8)])
        data = np.ascontiguousarray(np.flipud(pixels)).tobytes()
        if old is not None and old.size == (w, h):
            old.write(data)
            return old
        if old is not None:
            old.release()
        return self.ctx.texture((w, h), 4, data)

    def _reference_copy(self, fbo):
        """Copy the renderer's float target, which its next draw reuses. A texelFetch pass,
        not ctx.copy_framebuffer: llvmpipe's blit rounded the floats to 8 bits."""
        ref = self._reference
        if ref is None or ref.size != fbo.size:
            if ref is not None:
                ref.color_attachments[0].release()
                ref.release()
            ref = self._reference = self.ctx.framebuffer([self.ctx.texture(fbo.size, 4, dtype="f4")])
        self._present("rgba", (0, 0, *fbo.size), {"u_image": fbo.color_attachments[0]}, target=ref)
        return ref.color_attachments[0]

    def draw(self) -> None:
        size = tuple(self.wnd.buffer_size)
        if size != self.size:
            self.renderer.release_targets(size)
            self.size = size
        full = (0, 0, size[0], size[1])
        if self.diff:
            ref = self._reference_copy(self.renderer.draw(self.scene, DIFF_REFERENCE, size, self.filter))
            fbo = self.renderer.draw(self.scene, self.methods[self.method], size, self.filter)
            self._present(
                "diff", full, {"u_image": fbo.color_attachments[0], "u_reference": ref, "u_colors": self._colors}
            )
            self._overlay(
                "label", [f"|{self.method_name} - {DIFF_REFERENCE}|  0..{self.diff_max:g} levels"], 0, size, pad=3
            )
        else:
            fbo = self.renderer.draw_resolved(self.scene, self.methods[self.method], size, self.filter, self.samples)
            self._present(
                "float" if self.samples == 1 else "blended",
                full,
                {"u_image": fbo.color_attachments[0]},
                u_background=tuple(float(c) for c in self.background),
            )
        if self.show_help:
            self._overlay("help", help_rows(self.status(), [m.name for m in self.methods]), 8, size)

    def _overlay(self, name, rows, margin, size, pad=8) -> None:
        """Text in a translucent box at the top-left corner, blended over the frame."""
        limit = (size[0] - 2 * margin, size[1] - 2 * margin)
        old_key, tex = self._overlays.get(name, (None, None))
        if (rows, limit) != old_key:
            tex = self._rgba_texture(tex, fitted_picture(rows, limit, pad))
            self._overlays[name] = ((rows, limit), tex)
        w, h = tex.size
        ctx = self.ctx
        ctx.enable(self.moderngl.BLEND)
        ctx.blend_func = self.moderngl.SRC_ALPHA, self.moderngl.ONE_MINUS_SRC_ALPHA
        self._present("rgba", (margin, size[1] - margin - h, w, h), {"u_image": tex})
        ctx.disable(self.moderngl.BLEND)

    def read_screen(self) -> np.ndarray:
        w, h = self.size
        raw = self.ctx.screen.read(viewport=(0, 0, w, h), components=3, alignment=1)
        return np.flipud(np.frombuffer(raw, np.uint8).reshape(h, w, 3)).copy()

    def save_shot(self, path: Path | None) -> Path:

        if path is None:
            tag = f"{self.scene.name}_{self.method_name}{'_diff' if self.diff else ''}"
            n = 1
            while (self.shots_dir / f"preview_{tag}_{n:03d}.png").exists():
                n += 1
            path = self.shots_dir / f"preview_{tag}_{n:03d}.png"
        save_png(path, self.read_screen())
        print(f"screenshot -> {path}")
        return path

    def status(self) -> str:
        ts = self.times
        ms = (ts[-1] - ts[0]) / (len(ts) - 1) * 1e3 if len(ts) > 1 else 0.0
        fps = 1e3 / ms if ms > 0 else 0.0
        view = f"{self.method_name} - {DIFF_REFERENCE} (difference)" if self.diff else self.method_name
        return (
            f"{view} [{self.method + 1}/{len(self.methods)}] | {ms:.1f} ms | {fps:.1f} FPS | "
            f"normal scale {self.scales.scale:.3g}"
        )

    def update_title(self) -> None:
        self.wnd.title = f"polarbump preview: {self.scene.name} | {self.status()} | H help"

    def loop(self, frames: int | None, events: list[Event]) -> None:
        start = time.perf_counter()
        last_title = -1.0
        frame = 0
        todo = sorted(events, key=lambda e: (e.frame is None, e.frame or 0))
        while not (self.quit or self.wnd.is_closing):
            now = time.perf_counter() - start
            due = [e for e in todo if (e.frame == frame if e.frame is not None else e.t <= now)]
            todo = [e for e in todo if e not in due]
            for e in due:
                replay(self, e)
            if self.quit:
                break
            self.draw()
            for path in self.pending_shots:
                self.save_shot(path)
            self.pending_shots = []
            self.times.append(time.perf_counter())
            if now - last_title >= TITLE_EVERY_S:
                self.update_title()
                last_title = now
            self.wnd.swap_buffers()
            frame += 1
            self.frames = frame
            if frames is not None and frame >= frames:
                break
