"""Where outputs go, and the guard that keeps them off the user's inputs."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.errors import InputError


def output_path(base: Path | None, scene_name: str, method: str, many: bool, suffix=".png") -> Path:
    if base is None:
        return Path("out") / f"{scene_name}_{method}{suffix}"
    return base.with_name(f"{base.stem}_{method}{base.suffix or suffix}") if many else base


def guard_inputs(outputs: list[Path], inputs: list[Path]) -> None:
    """Never write over a file the user gave as input."""
    ins = {p.resolve() for p in inputs if p is not None and p.exists()}
    for out in outputs:
        if out.resolve() in ins:
            raise InputError(out, "refusing to overwrite an input file")
