"""What the preview draws over the frame: the help text and the difference view's colours."""

from __future__ import annotations

import numpy as np

from polarbump_gl.formats.output.heatmap import heatmap

HELP = [  # rows of (key, action, key, action)
    ("left-drag", "orbit the camera", "wheel", "zoom"),
    ("right-drag", "turn the light", "arrows", "turn the light"),
    ("1..9", "method", "Tab", "next method (Shift: back)"),
    ("D", "difference vs tbn", "+ / -", "normal scale"),
    ("S", "save a screenshot", "R", "reset the camera"),
    ("H", "this help", "Esc", "quit"),
]


def help_rows(status: str, method_names: list[str]) -> list:
    """The help overlay's rows: the status line, the keys, and the first nine methods in pairs."""
    keys = [(str(i + 1), name) for i, name in enumerate(method_names[:9])]
    return [status, "", *HELP, "", "methods:", *[sum(keys[i : i + 2], ()) for i in range(0, len(keys), 2)]]


FONT_PX = 10  # Pillow's default font size
SMALLEST_PX = 6  # below this the text is not legible: a window too small for it clips it


def _font(px: int):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(px)
    except (TypeError, ValueError, ImportError, OSError):  # Pillow without FreeType: one bitmap size
        return ImageFont.load_default()


_LAST_PX: dict[tuple[int, int], int] = {}  # limit -> the size that fitted last: the status line redraws each frame


def fitted_picture(rows, limit: tuple[int, int], pad: int = 8) -> np.ndarray:
    """text_picture at the largest font size from FONT_PX down whose box fits in `limit` (W, H),
    so the help is never cut off by a small window (320x240 fits at 8 px). The search starts one
    size above the last fit for the same limit, so a redraw tries two sizes, not five."""
    start = min(FONT_PX, _LAST_PX.get(tuple(limit), FONT_PX) + 1)
    for px in range(start, SMALLEST_PX - 1, -1):
        scale = px / FONT_PX
        pic = text_picture(rows, max(2, round(pad * scale)), max(4, round(16 * scale)), px)
        if pic.shape[1] <= limit[0] and pic.shape[0] <= limit[1]:
            break
    _LAST_PX[tuple(limit)] = px
    return pic


def text_picture(rows, pad: int = 8, gap: int = 16, px: int = FONT_PX) -> np.ndarray:
    """White text on a translucent dark box, (H, W, 4) uint8. A row is a string, or a tuple
    of cells set in columns (the font is proportional, so spaces cannot align them)."""
    from PIL import Image, ImageDraw

    font = _font(px)
    probe = ImageDraw.Draw(Image.new("RGBA", (1, 1)))
    line = probe.textbbox((0, 0), "Ag|", font=font)[3] + max(2, round(4 * px / FONT_PX))
    tables = [r for r in rows if isinstance(r, tuple)]
    cols = [
        max((probe.textlength(r[i], font=font) for r in tables if len(r) > i), default=0)
        for i in range(max((len(r) for r in tables), default=0))
    ]
    x = np.concatenate([[0.0], np.cumsum(np.asarray(cols) + gap)])
    width = max([x[-1] - gap if cols else 0.0] + [probe.textlength(r, font=font) for r in rows if isinstance(r, str)])
    img = Image.new("RGBA", (int(np.ceil(width)) + 2 * pad, line * len(rows) + 2 * pad - 4), (0, 0, 0, 180))
    draw = ImageDraw.Draw(img)
    for j, row in enumerate(rows):
        for i, cell in enumerate((row,) if isinstance(row, str) else row):
            draw.text((pad + x[i], pad + j * line), cell, fill=(255, 255, 255, 255), font=font)
    return np.asarray(img)


def diff_colors(vmax: float) -> np.ndarray:
    """(257, 3) uint8: image.heatmap's colour for a difference of 0..255 levels, then its
    colour for an uncovered pixel; the display pass looks its colours up here."""

    levels = np.arange(257, dtype=np.float64)[None, :]
    covered = np.arange(257)[None, :] < 256
    return heatmap(np.where(covered, levels, 0.0), covered, vmax, "")[0, :257]
