"""The package list, found rather than written out (pyproject.toml holds everything else): every
package under polarbump_gl/, so a new method folder ships without an edit, plus the data folders
that pyproject.toml's package-dir maps in from the top of the checkout."""

from setuptools import find_packages, setup

DATA_PACKAGES = ["polarbump_gl._shaders", "polarbump_gl._shaders.chunks", "polarbump_gl._assets"]

setup(packages=[*find_packages(include=["polarbump_gl", "polarbump_gl.*"]), *DATA_PACKAGES])
