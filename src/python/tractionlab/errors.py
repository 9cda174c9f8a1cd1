"""The exceptions of the tractionlab package (docs/python.md)."""

import re

__all__ = ["ScenarioError", "CommandError"]

_LOCATED = re.compile(r"^(?P<file>.*?):(?P<line>\d+):(?P<column>\d+): (?P<message>.*)$", re.DOTALL)
_OVERRIDE = re.compile(r"^--set (?P<override>.*?): (?P<message>.*)$", re.DOTALL)


class ScenarioError(ValueError):
    """A scenario the loader refuses: the CLI's message (exit 2), word for word.

    str(e) is the CLI's line, ``FILE:LINE:COL: what (expected ...)``. Attributes:
    file (str or None), line and column (1-based int, or None), message (the text
    after the location), override (the ``key=value`` of an override the error
    names, or None).
    """

    def __init__(self, text):
        super().__init__(text)
        self.text = text
        self.file = self.line = self.column = self.override = None
        self.message = text
        m = _OVERRIDE.match(text)
        if m:
            self.override = m.group("override")
            self.message = m.group("message")
            return
        # The file name may hold ':'; the location is the last FILE:LINE:COL: before
        # the message, so match lazily on the file and check the numbers.
        m = _LOCATED.match(text)
        if m:
            self.file = m.group("file")
            self.line = int(m.group("line"))
            self.column = int(m.group("column"))
            self.message = m.group("message")


class CommandError(RuntimeError):
    """compare or sweep ended with the CLI's exit status 2 (bad input), 4 (an output
    cannot be written) or 5 (internal error): .exit_code, and .message the CLI's
    standard error."""

    def __init__(self, command, exit_code, message):
        super().__init__(f"tractionlab {command}: exit {exit_code}: {message.strip()}")
        self.command = command
        self.exit_code = exit_code
        self.message = message
