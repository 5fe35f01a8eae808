"""python -m tests.fuzz N: the long counting fuzz run (tests/fuzz/contract.py)."""

import sys

from tests.fuzz.contract import main

sys.exit(main())
