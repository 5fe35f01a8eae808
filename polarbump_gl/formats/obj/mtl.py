"""OBJ materials: the MTL libraries an OBJ names (norm/map_normal/map_Kn, map_Bump/bump with
-bm, map_Kd, Kd/Ks/Ns), texture paths relative to the MTL file; a missing texture is a warning,
and so is a texture key this reader does not know."""

from __future__ import annotations

import logging
import re
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import check_name, is_regular, note_read, read_input
from polarbump_gl.formats.sources import MaterialSource

log = logging.getLogger("polarbump_gl")

# Texture-statement options and how many arguments each takes (-o, -s, -t take 1 to 3 numbers).
_MTL_OPTIONS = {
    "-blendu": 1,
    "-blendv": 1,
    "-bm": 1,
    "-boost": 1,
    "-cc": 1,
    "-clamp": 1,
    "-imfchan": 1,
    "-mm": 2,
    "-texres": 1,
    "-type": 1,
    "-o": 3,
    "-s": 3,
    "-t": 3,
}
# What a map_Bump image holds, for images the sniff cannot tell (a non-standard option:
# `map_Bump -pb_kind normal x.png`; other readers skip an unknown option and its argument).
BUMP_KINDS = ("auto", "height", "normal")
_TOKEN = re.compile(r"\S+")
# Keys that name a tangent-space normal map: `norm` (Wavefront's PBR extension, Blender 4),
# `map_normal` (ZBrush and others), `map_kn` (3ds Max, some converters). Lower case: keys are.
_NORMAL_KEYS = ("norm", "map_normal", "map_kn")
# Texture keys of the format that this renderer does not read (no warning: nothing it shows
# depends on them), and map keys without the map_ prefix.
_UNREAD_MAPS = {"map_ka", "map_ks", "map_ns", "map_d", "map_ke", "map_pr", "map_pm", "map_ps", "map_pc", "map_pcr"}
_UNREAD_MAPS |= {"map_aat", "map_tr", "map_ao", "map_rma", "map_orm", "disp", "decal", "refl"}
_OTHER_MAPS = ("disp", "decal", "refl")


def _is_number(tok: str) -> bool:
    try:
        float(tok)
        return True
    except ValueError:
        return False


def parse_texture_statement(rest: str) -> tuple[str, dict]:
    """'-bm 0.5 -o 0 0 my tex.png' -> ('my tex.png', {'-bm': ['0.5'], '-o': ['0', '0']}).

    The file name is the rest of the line as written (two spaces in a row stay two)."""
    toks = list(_TOKEN.finditer(rest))
    opts, i = {}, 0
    options = {**_MTL_OPTIONS, "-pb_kind": 1}
    while i < len(toks) and toks[i].group().lower() in options:
        name = toks[i].group().lower()
        n = options[name]
        args: list[str] = []
        i += 1
        while len(args) < n and i < len(toks) - 1 and (n < 3 or _is_number(toks[i].group())):
            args.append(toks[i].group())
            i += 1
        opts[name] = args
    return (rest[toks[i].start() :].strip() if i < len(toks) else ""), opts


def _texture_file(mtl: Path, name: str, line: int = 0) -> Path | None:
    """The file a texture statement names, relative to the MTL; None (after a warning) if absent.
    Every candidate that exists is noted as an input, used or not: no output may replace it.
    `line`, the statement's line in the MTL (1-based), is named in the warnings."""
    where = f"{mtl}: line {line}" if line else str(mtl)
    candidates = [mtl.parent / name, mtl.parent / name.replace("\\", "/")]
    candidates.append(mtl.parent / Path(name.replace("\\", "/")).name)  # an absolute path from elsewhere
    for c in candidates:
        try:
            check_name(c)
        except InputError as err:
            log.warning("%s: texture %s: %s; rendering without it", where, name[:80], err.problem)
            return None
        if is_regular(c):
            note_read(c)
            if c != candidates[0]:
                log.warning("%s: texture %s not found; using %s", where, candidates[0], c)
            return c
    log.warning("%s: texture %s not found; rendering without it", where, candidates[0])
    return None


def _bump_multiplier(opts: dict) -> float:
    bm = float(opts["-bm"][0]) if opts.get("-bm") else 1.0
    if not np.isfinite(bm) or abs(bm) > 1e6:
        raise ValueError(f"-bm must be a finite number up to 1e6, got {bm}")
    return bm


