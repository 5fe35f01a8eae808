"""GLSL to SPIR-V with glslangValidator, and the little SPIR-V reflection a pipeline layout needs.

glslangValidator (Debian's glslang-tools) won against shaderc's Python bindings: pyshaderc has no
wheel (it builds shaderc from source), and a subprocess per shader costs ~10 ms (docs/isa.md).
`-R` (relaxed Vulkan rules) puts the GL renderer's loose uniforms into one default uniform block;
`--amb` gives that block and the samplers bindings.
"""

from __future__ import annotations

import shutil
import struct
import subprocess
import tempfile
from pathlib import Path

from polarbump_gl.lab.isa import vk_structs as V

GLSLANG = "glslangValidator"
FLAGS = ("-V", "-R", "--amb", "--aml")
STAGE_NAMES = {V.STAGE_VERTEX: "vert", V.STAGE_FRAGMENT: "frag"}
INSTALL = "apt-get install glslang-tools"

# SPIR-V opcodes and enums read below (SPIR-V 1.0 spec, section 3)
OP_NAME, OP_DECORATE, OP_VARIABLE = 5, 71, 59
DEC_LOCATION, DEC_BINDING, DEC_SET = 30, 33, 34
SC_UNIFORM_CONSTANT, SC_INPUT, SC_UNIFORM, SC_OUTPUT = 0, 1, 2, 3


def missing() -> str | None:
    return None if shutil.which(GLSLANG) else f"glslangValidator is not installed ({INSTALL})"


class CompileError(RuntimeError):
    pass


def compile_glsl(source: str, stage_bit: int, label: str) -> bytes:
    """SPIR-V words for one Vulkan GLSL stage; a compile error names `label` and glslang's first error."""
    stage = STAGE_NAMES[stage_bit]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / f"shader.{stage}.spv"
        run = subprocess.run(
            [GLSLANG, *FLAGS, "--stdin", "-S", stage, "-o", str(out)],
            input=source,
            capture_output=True,
            text=True,
        )
        if run.returncode != 0:
            errors = [line for line in run.stdout.splitlines() if "ERROR" in line] or [run.stdout.strip()]
            raise CompileError(f"{label} ({stage}): {errors[0]}")
        return out.read_bytes()


def _instructions(words: bytes):
    n = len(words) // 4
    w = struct.unpack(f"<{n}I", words[: 4 * n])
    at = 5  # the header: magic, version, generator, bound, schema
    while at < n:
        count, op = w[at] >> 16, w[at] & 0xFFFF
        yield op, w[at + 1 : at + count], words[4 * (at + 1) : 4 * (at + count)]
        at += max(count, 1)


def reflect(words: bytes) -> dict:
    """{'bindings': ((set, binding, descriptor type), ...), 'inputs': {name: location},
    'outputs': {name: location}} of one module's interface."""
    names, deco, storage = {}, {}, {}
    for op, args, raw in _instructions(words):
        if op == OP_NAME:
            names[args[0]] = raw[4:].split(b"\0", 1)[0].decode()
        elif op == OP_DECORATE and len(args) >= 3:
            deco.setdefault(args[0], {})[args[1]] = args[2]
        elif op == OP_VARIABLE:
            storage[args[1]] = args[2]
    bindings, inputs, outputs = [], {}, {}
    for var, sc in storage.items():
        d = deco.get(var, {})
        if sc in (SC_UNIFORM, SC_UNIFORM_CONSTANT) and DEC_BINDING in d:
            kind = V.UNIFORM_BUFFER if sc == SC_UNIFORM else V.COMBINED_IMAGE_SAMPLER
            bindings.append((d.get(DEC_SET, 0), d[DEC_BINDING], kind))
        elif sc in (SC_INPUT, SC_OUTPUT) and DEC_LOCATION in d:
            (inputs if sc == SC_INPUT else outputs)[names.get(var, f"%{var}")] = d[DEC_LOCATION]
    return {"bindings": tuple(sorted(bindings)), "inputs": inputs, "outputs": outputs}
