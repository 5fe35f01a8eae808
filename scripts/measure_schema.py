"""Indicative timing: formats/schema.py against jsonschema on the same declarations (translated here).

python scripts/measure_schema.py BENCH.json GLTF.json     # needs `pip install jsonschema`
"""

import json
import math
import sys
import time

import jsonschema

from polarbump_gl.formats import schema as S
from polarbump_gl.formats.gltf.schema import GLTF
from polarbump_gl.lab.speed_error.result_schema import RESULT


def _obj(spec):
    props = {k: as_json_schema(v) for k, v in {**spec.required, **spec.optional}.items()}
    out = {"type": "object", "properties": props, "required": list(spec.required)}
    if not spec.extra:
        out["additionalProperties"] = False
    return out


def _num(spec):
    out = {"type": "integer" if spec.integer else "number"}
    if spec.lo > -math.inf:
        out["minimum"] = spec.lo
    if spec.hi < math.inf:
        out["maximum"] = spec.hi
    return out


def _list(spec):
    out = {"type": "array", "items": as_json_schema(spec.item)}
    if spec.length is not None:
        out["minItems"] = out["maxItems"] = spec.length
    return out


def as_json_schema(spec) -> dict:
    if isinstance(spec, S.OneOf):
        return {"anyOf": [as_json_schema(s) for s in spec.specs]}
    if isinstance(spec, S.Obj):
        return _obj(spec)
    if isinstance(spec, S.MapOf):
        return {"type": "object", "additionalProperties": as_json_schema(spec.value)}
    if isinstance(spec, S.ListOf):
        return _list(spec)
    if isinstance(spec, S.Num):
        return _num(spec)
    if isinstance(spec, S.Str):
        return {"type": "string", **({"minLength": 1} if spec.nonempty else {})}
    if isinstance(spec, S.Enum):
        return {"enum": list(spec.values)}
    known = {id(S.BOOL): {"type": "boolean"}, id(S.NULL): {"type": "null"}, id(S.ANY): {}}
    return known[id(spec)]


def measure(name: str, doc, spec, n: int) -> None:
    checker = jsonschema.Draft202012Validator(as_json_schema(spec))
    for run, label in (
        (lambda: S.validate(doc, spec, name), "schema.py"),
        (lambda: checker.validate(doc), "jsonschema"),
    ):
        run()
        start = time.perf_counter()
        for _ in range(n):
            run()
        print(f"{name:12} {label:11} {(time.perf_counter() - start) / n * 1e3:8.3f} ms per document")


if __name__ == "__main__":
    measure("bench.json", json.load(open(sys.argv[1])), RESULT, 50)
    measure("gltf", json.load(open(sys.argv[2])), GLTF, 2000)
