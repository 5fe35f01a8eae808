"""Shared fixtures: one GL context (and Renderer) for the whole session, as moderngl's tests do."""

import pytest

from polarbump_gl.gl.renderer import Renderer


@pytest.fixture(scope="session")
def renderer():
    r = Renderer(backend="auto")
    yield r
    r.release()


@pytest.fixture(scope="session")
def ctx(renderer):
    return renderer.ctx
