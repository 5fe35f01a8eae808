"""The asset checker behind `render.py check`: green channel (green.py), tangent basis
(tangent_basis.py, seams.py, islands.py), texel health (texels.py), the report (report.py)
and its pictures (pictures.py), run over an asset's materials by asset.py."""

from polarbump_gl.check.asset import check_asset
from polarbump_gl.check.report import REPORT, Finding, Report

__all__ = ["REPORT", "Finding", "Report", "check_asset"]
