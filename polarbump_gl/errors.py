"""Errors that reach the user as one line, never as a traceback."""


class PolarbumpError(Exception):
    """Base class: the CLI prints str(err) on one line and exits with code 2."""


class InputError(PolarbumpError):
    """Bad user input: a file that is missing, unreadable or malformed, or a bad option value."""

    def __init__(self, source: object, problem: str) -> None:
        self.source = str(source)
        self.problem = problem
        super().__init__(f"{self.source}: {problem}")


class OutOfMemory(PolarbumpError):
    """A MemoryError turned into one line naming the stage that ran out (budget.out_of_memory)."""


class ContextError(PolarbumpError):
    """No OpenGL context could be created with any backend."""


def one_line(text: str) -> str:
    """`text` as one printable line: line breaks become spaces, and bytes of a file name that
    are not valid in the locale's encoding (surrogate escapes) become \\xNN instead of an error."""
    flat = " ".join(str(text).split("\n")).replace("\r", " ")
    return flat.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
