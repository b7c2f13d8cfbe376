"""Comparing nested results (dicts, lists, numbers) to a tolerance, naming the first difference."""

import math


def assert_same(actual, expected, tolerance=1e-12, where="result"):
    """Every number of `actual` within `tolerance` of `expected` (absolute below 1, relative above)."""
    if isinstance(expected, dict):
        assert isinstance(actual, dict), f"{where}: {actual!r} is not a dict"
        assert list(actual) == list(expected), f"{where}: keys {list(actual)} != {list(expected)}"
        for key in expected:
            assert_same(actual[key], expected[key], tolerance, f"{where}.{key}")
    elif isinstance(expected, list):
        assert len(actual) == len(expected), f"{where}: length {len(actual)} != {len(expected)}"
        for i, (a, e) in enumerate(zip(actual, expected)):
            assert_same(a, e, tolerance, f"{where}[{i}]")
    elif isinstance(expected, bool) or isinstance(expected, str) or expected is None:
        assert actual == expected, f"{where}: {actual!r} != {expected!r}"
    else:
        scale = max(1.0, abs(expected))
        assert math.isfinite(actual) and abs(actual - expected) <= tolerance * scale, (
            f"{where}: {actual!r} != {expected!r} (difference {actual - expected:g})")
