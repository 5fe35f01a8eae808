"""The fuzz suite's helpers (no tests here): contract.py, what every case is held to, and
strategies.py, the inputs hypothesis draws. tests/test_fuzz.py runs them; the long counting run:

    python -m tests.fuzz 10000
"""
