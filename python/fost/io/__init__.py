"""Readers and writers of frequency-domain coefficient files (WAMIT/HydroD, Capytaine, AQWA)."""

from __future__ import annotations

from .wamit import PrintedRAO, read_wamit, read_wamit_rao, write_wamit

__all__ = ["PrintedRAO", "read_wamit", "read_wamit_rao", "write_wamit"]
