"""The hard cases, one module each; registry.py lists them."""
