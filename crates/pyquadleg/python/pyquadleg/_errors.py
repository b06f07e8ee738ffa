"""The exceptions of a bad argument: each names the argument, in ``.argument`` and at the
start of its message."""

from __future__ import annotations

from typing import Tuple


class ArgumentError(ValueError):
    """An argument's value is wrong (a shape, a range, a NaN, an unknown name, a number too
    large for its type). ``argument`` names it: a keyword such as ``q`` or ``seed``, or a
    parameter field such as ``inertia1``; ``str(e)`` begins with that name."""

    argument: str

    def __init__(self, argument: str, message: str) -> None:
        super().__init__(message)
        self.argument = argument

    def __reduce__(self) -> Tuple[type, Tuple[str, str]]:
        return type(self), (self.argument, str(self))


class ArgumentTypeError(TypeError):
    """An argument is of the wrong type (None for an array, a string for a number, a complex,
    datetime, string, structured or object array). ``argument`` names it and ``str(e)``
    begins with that name."""

    argument: str

    def __init__(self, argument: str, message: str) -> None:
        super().__init__(message)
        self.argument = argument

    def __reduce__(self) -> Tuple[type, Tuple[str, str]]:
        return type(self), (self.argument, str(self))
