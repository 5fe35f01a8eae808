"""The normal-mapping methods: each is a set of #define flags and the attributes it needs."""
from __future__ import annotations

from dataclasses import dataclass

from .errors import InputError


@dataclass(frozen=True)
class Method:
    name: str
    defines: tuple[str, ...]
    needs_tangent: bool  # upload the (V, 4) tangent attribute
    summary: str


METHODS: dict[str, Method] = {m.name: m for m in (
    Method("tbn", ("METHOD_TBN",), True,
           "classic TBN matrix, the paper's eq. 1 baseline (per-vertex tangents)"),
    Method("polar", ("METHOD_POLAR",), False,
           "the paper's eq. 5: polar angles with native trig, no tangent attribute"),
)}


def get_method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise InputError("--method", f"unknown method {name!r}; choose from {', '.join(METHODS)}") from None


def parse_methods(spec: str) -> list[Method]:
    """'tbn', 'tbn,polar' or 'all'."""
    if spec == "all":
        return list(METHODS.values())
    names = [s.strip() for s in spec.split(",") if s.strip()]
    if not names:
        raise InputError("--method", "empty method list")
    return [get_method(n) for n in dict.fromkeys(names)]
