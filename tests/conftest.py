"""Shared pytest fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TEST_DATA = ROOT / "tests" / "data"
SHARED = ROOT.parent / "shared" / "data" / "real"


@pytest.fixture
def shared_data() -> Path:
    """Folder of real coefficient files beside the checkout; skips the test when absent."""
    if not SHARED.is_dir():
        pytest.skip(f"{SHARED} not present")
    return SHARED


@pytest.fixture
def test_data() -> Path:
    """Folder of the small real files copied into the repository (with attribution)."""
    return TEST_DATA
