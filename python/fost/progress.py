"""The progress bar every long run shows (a thin wrapper of tqdm), in one place."""

from __future__ import annotations

from types import TracebackType
from typing import Any

__all__ = ["ProgressBar"]


class ProgressBar:
    """A tqdm bar of ``total`` units, or nothing when ``enabled`` is false.

    Fed either with the number finished so far (``bar(done)``, as the Rust side reports it;
    ``bar.set(done, total)`` where the run reports its total too, as a single long run does) or
    with increments (``bar.update(k)``); a context manager that closes the bar on exit.
    ``tqdm.auto`` picks the notebook widget under Jupyter and the text bar elsewhere.
    """

    def __init__(
        self,
        total: int | None,
        enabled: bool,
        desc: str,
        unit: str = "run",
        *,
        fractional: bool = False,
    ) -> None:
        self.bar: Any = None
        if enabled:
            from tqdm.auto import tqdm

            # fractional: the count moves inside each unit (``bar(k + done / total)``), shown
            # to a tenth (1.5, 1234.5: fixed point, never an exponent)
            fmt = (
                "{l_bar}{bar}| {n:.1f}/{total_fmt} [{elapsed}<{remaining}{postfix}]"
                if fractional
                else None
            )
            self.bar = tqdm(total=total, desc=desc, unit=unit, leave=True, bar_format=fmt)

    def __call__(self, done: float) -> None:
        """Set the number of finished units to ``done`` (a float with ``fractional``)."""
        if self.bar is not None:
            self.bar.update(done - self.bar.n)

    def set(self, done: int, total: int) -> None:
        """Set the finished units and the total (which a long run can raise as it learns it)."""
        if self.bar is not None:
            if self.bar.total != total:
                self.bar.total = total
            self.bar.update(done - self.bar.n)

    def update(self, k: int = 1) -> None:
        """Add ``k`` finished units."""
        if self.bar is not None:
            self.bar.update(k)

    def note(self, text: str) -> None:
        """Show ``text`` after the bar (what the current unit is doing), redrawn at once."""
        if self.bar is not None:
            self.bar.set_postfix_str(text, refresh=True)

    def close(self) -> None:
        """Close the bar (idempotent)."""
        if self.bar is not None:
            self.bar.close()

    def __enter__(self) -> ProgressBar:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
