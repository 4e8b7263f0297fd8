"""Every ```python block of README.md runs against the installed package.

The blocks run in the order they appear, in one shared namespace (as a user would paste them
into one session: a later block may use a name an earlier one defined), inside a temporary
working directory so that the files they write land there. Plots use the non-interactive Agg
backend.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCK = re.compile(r"^```python\n(.*?)^```", re.MULTILINE | re.DOTALL)


def python_blocks() -> list[tuple[int, str]]:
    """(first line number, source) of each ```python block of the README."""
    text = README.read_text(encoding="utf-8")
    return [(text.count("\n", 0, m.start(1)) + 1, m.group(1)) for m in BLOCK.finditer(text)]


def test_readme_has_python_examples() -> None:
    assert len(python_blocks()) >= 5


def test_readme_python_blocks_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {"__name__": "__readme__"}
    for line, source in python_blocks():
        code = compile(source, f"README.md:{line}", "exec")
        try:
            exec(code, namespace)
        except Exception as exc:  # name the block that failed
            raise AssertionError(f"README.md python block at line {line} failed: {exc!r}") from exc
        finally:
            plt.close("all")
