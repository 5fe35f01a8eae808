"""Build-time scripts beside the package, not in the wheel: python scripts/NAME.py from the checkout."""
