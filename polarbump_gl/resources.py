"""Where the package's data folders are: the checkout's top-level shaders/ and assets/, or the
copies a wheel carries as polarbump_gl/_shaders and polarbump_gl/_assets (see pyproject.toml).
The checkout wins when both exist, so an editable install reads what the developer edits."""

from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
CHECKOUT_DIR = PACKAGE_DIR.parent  # the folder `python -m polarbump_gl...` children run in


def data_dir(name: str, marker: str) -> Path:
    """The folder `name` (shaders, assets) holding the file `marker`."""
    for candidate in (CHECKOUT_DIR / name, PACKAGE_DIR / f"_{name}"):
        if (candidate / marker).is_file():
            return candidate
    raise FileNotFoundError(f"{name}/{marker} not found next to {PACKAGE_DIR}")
