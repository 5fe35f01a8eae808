"""--script: timed key and mouse events, read from JSON and replayed into the window."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from polarbump_gl.cli import options
from polarbump_gl.errors import ContextError, InputError
from polarbump_gl.formats.files import parse_json, read_input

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


def replay(view, e: Event) -> None:
    """One scripted event, through the same handlers pyglet calls."""
    wnd, K = view.wnd, view.K
    if e.action == "key":
        symbol = getattr(K, KEY_NAMES[e.value])
        wnd.on_key_press(symbol, 0)
        wnd.on_key_release(symbol, 0)
    elif e.action == "drag":
        button = view.mouse.LEFT if e.button == "left" else view.mouse.RIGHT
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
        view.pending_shots.append(e.value)
