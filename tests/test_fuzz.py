"""Property-based fuzz of every input a user can bring (see tests/fuzz/contract.py for the
contract and tests/fuzz/strategies.py for the inputs).

The default run tries a few dozen cases per kind (bounded so the whole test command stays
within its minute or two); `-m slow` runs POLARBUMP_FUZZ_EXAMPLES per kind (default 500), and
`python -m tests.fuzz 10000` is the long counting run.
"""

import os

import pytest
from hypothesis import HealthCheck, given, settings

from tests.fuzz import extremes, limits, strategies
from tests.fuzz.contract import violations

pytestmark = pytest.mark.gl

QUICK = {
    "obj": 25,
    "ply": 15,
    "gltf": 40,
    "image": 25,
    "options": 30,
    "batch": 15,
    "check": 30,
    **limits.QUICK,
    **extremes.QUICK,
}
LONG = int(os.environ.get("POLARBUMP_FUZZ_EXAMPLES", "500"))


def _property(kind: str, examples: int, derandomize: bool):
    @settings(
        max_examples=examples,
        deadline=None,
        database=None,
        derandomize=derandomize,  # the default run tries the same cases every time: no flaky CI
        suppress_health_check=list(HealthCheck),
    )
    @given(strategies.ALL[kind])
    def check(case):
        assert violations(case) == [], case["argv"]

    return check


@pytest.mark.parametrize("kind", sorted(QUICK))
def test_fuzz_keeps_the_contract(kind):
    _property(kind, QUICK[kind], True)()


@pytest.mark.slow
@pytest.mark.parametrize("kind", sorted(QUICK))
def test_fuzz_long_run_keeps_the_contract(kind):
    _property(kind, LONG, False)()
