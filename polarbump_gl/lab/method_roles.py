"""The methods the lab's studies and reports compare, each named by the role it plays and chosen
by the records' tags (methods/record.py TAGS), never by a method's name: a new method takes a
role by its tags, and a role with several candidates takes the first in list order."""

from __future__ import annotations

from polarbump_gl.geometry.trig_table import FILTERS, SIZES, variant_name
from polarbump_gl.methods.record import Method
from polarbump_gl.methods.registry import METHODS, tagged
from polarbump_gl.metrics import ERROR_BASELINE


def _first(candidates: list[Method]) -> str:
    return candidates[0].name


def _polar_rewrites(*tags: str) -> list[Method]:
    """Tangent-space polar methods with per-fragment trig (no table, nothing per vertex)."""
    return [
        m
        for m in tagged("tangent-space", "polar-family", *tags)
        if not (m.has("paper") or m.has("table") or m.has("vertex-lit"))
    ]


BASELINE = ERROR_BASELINE  # every method's error is measured against its reference
FLOORS = tuple(m.name for m in tagged("floor"))  # wrong by construction: never a candidate
FLAT = _first([m for m in tagged("floor") if not m.uses_normal_map])  # the floor for lighting
FETCH = _first([m for m in tagged("floor") if m.uses_normal_map])  # the floor for normal mapping
PAPER_TBN = _first(tagged("paper", "tbn-family"))  # eq. 1
PAPER_POLAR = _first(tagged("paper", "polar-family"))  # eq. 5 as the paper writes it
STABLE_POLAR = _first([m for m in _polar_rewrites("implied-frame") if not m.has("mesh-axis")])  # no asin/atan2
SAFE_POLAR = _first(_polar_rewrites("implied-frame", "mesh-axis"))  # about a per-mesh axis
TWIST_POLAR = _first(_polar_rewrites("uv-frame"))  # turned onto the UV frame
# the table the bench's op-count table shows for the family: the middle size, interpolated
TABLE_POLAR = variant_name(SIZES[len(SIZES) // 2], FILTERS[-1])
VERTEX_POLAR = _first(tagged("vertex-lit", "polar-family"))  # eq. 5 on angles interpolated from the vertices
WORLD_BASE = _first([m for m in tagged("world-space", "tbn-family") if m.reads_tangent_attribute])  # what engines ship
DERIV_TBN = _first(  # a UV frame without the tangent attribute
    [
        m
        for m in tagged("tangent-space", "uv-frame", "tbn-family")
        if not (m.reads_tangent_attribute or m.has("vertex-lit"))
    ]
)
VERTEX_BASE = _first([m for m in tagged("vertex-lit", "tbn-family") if m.reads_tangent_attribute])  # lit per vertex
WORLD_POLAR = tuple(m.name for m in tagged("world-space", "polar-family"))  # built to beat WORLD_BASE
TANGENT_READERS = tuple(m.name for m in METHODS.values() if m.reads_tangent_attribute)


def in_family(name: str, family: str) -> bool:
    """Whether the method `name` (a name in a result, maybe from another checkout) is in `family`
    ("polar-family", "tbn-family")."""
    return name in METHODS and METHODS[name].has(family)
