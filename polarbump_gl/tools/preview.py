"""render.py preview: an interactive window that shows a scene live and switches methods.

It draws with the same Renderer and shaders as `render.py` (on the window's own OpenGL
context), then one display pass encodes the linear float frame to 8-bit sRGB exactly as
the PNG writer does. Needs the `preview` extra (moderngl-window, pyglet) and an X display;
on a machine without one, run it under Xvfb: xvfb-run -a python render.py preview

mouse:  left-drag orbits the camera, the wheel zooms, right-drag turns the light
keys:   1..9 method (in the order `render.py --help` lists them), Tab next method
        D difference vs tbn
        + / - normal scale   arrows turn the light   S screenshot   R reset camera
        H help text   Esc quit
The title bar shows the method, the frame time in ms and the FPS. --backend does not
apply here: the window brings its own OpenGL context.

--script FILE replays timed input, a JSON list of events, each with one time and one action:
  time:    "frame": N (before frame N is drawn; frames count from 0)  or  "t": seconds
  action:  "key": "2" | "d" | "+" | "-" | "left" | "esc" ...   (press and release)
           "drag": [dx, dy], "button": "left" | "right", "from": [x, y]   (pixels, y down;
                   from defaults to the window centre)
           "scroll": steps (positive zooms in)
           "resize": [w, h]   (waits until the window has that size)
           "screenshot": "FILE.png"   (the frame drawn at that time, relative to the cwd)
e.g. [{"frame": 1, "key": "2"}, {"frame": 2, "screenshot": "polar.png"}, {"frame": 3, "key": "esc"}]
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from polarbump_gl.errors import ContextError, InputError, PolarbumpError
from polarbump_gl.formats.files import parse_json, read_input
from polarbump_gl.formats.image import heatmap, save_png
from polarbump_gl.gl.context import describe
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene import orbit
from polarbump_gl.scene.light import Light
from polarbump_gl.tools import options
from polarbump_gl.tools.outputs import guard_inputs
from polarbump_gl.tools.scene_args import scene_from_args

# -- how input maps to motion (tests replay the same numbers offscreen) ---------------
ORBIT_DEG_PER_PX = 0.4  # left-drag: degrees of orbit per pixel
LIGHT_DEG_PER_PX = 0.4  # right-drag: degrees the light turns per pixel
LIGHT_DEG_PER_KEY = 5.0  # one arrow-key press
ZOOM_PER_STEP = 0.9  # one wheel step up multiplies the eye distance by this
ZOOM_RANGE = (0.05, 20.0)  # eye distance limits, as multiples of the starting distance
SCALE_STEP = 2.0**0.25  # one + / - press multiplies the normal scale by this
SCALE_STEPS = (-8, 8)  # at most 4x smaller or larger than the starting scale
DIFF_REFERENCE = "tbn"
TITLE_EVERY_S = 0.25

HELP = [  # rows of (key, action, key, action)
    ("left-drag", "orbit the camera", "wheel", "zoom"),
    ("right-drag", "turn the light", "arrows", "turn the light"),
    ("1..9", "method", "Tab", "next method (Shift: back)"),
    ("D", "difference vs tbn", "+ / -", "normal scale"),
    ("S", "save a screenshot", "R", "reset the camera"),
    ("H", "this help", "Esc", "quit"),
]

KEY_NAMES = {
    **{str(d): f"_{d}" for d in range(10)},
    **{c: c.upper() for c in "abcdefghijklmnopqrstuvwxyz"},
    "+": "PLUS",
    "-": "MINUS",
    "=": "EQUAL",
    "left": "LEFT",
    "right": "RIGHT",
    "up": "UP",
    "down": "DOWN",
    "tab": "TAB",
    "esc": "ESCAPE",
    "escape": "ESCAPE",
}
_ACTIONS = ("key", "drag", "scroll", "resize", "screenshot")


def add_arguments(p) -> None:
    options.add_scene_args(p)
    w = p.add_argument_group("preview")
    w.add_argument(
        "--background",
        type=options.rgb01,
        default=np.array([0.12, 0.12, 0.14]),
        metavar="R,G,B",
        help="background colour, sRGB 0..1 (default 0.12,0.12,0.14)",
    )
    w.add_argument(
        "--diff-max",
        type=options.positive,
        default=32.0,
        metavar="LEVELS",
        help="the difference view's brightest colour, in 8-bit sRGB levels (default 32)",
    )
    w.add_argument("--frames", type=int, metavar="N", help="draw N frames, then exit")
    w.add_argument("--script", type=Path, metavar="FILE.json", help="replay timed key and mouse events")
    w.add_argument("--screenshot", type=Path, metavar="FILE.png", help="save the last frame on exit")
    w.add_argument(
        "--shots",
        type=Path,
        default=Path("out"),
        metavar="DIR",
        help="where the S key saves screenshots (default out/)",
    )


# -- scripted input ---------------------------------------------------------------------
@dataclass
class Event:
    frame: int | None
    t: float | None
    action: str
    value: object
    button: str = "left"
    start: tuple[float, float] | None = None


def _numbers(value, n, what, source):
    if not (
        isinstance(value, list)
        and len(value) == n
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v) for v in value)
    ):
        raise InputError(source, f"{what} must be a list of {n} numbers, got {value!r}")
    return tuple(float(v) for v in value)


def load_script(path: Path, frames: int | None = None) -> list[Event]:
    try:
        items = parse_json(read_input(path, "script"), path)  # a regular file (a pipe would block), bounded
    except FileNotFoundError:
        raise InputError(path, "no such file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise InputError(path, f"cannot read the script ({err})") from None
    if not isinstance(items, list):
        raise InputError(path, "a script is a JSON list of events")
    events = []
    for i, e in enumerate(items):
        where = f"{path}: event {i}"
        if not isinstance(e, dict):
            raise InputError(where, f"expected an object, got {e!r}")
        unknown = set(e) - {"frame", "t", "button", "from", *_ACTIONS}
        if unknown:
            raise InputError(where, f"unknown field(s) {sorted(unknown)}")
        if ("frame" in e) == ("t" in e):
            raise InputError(where, 'give exactly one of "frame" or "t"')
        frame, t = e.get("frame"), e.get("t")
        if frame is not None and not (isinstance(frame, int) and not isinstance(frame, bool) and frame >= 0):
            raise InputError(where, f'"frame" must be a whole number >= 0, got {frame!r}')
        if t is not None and not (isinstance(t, (int, float)) and not isinstance(t, bool) and 0 <= t < 1e6):
            raise InputError(where, f'"t" must be seconds >= 0, got {t!r}')
        if frames is not None and frame is not None and frame >= frames:
            raise InputError(where, f"frame {frame} is never drawn with --frames {frames}")
        acts = [a for a in _ACTIONS if a in e]
        if len(acts) != 1:
            raise InputError(where, f"give exactly one action of {', '.join(_ACTIONS)}")
        act, v = acts[0], e[acts[0]]
        if act == "key" and v not in KEY_NAMES:
            raise InputError(where, f"unknown key {v!r}; use one of {' '.join(KEY_NAMES)}")
        if act == "drag":
            v = _numbers(v, 2, '"drag"', where)
        if act == "scroll" and not (isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) < 1e3):
            raise InputError(where, f'"scroll" must be a number of steps, got {v!r}')
        if act == "resize":
            v = _numbers(v, 2, '"resize"', where)
            v = options.size(f"{int(v[0])}x{int(v[1])}") if all(x == int(x) and x > 0 for x in v) else None
            if v is None:
                raise InputError(where, '"resize" must be two whole numbers > 0')
        if act == "screenshot":
            if not isinstance(v, str) or not v:
                raise InputError(where, '"screenshot" must be a file name')
            v = Path(v)
        button = e.get("button", "left")
        if button not in ("left", "right"):
            raise InputError(where, f'"button" must be "left" or "right", got {button!r}')
        start = _numbers(e["from"], 2, '"from"', where) if "from" in e else None
        events.append(Event(frame, None if t is None else float(t), act, v, button, start))
    return events


# -- normal scale -----------------------------------------------------------------------
def rescale_normals(normals: np.ndarray, factor: float) -> np.ndarray:
    """A map decoded with scale s -> the same map decoded with scale factor * s.

    decode_normal_map gives normalize(s * xy, z); scaling that xy by `factor` and
    normalising again is normalize(factor * s * xy, z), whatever the first length was.
    """
    n = normals.astype(np.float64)
    n[..., :2] *= factor
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return n.astype(np.float32)


class NormalScale:
    """The scene's normal maps at SCALE_STEP ** k times the starting scale, one array per k
    kept alive: the renderer's texture cache is keyed by the array, so revisits are free."""

    def __init__(self, materials, start_scale: float):
        self.materials = [m for m in materials if m.normal_map is not None]
        self.start = float(start_scale)
        self.step = 0
        self._maps = {0: [m.normal_map for m in self.materials]}

    @property
    def scale(self) -> float:
        return self.start * SCALE_STEP**self.step

    def change(self, steps: int) -> bool:
        k = int(np.clip(self.step + steps, *SCALE_STEPS))
        if k == self.step or not self.materials or self.start == 0:
            return False  # a map decoded at scale 0 is flat: no scale can bring its bumps back
        if k not in self._maps:
            self._maps[k] = [rescale_normals(n, SCALE_STEP**k) for n in self._maps[0]]
        for m, n in zip(self.materials, self._maps[k]):
            m.normal_map = n
        self.step = k
        return True


