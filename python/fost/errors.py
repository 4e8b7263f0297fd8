"""Exceptions raised by fost.

Every fost exception derives from :class:`FostError`. Errors caused by bad input also derive
from :class:`ValueError`, so code that already catches ``ValueError`` keeps working.
"""

from __future__ import annotations

from os import PathLike

__all__ = [
    "FostError",
    "InputError",
    "NumericalError",
    "ParseError",
    "SingularSystemError",
]


class FostError(Exception):
    """Base class of every exception fost raises on purpose."""


class InputError(FostError, ValueError):
    """An argument or array is malformed (shape, dtype, finiteness, ordering, symmetry)."""


class ParseError(InputError):
    """A coefficient file could not be read; names the file, the line and the field.

    Parameters
    ----------
    message
        What is wrong.
    file
        Path of the offending file.
    line
        1-based line number in that file, where known.
    field
        Name of the quantity being read (e.g. ``"added_mass"``, ``"ULEN"``), where known.

    """

    def __init__(
        self,
        message: str,
        *,
        file: str | PathLike[str] | None = None,
        line: int | None = None,
        field: str | None = None,
    ) -> None:
        self.file = None if file is None else str(file)
        self.line = line
        self.field = field
        where = []
        if self.file is not None:
            where.append(self.file if line is None else f"{self.file}:{line}")
        if field is not None:
            where.append(f"field {field!r}")
        prefix = ", ".join(where)
        super().__init__(f"{prefix}: {message}" if prefix else message)


class SingularSystemError(FostError, ArithmeticError):
    """A linear system could not be solved (e.g. a singular RAO impedance)."""


class NumericalError(FostError, ArithmeticError):
    """A numerical method failed to meet its own accuracy or stability requirement."""
