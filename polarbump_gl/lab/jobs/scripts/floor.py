"""The floor of any job here, run as a plain script (no polarbump_gl import): Python, the three
libraries every job loads, one EGL context, one clear and one read-back of a frame.

    python polarbump_gl/lab/jobs/scripts/floor.py WIDTH HEIGHT
"""

import sys

import moderngl
import numpy  # noqa: F401  (imported by every job: part of the floor)
import PIL.Image  # noqa: F401

w, h = int(sys.argv[1]), int(sys.argv[2])
ctx = moderngl.create_context(standalone=True, backend="egl")
fbo = ctx.simple_framebuffer((w, h))
fbo.use()
fbo.clear(0.1, 0.1, 0.1, 1.0)
fbo.read(components=3)