# -- the window -------------------------------------------------------------------------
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
        self.background = np.rint(np.asarray(args.background, dtype=np.float64) * 255.0) / 255.0
        self.methods = list(METHODS.values())  # read now: other modules may register more
        self.method = 0
        self.diff = self.show_help = self.quit = self.gone = False
        self.scales = NormalScale(getattr(scene, "materials", [scene.material]), args.normal_scale)
        self.shots_dir, self.pending_shots = args.shots, []
        self.size = None
        self.frames = 0
        self._progs = {
            mode: self.renderer.program(defines, "present.vert", "present.frag")
            for mode, defines in (("float", ("FLOAT_FRAME",)), ("diff", ("DIFF_FRAME",)), ("rgba", ()))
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
            fbo = self.renderer.draw(self.scene, self.methods[self.method], size, self.filter)
            self._present(
                "float",
                full,
                {"u_image": fbo.color_attachments[0]},
                u_background=tuple(float(c) for c in self.background),
            )
        if self.show_help:
            keys = [(str(i + 1), m.name) for i, m in enumerate(self.methods[:9])]
            rows = [
                self.status(),
                "",
                *HELP,
                "",
                "methods:",
                *[sum(keys[i : i + 2], ()) for i in range(0, len(keys), 2)],
            ]
            self._overlay("help", rows, 8, size)

    def _overlay(self, name, rows, margin, size, pad=8) -> None:
        """Text in a translucent box at the top-left corner, blended over the frame."""
        old_rows, tex = self._overlays.get(name, (None, None))
        if rows != old_rows:
            tex = self._rgba_texture(tex, text_picture(rows, pad))
            self._overlays[name] = (rows, tex)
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

    # -- scripted input, through the same handlers pyglet calls ---------------------------
    def replay(self, e: Event) -> None:
        wnd, K = self.wnd, self.K
        if e.action == "key":
            symbol = getattr(K, KEY_NAMES[e.value])
            wnd.on_key_press(symbol, 0)
            wnd.on_key_release(symbol, 0)
        elif e.action == "drag":
            button = self.mouse.LEFT if e.button == "left" else self.mouse.RIGHT
            w, h = wnd.size
            x, y = e.start if e.start is not None else (w / 2, h / 2)
            dx, dy = e.value
            wnd.on_mouse_press(x, h - y, button, 0)  # pyglet counts y from the bottom
            wnd.on_mouse_drag(x + dx, h - (y + dy), dx, -dy, button, 0)
            wnd.on_mouse_release(x + dx, h - (y + dy), button, 0)
        elif e.action == "scroll":
            w, h = wnd.size
            wnd.on_mouse_scroll(w / 2, h / 2, 0.0, float(e.value))
        elif e.action == "resize":
            wnd.size = e.value
            deadline = time.monotonic() + 5.0
            while tuple(wnd.size) != tuple(e.value) and time.monotonic() < deadline:
                wnd._window.dispatch_events()  # the X server answers the resize asynchronously
                time.sleep(0.01)
            if tuple(wnd.size) != tuple(e.value):
                raise ContextError(f"preview: the window did not resize to {e.value[0]}x{e.value[1]}")
        elif e.action == "screenshot":
            self.pending_shots.append(e.value)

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
                self.replay(e)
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


def run(args) -> int:
    if args.frames is not None and args.frames < 1:
        raise InputError("--frames", "must be at least 1")
    events = load_script(args.script, args.frames) if args.script else []
    if args.screenshot:
        guard_inputs([args.screenshot], [args.mesh, args.normal_map])
    scene = scene_from_args(args)
    wnd = open_window(args.size, f"polarbump preview: {scene.name}")
    view = None
    try:
        view = Preview(wnd, scene, args)
        if args.verbose:
            print(f"OpenGL {describe(wnd.ctx)}")
        print(
            f"preview: {scene.name}, methods "
            + " ".join(f"{i + 1}={m.name}" for i, m in enumerate(view.methods[:9]))
            + "; H for help, Esc to quit"
        )
        view.loop(args.frames, events)
        print(f"preview: {view.frames} frames, last: {view.status()}")
        if args.screenshot and not view.gone:
            view.draw()  # the back buffer is undefined after a swap: draw the last frame again
            view.save_shot(args.screenshot)
    finally:
        if view is None or not view.gone:
            wnd.close()
        wnd.destroy()
    return 0


def text_picture(rows, pad: int = 8, gap: int = 16) -> np.ndarray:
    """White text on a translucent dark box, (H, W, 4) uint8. A row is a string, or a tuple
    of cells set in columns (the font is proportional, so spaces cannot align them)."""
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default()
    probe = ImageDraw.Draw(Image.new("RGBA", (1, 1)))
    line = probe.textbbox((0, 0), "Ag|", font=font)[3] + 4
    tables = [r for r in rows if isinstance(r, tuple)]
    cols = [
        max((probe.textlength(r[i], font=font) for r in tables if len(r) > i), default=0)
        for i in range(max((len(r) for r in tables), default=0))
    ]
    x = np.concatenate([[0.0], np.cumsum(np.asarray(cols) + gap)])
    width = max([x[-1] - gap if cols else 0.0] + [probe.textlength(r, font=font) for r in rows if isinstance(r, str)])
    img = Image.new("RGBA", (int(width) + 2 * pad, line * len(rows) + 2 * pad - 4), (0, 0, 0, 180))
    draw = ImageDraw.Draw(img)
    for j, row in enumerate(rows):
        for i, cell in enumerate((row,) if isinstance(row, str) else row):
            draw.text((pad + x[i], pad + j * line), cell, fill=(255, 255, 255, 255), font=font)
    return np.asarray(img)


def diff_colors(vmax: float) -> np.ndarray:
    """(257, 3) uint8: image.heatmap's colour for a difference of 0..255 levels, then its
    colour for an uncovered pixel; the display pass looks its colours up here."""

    levels = np.arange(257, dtype=np.float64)[None, :]
    covered = np.arange(257)[None, :] < 256
    return heatmap(np.where(covered, levels, 0.0), covered, vmax, "")[0, :257]
