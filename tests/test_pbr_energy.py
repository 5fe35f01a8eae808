"""The pbr model's energy check, in float64 on the reference's own direct_term: a surface of
white base colour (the most reflective glTF allows) under uniform white light of radiance 1
from the whole hemisphere, seen from 0 to 80 degrees off its normal (what a sphere shows), at
every roughness.

Found: a metal never reflects more than it receives (single-scattering GGX with Smith loses
energy, never gains it). A dielectric as Appendix B writes it does, seen obliquely: its
fresnel_mix weights the Lambert lobe by 1 - F(V.H), and for the light near the normal V.H is
large, so the diffuse keeps ~96 % while the specular takes F(N.V), which grows towards grazing.
Measured (8000 x 256 quadrature): 0.9995 at 30 degrees, 1.0004 at 45, 1.025 at 60, 1.109 at 70,
1.35 at 80, at roughness 0.045 to 0.25. The Khronos sample viewer shades the same sum; the
strict xfail below holds that figure, and fails the day the model conserves energy."""

import math

import numpy as np
import pytest

from polarbump_gl.shading.pbr import kernels as pbr


def directional_albedo(
    roughness: float, metallic: float, view_angle: float, n_u: int = 2000, n_phi: int = 128
) -> float:
    """The integral over the hemisphere of direct_term(N, L, H, V) d(omega), with radiance 1:
    midpoint quadrature in spherical coordinates about the mirror direction R of V (the GGX lobe
    sits at that pole), theta = pi u^2 so the lobe of the smallest roughness gets most samples."""
    n = np.array([0.0, 0.0, 1.0])
    v = np.array([math.sin(view_angle), 0.0, math.cos(view_angle)])
    r = 2 * v @ n * n - v
    a = np.cross(r, [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(r, a)
    u = (np.arange(n_u) + 0.5) / n_u
    theta = math.pi * u * u
    d_theta = 2 * math.pi * u / n_u
    phi = (np.arange(n_phi) + 0.5) / n_phi * 2 * math.pi
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    weight = (np.sin(th) * d_theta[:, None] * (2 * math.pi / n_phi)).reshape(-1)
    l = (
        np.cos(th)[..., None] * r + np.sin(th)[..., None] * (np.cos(ph)[..., None] * a + np.sin(ph)[..., None] * b)
    ).reshape(-1, 3)
    keep = l[:, 2] > 0.0  # the host's horizon gate
    l, weight = l[keep], weight[keep]
    p = len(l)
    vv = np.broadcast_to(v, (p, 3))
    h = l + vv
    h /= np.linalg.norm(h, axis=1, keepdims=True)
    m = pbr.shading_inputs(_White(roughness, metallic), np.zeros((p, 2)), np.zeros((p, 2)), np.ones((p, 3)), None)
    c = pbr.direct_term(np.broadcast_to(n, (p, 3)), l, h, vv, m, np.ones((p, 3)))
    return float((c[:, 0] * weight).sum())


class _White:
    def __init__(self, roughness, metallic):
        self.roughness, self.metallic = roughness, metallic
        self.metallic_roughness_map = self.occlusion_map = self.emissive_map = None
        self.occlusion_strength, self.emissive = 1.0, (0.0, 0.0, 0.0)


def test_quadrature_integrates_lambert_exactly():
    """The quadrature's own error, on cos about the normal (phi drops out): cos integrates to
    pi over the hemisphere, so a Lambert surface of albedo 1 reflects 1."""
    n_u = 2000
    u = (np.arange(n_u) + 0.5) / n_u
    theta = math.pi * u * u
    w = np.sin(theta) * 2 * math.pi * u / n_u * 2 * math.pi
    assert float((np.maximum(np.cos(theta), 0) * w).sum()) / math.pi == pytest.approx(1.0, abs=1e-5)


@pytest.mark.parametrize("roughness", [0.045, 0.1, 0.25, 0.5, 0.75, 1.0])
@pytest.mark.parametrize("view_deg", [0.0, 45.0, 80.0])
def test_a_metal_never_reflects_more_than_it_receives(roughness, view_deg):
    albedo = directional_albedo(roughness, 1.0, math.radians(view_deg))
    # the quadrature is good to 1e-5 on cos (above); theta = pi u^2 puts the narrowest lobe
    # (roughness 0.045) on hundreds of samples
    assert albedo <= 1.0 + 1e-4
    assert albedo > 0.3  # and it reflects: a white metal is never black (0.31 at roughness 1, head-on)


@pytest.mark.parametrize("roughness", [0.045, 0.1, 0.25, 0.5, 0.75, 1.0])
@pytest.mark.parametrize("view_deg", [0.0, 30.0])
def test_a_dielectric_seen_head_on_never_reflects_more_than_it_receives(roughness, view_deg):
    albedo = directional_albedo(roughness, 0.0, math.radians(view_deg))
    assert 0.9 < albedo <= 1.0 + 1e-4  # measured 0.9722 (roughness 1) to 0.9999


@pytest.mark.xfail(
    strict=True, reason="Appendix B's fresnel_mix gains energy on dielectrics seen obliquely (module doc)"
)
@pytest.mark.parametrize("view_deg", [60.0, 80.0])
def test_a_dielectric_seen_obliquely_gains_energy_as_appendix_b_writes_it(view_deg):
    assert directional_albedo(0.1, 0.0, math.radians(view_deg)) <= 1.0 + 1e-4
