"""The progress bar every long run shows (a thin wrapper of tqdm), in one place."""

from __future__ import annotations

from types import TracebackType
from typing import Any

__all__ = ["ProgressBar"]


class ProgressBar:
    """A tqdm bar of ``total`` units, or nothing when ``enabled`` is false.

    Fed either with the number finished so far (``bar(done)``, as the Rust side reports it) or
    with increments (``bar.update(k)``); a context manager that closes the bar on exit.
    ``tqdm.auto`` picks the notebook widget under Jupyter and the text bar elsewhere.
    """

    def __init__(self, total: int, enabled: bool, desc: str, unit: str = "run") -> None:
        self.bar: Any = None
        if enabled:
            from tqdm.auto import tqdm

            self.bar = tqdm(total=total, desc=desc, unit=unit, leave=True)

    def __call__(self, done: int) -> None:
        """Set the number of finished units to ``done``."""
        if self.bar is not None:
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
