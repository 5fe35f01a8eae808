"""The benchmark report's frontier section reads its verdicts off the figures it is given."""

from polarbump_gl.lab.speed_error import frontier


def _r(ms: float, p99: float, tbn_ms: float) -> dict:
    return {
        "time": {"median_ms": ms, "min_ms": ms * 0.9, "max_ms": ms * 1.2, "ratio_tbn": ms / tbn_ms, "frames": 9},
        "method": {"p99": p99, "max": 2 * p99},
    }


def _result(polar_ms: float) -> dict:
    res = {
        "tbn": _r(10.0, 0.01, 10.0),
        "tbn-world": _r(9.0, 0.01, 10.0),
        "tbn-vertex": _r(8.0, 1.5, 10.0),  # faster, but more than one level off: not on the frontier
        "polar-world": _r(polar_ms, 0.2, 10.0),
        "fetch": _r(5.0, 30.0, 10.0),
    }
    bpv = {"tbn": 48, "tbn-world": 48, "tbn-vertex": 48, "polar-world": 40, "fetch": 32}
    return {
        "scenes": {"a": {"results": res, "covered_pixels": 1000}},
        "methods": {n: {"bytes_per_vertex": b, "ops": None} for n, b in bpv.items()},
    }


def test_fastest_within_one_level_skips_faster_wrong_methods():
    assert frontier.fastest_within_level(_result(9.5)) == {"a": "tbn-world"}
    assert frontier.fastest_within_level(_result(8.5)) == {"a": "polar-world"}


def test_verdict_follows_the_times():
    slow, fast = frontier.section(_result(9.9)), frontier.section(_result(8.1))
    assert "faster than `tbn-world` on 0 of 1 scenes (median ratio to `tbn-world`: a 1.10)" in slow
    assert "faster than `tbn-world` on all of them (median ratio to `tbn-world`: a 0.90)" in fast
    assert "| a | `polar-world` | 10.00 (1.00) | 9.00 (0.90) | 8.00 (0.80) | 8.10 (0.81) |" in fast
    assert "`polar-world` 40" in fast
