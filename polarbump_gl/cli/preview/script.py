"""--script: timed key and mouse events, read from JSON and replayed into the window."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

from polarbump_gl.cli import options
from polarbump_gl.errors import ContextError, InputError
from polarbump_gl.formats.files import parse_json, read_input
from polarbump_gl.formats.schema import Enum, Int, ListOf, Num, Obj, Str, validate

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


_PAIR = ListOf(Num(-1e6, 1e6), 2)
# Every key an event may hold, declared once (formats/schema.py); which combinations are allowed
# (one of frame/t, one action) is checked below.
EVENT = Obj(
    {
        "frame?": Int(0),
        "t?": Num(0, 1e6),
        "button?": Enum(("left", "right")),
        "from?": _PAIR,
        "key?": Enum(tuple(KEY_NAMES)),
        "drag?": _PAIR,
        "scroll?": Num(-1e3, 1e3),
        "resize?": ListOf(Int(1, options.MAX_SIZE), 2),
        "screenshot?": Str(nonempty=True),
    },
    extra=False,
)
SCRIPT = ListOf(EVENT)


def load_script(path: Path, frames: int | None = None) -> list[Event]:
    try:
        items = parse_json(read_input(path, "script"), path)  # a regular file (a pipe would block), bounded
    except FileNotFoundError:
        raise InputError(path, "no such file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise InputError(path, f"cannot read the script ({err})") from None
    if not isinstance(items, list):
        raise InputError(path, "a script is a JSON list of events")
    validate(items, SCRIPT, path)
    events = []
    for i, e in enumerate(items):
        where = f"{path}: event {i}"
        if ("frame" in e) == ("t" in e):
            raise InputError(where, 'give exactly one of "frame" or "t"')
        frame, t = e.get("frame"), e.get("t")
        if frames is not None and frame is not None and frame >= frames:
            raise InputError(where, f"frame {frame} is never drawn with --frames {frames}")
        acts = [a for a in _ACTIONS if a in e]
        if len(acts) != 1:
            raise InputError(where, f"give exactly one action of {', '.join(_ACTIONS)}")
        act, v = acts[0], e[acts[0]]
        if act == "drag":
            v = tuple(float(x) for x in v)
        if act == "resize":
            v = options.size(f"{int(v[0])}x{int(v[1])}")
        if act == "screenshot":
            v = Path(v)
        start = tuple(float(x) for x in e["from"]) if "from" in e else None
        frame = None if frame is None else int(frame)
        events.append(Event(frame, None if t is None else float(t), act, v, e.get("button", "left"), start))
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
