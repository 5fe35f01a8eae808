"""The batch description: LIST.json read, each item's render options parsed, and the frames to
render planned (output paths, --resume). Items are numbered as the user counts them, from 1,
with the item's name beside it."""

from __future__ import annotations

import os
import types
from dataclasses import dataclass
from pathlib import Path

from polarbump_gl.cli.batch.resume import frame_complete
from polarbump_gl.cli.options import build_render_parser
from polarbump_gl.cli.outputs import output_path
from polarbump_gl.cli.turntable import check_turntable, frame_path
from polarbump_gl.errors import InputError, PolarbumpError
from polarbump_gl.formats.files import parse_json, read_input
from polarbump_gl.formats.schema import ANY, BOOL, NULL, NUM, STR, ListOf, MapOf, Obj, OneOf, validate
from polarbump_gl.methods.registry import parse_methods

PATH_KEYS = ("mesh", "normal-map", "height-map")  # relative to the JSON file
OUT_KEYS = ("output", "save-float")  # relative to --out
NOT_ITEM_KEYS = ("help", "h")  # argparse would print the help and exit


@dataclass
class Item:
    index: int
    label: str  # what the report calls it
    args: object = None  # the parsed render options
    name: str = ""
    error: str | None = None


@dataclass
class Task:
    item: int
    method: str
    frame: int | None
    frames: int
    png: Path
    npy: Path | None


def _raise_usage(self, message):
    raise InputError("options", message)


def item_parser():

    p = build_render_parser()
    p.error = types.MethodType(_raise_usage, p)  # a bad option fails the item, not the batch
    return p


def item_argv(options: dict, base: Path, out: Path) -> list[str]:
    argv = []
    for key, value in options.items():
        if key == "name":
            continue
        flag = str(key).replace("_", "-")
        if flag.lstrip("-") in NOT_ITEM_KEYS:
            raise InputError("options", f'"{key}" is not a render option an item can set')
        if value is False or value is None:
            continue
        if value is True:
            argv.append(f"--{flag}")
            continue
        if flag == "light":  # one spec or a list of them, each with commas of its own: repeated --light
            argv += [f"--light={v}" for v in (value if isinstance(value, list) else [value])]
            continue
        if isinstance(value, list):
            value = ",".join(str(v) for v in value)
        text = str(value)
        if flag in PATH_KEYS:
            text = os.path.join(base, text)
        elif flag in OUT_KEYS:
            text = os.path.join(out, text)  # a string join keeps a trailing / (a folder)
        argv.append(f"--{flag}={text}")  # one token: a value such as -1,1,1 is not taken for an option
    return argv


# A batch list, declared once (formats/schema.py). An item's keys are render options, declared by
# the render parser (options.py), which refuses unknown ones for that item alone; their values are
# scalars or lists of scalars (joined with commas), never objects.
OPTION_VALUE = OneOf(STR, NUM, BOOL, NULL, ListOf(OneOf(STR, NUM)))
ITEM = MapOf(OPTION_VALUE)
LIST = OneOf(ListOf(ANY), Obj({"defaults?": ITEM, "items": ListOf(ANY)}, extra=False))


def read_list(path: Path) -> tuple[dict, list]:
    doc = parse_json(read_input(path, "batch list"), path)  # a regular file, bounded in size and depth
    if not isinstance(doc, (list, dict)):
        raise InputError(path, 'expected a list of items or {"defaults": {...}, "items": [...]}')
    validate(doc, LIST, path)
    if isinstance(doc, list):
        doc = {"items": doc}
    return doc.get("defaults", {}), doc["items"]


def item_tasks(k: int, args, name: str, out: Path) -> list[Task]:
    """Item k's frames: one per method, or per method and turntable frame."""
    methods = parse_methods(args.method)
    frames = check_turntable(args.turntable) if args.turntable is not None else 1
    many = len(methods) > 1
    tasks = []
    for m in methods:
        png = output_path(args.output, name, m.name, many)
        png = png if args.output is not None else out / png.name
        npy = output_path(args.save_float, name, m.name, many, ".npy") if args.save_float else None
        for i in range(frames) if args.turntable is not None else [None]:
            tasks.append(
                Task(k, m.name, i, frames, frame_path(png, i, frames), frame_path(npy, i, frames) if npy else None)
            )
    return tasks


def claim_outputs(tasks: list[Task], owners: dict, label: str) -> None:
    """Refuse an output another item writes; then record these as `label`'s."""
    paths = [p.resolve() for t in tasks for p in (t.png, t.npy) if p is not None]
    for p in paths:
        if p in owners:
            raise InputError(p, f'also written by {owners[p]}; give this item its own "name" or "output"')
    owners.update(dict.fromkeys(paths, label))


def plan(list_path: Path, out: Path, resume: bool) -> tuple[list[Item], list[Task], int]:
    """Items (failed ones carry their reason), the frames to render, and how many were skipped."""

    defaults, raw = read_list(list_path)
    parser = item_parser()
    items, tasks, skipped, owners = [], [], 0, {}
    for k, options in enumerate(raw):
        number = f"item {k + 1}"  # as the user counts, from 1
        if not isinstance(options, dict):
            items.append(Item(k, number, error="an item must be a JSON object of options"))
            continue
        try:
            validate(options, ITEM, list_path, ("items", k))  # a bad value fails this item alone
        except InputError as err:
            items.append(Item(k, number, error=str(err)))
            continue
        merged = {**defaults, **options}
        src = merged.get("mesh") or merged.get("scene") or "default scene"
        item = Item(k, f"{number} ({merged.get('name') or src})")
        items.append(item)
        try:
            args = parser.parse_args(item_argv(merged, list_path.parent, out))
            name = str(merged.get("name") or (Path(args.mesh).stem if args.mesh else args.scene or "default"))
            mine = item_tasks(k, args, name, out)
            claim_outputs(mine, owners, item.label)
        except PolarbumpError as err:
            item.error = str(err)
            continue
        item.args, item.name = args, name
        for t in mine:
            if resume and frame_complete(t.png, t.npy, args.size):
                skipped += 1
            else:
                tasks.append(t)
    return items, tasks, skipped
