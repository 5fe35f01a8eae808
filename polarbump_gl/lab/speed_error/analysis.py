"""The figures the report's conclusions quote, computed from one bench result, not typed:
the Pareto front of time against error, the faster polar variants, the peer ratios, the
op-cost model against the measurement."""

from __future__ import annotations

from polarbump_gl.lab.speed_error import opcost

LEVEL = 1.0  # one 8-bit level, 1/255: the bar for "within the reference"


def pareto(points: dict[str, tuple[float, float]]) -> list[str]:
    """Names not dominated in (time, error): nothing else is both faster and more accurate."""
    order = sorted(points, key=lambda n: (points[n][0], points[n][1]))
    front, best = [], float("inf")
    for n in order:
        if points[n][1] < best:
            front.append(n)
            best = points[n][1]
    return front


def analyse(result: dict) -> dict:
    """The figures the report's conclusions quote, computed, not typed."""
    out = {"pareto": {}, "faster_polar_within_level": {}, "peer_ratio": {}, "slowest": None, "model": {}}
    for sname, s in result["scenes"].items():
        res = s["results"]
        out["pareto"][sname] = pareto({n: (r["time"]["median_ms"], r["method"]["p99"]) for n, r in res.items()})
        tbn_ms = res["tbn"]["time"]["median_ms"]
        out["faster_polar_within_level"][sname] = [  # faster by the median and by the paired ratio
            n
            for n, r in res.items()
            if n.startswith("polar")
            and r["time"]["median_ms"] < tbn_ms
            and r["time"].get("paired_ratio_tbn", 0.0) < 1.0
            and r["method"]["p99"] < LEVEL
        ]
        if s.get("peer"):
            out["peer_ratio"][sname] = {"tbn": tbn_ms / s["peer"]["median_ms"]}
            polar = [n for n in res if n.startswith("polar")]
            if polar:
                best = min(polar, key=lambda n: res[n]["time"]["median_ms"])
                out["peer_ratio"][sname]["best_polar"] = best
                out["peer_ratio"][sname]["best_polar_ratio"] = res[best]["time"]["median_ms"] / s["peer"]["median_ms"]
    totals = {}
    for s in result["scenes"].values():
        for n, r in s["results"].items():
            totals[n] = totals.get(n, 0.0) + r["time"]["ratio_tbn"]
    if totals:
        out["slowest"] = max(totals, key=totals.get)
    costs = result.get("opcost")
    fetch_ops = (result["methods"].get("fetch") or {}).get("ops")
    if costs and fetch_ops:
        for n, meta in result["methods"].items():
            if not meta["ops"]:
                continue
            table = "nearest" if n.endswith("-nearest") else "linear"
            parts = opcost.model(meta["ops"]["fragment"], costs, table)
            base = opcost.model(fetch_ops["fragment"], costs)
            lat = result.get("opcost_latency")
            lat_parts = opcost.model(meta["ops"]["fragment"], lat, table) if lat else None
            lat_base = opcost.model(fetch_ops["fragment"], lat) if lat else None
            measured = {}
            for sname, s in result["scenes"].items():
                r, f = s["results"].get(n), s["results"].get("fetch")
                if r and f and s["covered_pixels"]:
                    measured[sname] = (r["time"]["median_ms"] - f["time"]["median_ms"]) * 1e6 / s["covered_pixels"]
            out["model"][n] = {
                "parts_ns_px": parts,
                "total_ns_px": sum(parts.values()),
                "vs_fetch_ns_px": sum(parts.values()) - sum(base.values()),
                "latency_parts_ns_px": lat_parts,
                "latency_vs_fetch_ns_px": (sum(lat_parts.values()) - sum(lat_base.values()) if lat_parts else None),
                "measured_vs_fetch_ns_px": measured,
            }
    return out
