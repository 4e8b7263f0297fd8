"""Exceptions raised by fost.

Every fost exception derives from :class:`FostError`. Errors caused by bad input also derive
from :class:`ValueError`, so code that already catches ``ValueError`` keeps working.
"""

from __future__ import annotations

import re
from os import PathLike

__all__ = [
    "FostError",
    "InputError",
    "NumericalError",
    "OutOfMemoryError",
    "ParseError",
    "SingularSystemError",
    "ValidityWarning",
]


# "<field>: reason" (a name, dotted or indexed, as the core and fost's own checks write them)
_FIELD = re.compile(r"^([A-Za-z_][\w.]*(?:\[[^\]]*\])?): ")


class FostError(Exception):
    """Base class of every exception fost raises on purpose."""


class InputError(FostError, ValueError):
    """An argument or array is malformed (shape, dtype, finiteness, ordering, symmetry).

    Parameters
    ----------
    message
        What is wrong, by convention ``"<field>: <reason>"``.
    field
        The offending argument, key or array (e.g. ``"omega"``, ``"maxima[2]"``); when not
        given, the leading ``"<field>: "`` of the message (``None`` if the message has none).
        The Rust core's input errors always name it.

    """

    def __init__(self, message: str = "", *, field: str | None = None) -> None:
        super().__init__(message)
        if field is None:
            m = _FIELD.match(message)
            field = m.group(1) if m else None
        self.field = field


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
        path = None if file is None else str(file)
        where = []
        if path is not None:
            where.append(path if line is None else f"{path}:{line}")
        if field is not None:
            where.append(f"field {field!r}")
        prefix = ", ".join(where)
        super().__init__(f"{prefix}: {message}" if prefix else message)
        self.file = path
        self.line = line
        self.field = field


class SingularSystemError(FostError, ArithmeticError):
    """A linear system could not be solved (e.g. a singular RAO impedance)."""


class NumericalError(FostError, ArithmeticError):
    """A numerical method failed to meet its own accuracy or stability requirement."""


class OutOfMemoryError(FostError, MemoryError):
    """A request needs more memory than the process can get; names the request and its size.

    Raised before the allocation is made (so nothing aborts), also by the Rust core when it
    cannot reserve a buffer. Derives from :class:`MemoryError`.
    """


class ValidityWarning(UserWarning):
    """A run's answer leaves the range where the model means what it says.

    Motions beyond the small-angle range of linear theory, mooring lines slack for a large part
    of the run: the numbers are those of the linear model, recorded in
    ``Result.attrs["validity"]`` (or the statistics' attributes) as well.
    """
