"""render.py preview: an interactive window that shows a scene live and switches methods.

It draws with the same Renderer and shaders as `render.py` (on the window's own OpenGL
context), then one display pass encodes the linear float frame to 8-bit sRGB exactly as
the PNG writer does. Needs the `preview` extra (moderngl-window, pyglet) and an X display;
on a machine without one, run it under Xvfb: xvfb-run -a python render.py preview

mouse:  left-drag orbits the camera, the wheel zooms, right-drag turns the light
keys:   1..9 method (in the order `render.py --help` lists them), Tab next method
        D difference vs tbn
        + / - normal scale   arrows turn the light   S screenshot   R reset camera
        H help text   Esc quit
The title bar shows the method, the frame time in ms and the FPS. --method sets the method
shown first. The window brings its own OpenGL context, so there is no --backend here.

--script FILE replays timed input, a JSON list of events, each with one time and one action:
  time:    "frame": N (before frame N is drawn; frames count from 0)  or  "t": seconds
  action:  "key": "2" | "d" | "+" | "-" | "left" | "esc" ...   (press and release)
           "drag": [dx, dy], "button": "left" | "right", "from": [x, y]   (pixels, y down;
                   from defaults to the window centre)
           "scroll": steps (positive zooms in)
           "resize": [w, h]   (waits until the window has that size)
           "screenshot": "FILE.png"   (the frame drawn at that time, relative to the cwd)
e.g. [{"frame": 1, "key": "2"}, {"frame": 2, "screenshot": "polar.png"}, {"frame": 3, "key": "esc"}]
"""

from polarbump_gl.cli.preview.cli import add_arguments, run

__all__ = ["add_arguments", "run"]
