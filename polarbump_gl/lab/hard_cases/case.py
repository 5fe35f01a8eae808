"""One hard case: its title, what goes wrong in the naive formula, what polarbump_gl does, how
it is measured and how the measurement is summed up in docs/hard_cases.md's table."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Case:
    key: str  # the --case name
    title: str
    naive: str  # what goes wrong in the naive formula
    ours: str  # what polarbump_gl does about it
    measure: Callable[..., dict]  # measure(renderer) -> the case's figures
    summary: Callable[[dict], str] | None  # figures -> the table's cell; None: not a row of the table


def fmt(x, digits=2) -> str:
    x = float(x)
    if x == 0:
        return "0"
    if abs(x) < 1e-3 or abs(x) >= 1e4:
        return f"{x:.1e}"
    return f"{x:.{digits}f}".rstrip("0").rstrip(".") if "." in f"{x:.{digits}f}" else f"{x:.{digits}f}"


# result keys that hold a double prime, which an f-string expression cannot spell in Python 3.11
EXAMPLE, ANGLE, H_LEN, UNNORM_ANGLE = (
    "example_L''",
    "L''_max_angle_deg",
    "max_len_h''",
    "unnormalised_L''_max_angle_deg",
)
