"""JPEG maps decoded by simplejpeg (formats/maps/jpeg.py): the pixels Pillow decodes, the size checked
before decoding, and what simplejpeg does not take left to Pillow."""

import io

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.errors import InputError
from polarbump_gl.formats.maps import decode
from polarbump_gl.formats.maps.jpeg import DecodedImage

pytest.importorskip("simplejpeg")


def _jpeg(mode: str, subsampling: int = 2, size=(67, 45)) -> bytes:
    rng = np.random.default_rng(5)
    base = np.linspace(0, 255, size[0] * size[1] * 3).reshape(size[1], size[0], 3)
    px = np.clip(base + rng.normal(0, 30, base.shape), 0, 255).astype(np.uint8)
    img = Image.fromarray(px).convert(mode)
    buf = io.BytesIO()
    img.save(buf, format="JPEG", quality=85, **({} if mode == "L" else {"subsampling": subsampling}))
    return buf.getvalue()


@pytest.mark.parametrize("mode,subsampling", [("RGB", 2), ("RGB", 0), ("L", 0)])
def test_simplejpeg_gives_pillows_pixels(mode, subsampling):
    raw = _jpeg(mode, subsampling)
    fast = decode.open_image(raw, "m.jpg")
    assert isinstance(fast, DecodedImage) and fast.mode == mode and fast.size == (67, 45)
    pillow = np.asarray(Image.open(io.BytesIO(raw)))
    np.testing.assert_array_equal(np.asarray(fast), pillow)  # the same libjpeg-turbo, the same settings
    # and what the materials read from it: linear data and 8-bit texels
    np.testing.assert_array_equal(
        decode.image_to_array(fast, "m.jpg"), decode.image_to_array(Image.open(io.BytesIO(raw)), "m.jpg")
    )
    np.testing.assert_array_equal(decode.load_texels8(fast, "m.jpg")[..., 0], pillow if mode == "L" else pillow[..., 0])


def test_jpeg_size_is_checked_before_decoding(monkeypatch):
    monkeypatch.setattr(decode, "MAX_IMAGE_PIXELS", 67 * 45 - 1)
    with pytest.raises(InputError, match="image is 67x45; the limit is"):
        decode.open_image(_jpeg("RGB"), "m.jpg")


def test_cmyk_jpeg_is_left_to_pillow():
    buf = io.BytesIO()
    Image.new("CMYK", (8, 8), (10, 20, 30, 0)).save(buf, format="JPEG")
    img = decode.open_image(buf.getvalue(), "c.jpg")
    assert isinstance(img, Image.Image) and img.mode == "CMYK"
    assert decode.image_to_array(img, "c.jpg").shape == (8, 8, 3)  # converted to RGB, as before
