"""Our pbr frame beside pyrender's (the peers extra) on the same glTF, light and camera."""

import pytest

from polarbump_gl.lab import pbr_peer
from polarbump_gl.lab.speed_error.peers import unavailable

pytestmark = pytest.mark.gl


@pytest.mark.skipif(unavailable() is not None, reason='pyrender: pip install -e ".[peers]"')
def test_pyrender_frame_is_close_to_ours():
    r = pbr_peer.compare(pbr_peer.DEFAULT_FILE, (320, 240), ("tbn",))["tbn"]
    # measured 2.93 levels mean, p99 19 at 320x240 (2.72 and 4 at 800x600): pyrender's gamma 2.2
    # against our sRGB, its derivative tangents, its MSAA edges and its Smith G (lab/pbr_peer.py);
    # a wrong BRDF, light or channel would be tens of levels on the mean
    assert r["mean"] < 4.0 and r["p99"] < 30.0 and r["pixels"] > 20000
