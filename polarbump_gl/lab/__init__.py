"""Measurement tools that study the methods rather than render with them (the ISA statistics)."""
