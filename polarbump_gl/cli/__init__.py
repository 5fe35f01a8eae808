"""The command lines: render.py and its subcommands, their options and their outputs."""