def _texture_statement(mtl: Path, cur: MaterialSource, key: str, rest: str, line: int = 0) -> None:
    """A texture key the renderer reads: its file, and what -bm means for it. On a height map
    (map_Bump, bump) -bm multiplies the height, as in Wavefront's spec; on a normal map (norm,
    map_normal, or a map_Bump image that holds one, as Blender writes) it is the map's strength,
    a scale of its xy, as Blender's importer and exporter use it."""
    name, opts = parse_texture_statement(rest)
    tex = _texture_file(mtl, name, line) if name else None
    if tex is None:
        return
    if key in _NORMAL_KEYS:
        cur.normal_map = tex
        cur.normal_scale = _bump_multiplier(opts)
    elif key == "map_kd":
        cur.base_color_map = tex
    else:
        cur.height_map = tex
        cur.bump_multiplier = _bump_multiplier(opts)
        kind = (opts.get("-pb_kind") or ["auto"])[0].lower()
        if kind not in BUMP_KINDS:
            raise ValueError(f"-pb_kind must be one of {', '.join(BUMP_KINDS)}")
        cur.bump_kind = kind


def parse_mtl(mtl: Path) -> dict[str, MaterialSource]:
    """newmtl name -> MaterialSource, in file order."""
    out: dict[str, MaterialSource] = {}
    cur, warned = None, set()
    for number, ln in enumerate(read_input(mtl, "material library").decode("utf-8", "replace").splitlines(), 1):
        parts = ln.strip().split(None, 1)
        if not parts or parts[0].startswith("#"):
            continue
        key, rest = parts[0].lower(), (parts[1].strip() if len(parts) > 1 else "")
        if key == "newmtl":
            cur = out.setdefault(rest or f"material_{len(out)}", MaterialSource(rest or f"material_{len(out)}"))
            continue
        if cur is None or not rest:
            continue
        try:
            if key in _NORMAL_KEYS or key in ("map_kd", "map_bump", "bump"):
                _texture_statement(mtl, cur, key, rest, number)
            elif key.startswith("map_") or key in _OTHER_MAPS:
                if key not in _UNREAD_MAPS and key not in warned:
                    warned.add(key)
                    log.warning(
                        "%s: line %d: unknown texture key %s (material %s); ignoring it",
                        mtl,
                        number,
                        parts[0],
                        cur.name,
                    )
            elif key in ("kd", "ks"):
                vals = [float(x) for x in rest.split()[:3]]
                if not all(np.isfinite(v) and 0 <= v <= 1e6 for v in vals):
                    raise ValueError(f"{key} must be finite, 0 .. 1e6")
                setattr(cur, key, float(np.mean(vals)))
            elif key == "ns":
                ns = float(rest.split()[0])
                if not (np.isfinite(ns) and 0 < ns <= 1e6):  # pow(0, 0) is undefined in GLSL
                    raise ValueError(f"Ns must be positive, got {ns}")
                cur.shininess = ns
        except ValueError:
            log.warning("%s: line %d: cannot read %r; ignoring it", mtl, number, ln.strip()[:200])
    return out


def obj_statements(text: str) -> tuple[list[str], list[str]]:
    """(`usemtl` names in order of first appearance, `mtllib` names in file order) of OBJ text."""
    used: list[str] = []
    libs: list[str] = []
    for ln in text.splitlines():
        if ln.startswith("usemtl "):
            name = ln.split(None, 1)[1].strip() if len(ln.split()) > 1 else ""
            if name not in used:
                used.append(name)
        elif ln.startswith("mtllib ") and len(ln.split()) >= 2:
            libs.append(ln.split(None, 1)[1].strip())
    return used, libs


def obj_materials(obj_path: Path, used: list[str], libs: list[str]) -> tuple[dict[str, MaterialSource], list[str]]:
    """Every material of the OBJ's MTL files `libs`, and the order of its `usemtl` statements."""
    found: dict[str, MaterialSource] = {}
    for lib in libs:
        mtl = obj_path.parent / lib
        try:
            check_name(mtl)
        except InputError as err:
            log.warning("%s: material library: %s; rendering without it", obj_path, err.problem)
            continue
        if not is_regular(mtl):
            log.warning("%s: material library %s not found; rendering without it", obj_path, mtl)
            continue
        for name, mat in parse_mtl(mtl).items():
            found.setdefault(name, mat)
    return found, used
