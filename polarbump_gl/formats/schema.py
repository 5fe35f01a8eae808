"""One schema mechanism for every JSON document the project reads (batch lists, bench results,
preview scripts, glTF): a document is checked against a declaration before any code uses it,
and the first wrong type or missing key is one InputError naming the file and the key path,
e.g. `bench.json: meta.wall_s: missing` or `s.json: [0].key: expected a string, got {}`.

A declaration is built from a few nodes:
    Obj({"key": SPEC, "opt?": SPEC}, extra=True)  an object; "?" marks an optional key;
                                                  extra=False refuses keys not declared
    MapOf(SPEC)                                   an object with any keys, every value SPEC
    ListOf(SPEC, length=None, max_len=None)
    Num(lo, hi), Int(lo, hi), Str(nonempty), BOOL, NULL, Enum(values), OneOf(SPEC, ...), ANY
Each reader declares every key that any of its code paths reads, once, beside the code that
reads it; the checks a declaration cannot say (one of two keys, an index in range) stay in code.

Why not jsonschema: every reader needs the check, so it would have to become a runtime
dependency (the rule allows only moderngl, numpy, trimesh, Pillow), and it measured slower on
the same declarations (scripts/measure_schema.py, 2 shared cores, indicative): a quick bench.json
2-5 ms here against 47-91 ms, a small glTF 0.16-0.29 ms against 1.9-3.2 ms, plus 150 ms to
import it; its messages would also need rewording into one line with the key path.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from polarbump_gl.errors import InputError


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e16 else f"{x:g}"


def _where(path: tuple) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


class SchemaError(Exception):
    def __init__(self, path: tuple, problem: str, wrong_kind: bool = False):
        self.path, self.problem, self.wrong_kind = path, problem, wrong_kind
        super().__init__(f"{_where(path)}: {problem}")


class Spec:
    what = "a value"

    def check(self, value, path: tuple) -> None:
        raise NotImplementedError

    def fail(self, value, path: tuple):
        raise SchemaError(path, f"expected {self.what}, got {_show(value)}", wrong_kind=True)


class _Any(Spec):
    def check(self, value, path):
        pass


class _Type(Spec):
    def __init__(self, kinds: tuple, what: str):
        self.kinds, self.what = kinds, what

    def check(self, value, path):
        if not isinstance(value, self.kinds) or (isinstance(value, bool) and bool not in self.kinds):
            self.fail(value, path)


class Num(Spec):
    """A finite JSON number (true/false are not numbers) in lo..hi."""

    integer = False

    def __init__(self, lo: float = -math.inf, hi: float = math.inf):
        self.lo, self.hi = lo, hi
        kind = "a whole number" if self.integer else "a number"
        bounds = [f">= {_num(lo)}"] * (lo > -math.inf) + [f"<= {_num(hi)}"] * (hi < math.inf)
        self.what = f"{kind} {' and '.join(bounds)}".strip()

    def check(self, value, path):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(value, path)
        if self.integer and not (isinstance(value, int) or (math.isfinite(value) and value.is_integer())):
            self.fail(value, path)
        if not (math.isfinite(value) and self.lo <= value <= self.hi):
            self.fail(value, path)


class Int(Num):
    integer = True


class Str(Spec):
    def __init__(self, nonempty: bool = False):
        self.nonempty = nonempty
        self.what = "a non-empty string" if nonempty else "a string"

    def check(self, value, path):
        if not isinstance(value, str) or (self.nonempty and not value):
            self.fail(value, path)


class Enum(Spec):
    def __init__(self, values):
        self.values = tuple(values)
        shown = ", ".join(map(str, self.values[:12])) + (", ..." if len(self.values) > 12 else "")
        self.what = f"one of {shown}"

    def check(self, value, path):
        # a dict or a list is never a member (and is unhashable: compare, do not hash)
        if isinstance(value, (dict, list)) or not any(type(value) is type(v) and value == v for v in self.values):
            self.fail(value, path)


class OneOf(Spec):
    def __init__(self, *specs: Spec):
        self.specs = specs
        self.what = " or ".join(s.what for s in specs)

    def check(self, value, path):
        for s in self.specs:
            try:
                s.check(value, path)
                return
            except SchemaError as err:
                if not (err.wrong_kind and err.path == path):  # it was this kind, and a part is wrong: say which
                    raise
        self.fail(value, path)


class ListOf(Spec):
    def __init__(self, item: Spec, length: int | None = None, max_len: int | None = None):
        self.item, self.length, self.max_len = item, length, max_len
        self.what = f"a list of {length} ({item.what})" if length is not None else "a list"

    def check(self, value, path):
        if not isinstance(value, list):
            self.fail(value, path)
        if self.length is not None and len(value) != self.length:
            raise SchemaError(path, f"expected {self.length} items, got {len(value)}")
        if self.max_len is not None and len(value) > self.max_len:
            raise SchemaError(path, f"at most {self.max_len} items, got {len(value)}")
        for i, v in enumerate(value):
            self.item.check(v, path + (i,))


class MapOf(Spec):
    what = "an object"

    def __init__(self, value: Spec, least: int = 0):
        self.value, self.least = value, least

    def check(self, value, path):
        if not isinstance(value, dict):
            self.fail(value, path)
        if len(value) < self.least:
            noun = "entry" if self.least == 1 else "entries"
            raise SchemaError(path, f"expected at least {self.least} {noun}, got {len(value)}")
        for k, v in value.items():
            self.value.check(v, path + (k,))


class Obj(Spec):
    what = "an object"

    def __init__(self, fields: Mapping[str, Spec], extra: bool = True):
        self.required = {k: s for k, s in fields.items() if not k.endswith("?")}
        self.optional = {k[:-1]: s for k, s in fields.items() if k.endswith("?")}
        self.extra = extra

    def check(self, value, path):
        if not isinstance(value, dict):
            self.fail(value, path)
        for k, s in self.required.items():
            if k not in value:
                raise SchemaError(path + (k,), "missing")
            s.check(value[k], path + (k,))
        for k, s in self.optional.items():
            if k in value:
                s.check(value[k], path + (k,))
        if not self.extra:
            unknown = sorted(set(value) - set(self.required) - set(self.optional))
            if unknown:
                raise SchemaError(path, f"unknown key(s) {unknown}")


ANY = _Any()
BOOL = _Type((bool,), "true or false")
NULL = _Type((type(None),), "null")
NUM = Num()
STR = Str()


def Maybe(spec: Spec) -> Spec:  # noqa: N802 - a node, named like the others
    return OneOf(spec, NULL)


def validate(doc, spec: Spec, source, at: tuple = ()) -> object:
    """`doc` when it matches `spec`; else an InputError `SOURCE: KEY.PATH: problem` (the path
    starting with `at` when `doc` is a part of the file)."""
    try:
        spec.check(doc, tuple(at))
    except SchemaError as err:
        raise InputError(source, f"{_where(err.path)}: {err.problem}") from None
    return doc


def declares(spec: Spec, path: tuple) -> bool:
    """Whether `spec` declares the key path (object keys, list indexes): what the tests use to
    hold that every key a reader reads is declared."""
    if not path or isinstance(spec, _Any):
        return True
    head, rest = path[0], path[1:]
    if isinstance(spec, OneOf):
        return any(declares(s, path) for s in spec.specs)
    if isinstance(spec, Obj):
        sub = spec.required.get(head) or spec.optional.get(head)
        return sub is not None and declares(sub, rest)
    if isinstance(spec, MapOf):
        return declares(spec.value, rest)
    if isinstance(spec, ListOf):
        return isinstance(head, int) and declares(spec.item, rest)
    return False
