"""The library's imports follow the flow: no module imports the top-level package, the study,
the examples or the command line, and the data objects import no file format."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "python" / "fost"
ON_TOP = ("fost.study", "fost.examples", "fost.cli", "fost.bem_cli", "fost.__main__")
# data objects whose file formats live in fost.io (they register themselves, fost._exchange)
NO_FORMAT = ("fost.hydro", "fost.kernel", "fost.statespace", "fost.statespace_shared")


def _module(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_module(dotted: str) -> bool:
    # the extension module is known by its stub: a non-editable install (CI's) leaves no
    # compiled file in the source tree
    p = ROOT.parent.joinpath(*dotted.split("."))
    return (
        p.with_suffix(".py").is_file()
        or p.with_suffix(".pyi").is_file()
        or (p / "__init__.py").is_file()
        or any(p.parent.glob(p.name + ".*.so"))
    )


def _imports(path: Path) -> list[tuple[int, str]]:
    """(line, imported module) of every import in ``path``, inside functions too."""
    mod = _module(path)
    pkg = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1] if node.level else []
            target = ".".join(base + ([node.module] if node.module else []))
            for a in node.names:  # `from . import x`: x is a module or a name of the package
                full = f"{target}.{a.name}"
                out.append((node.lineno, full if _is_module(full) else target))
    return out


LIBRARY = [
    p
    for p in sorted(ROOT.rglob("*.py"))
    if _module(p) != "fost" and not _module(p).startswith(ON_TOP)
]


def test_the_checker_sees_the_library():
    names = {_module(p) for p in LIBRARY}
    assert {"fost.body", "fost.hydro", "fost.io.wamit.read"} <= names
    assert not any(n.startswith("fost.study") for n in names)
    # a relative import of the package itself resolves to "fost", of a submodule to it
    hydrodyn = dict((t, ln) for ln, t in _imports(ROOT / "io" / "hydrodyn.py"))
    assert "fost._core" in hydrodyn and "fost" not in hydrodyn


@pytest.mark.parametrize("path", LIBRARY, ids=lambda p: _module(p))
def test_a_library_module_imports_nothing_above_it(path):
    mod = _module(path)
    for line, target in _imports(path):
        assert target != "fost", f"{path.name}:{line} imports the top-level package"
        assert not target.startswith(ON_TOP), f"{path.name}:{line} imports {target}"
        if mod in NO_FORMAT:
            assert not target.startswith("fost.io"), f"{path.name}:{line} imports {target}"


def test_the_library_imports_form_no_cycle():
    # an edge a -> b for every import of b in a (inside functions and TYPE_CHECKING too): the
    # flow runs one way, so a depth-first walk never meets a module still on its path
    graph = {_module(p): {t for _, t in _imports(p) if t.startswith("fost.")} for p in LIBRARY}
    state: dict[str, int] = {}

    def walk(m: str, path: list[str]) -> None:
        state[m] = 1
        for t in sorted(graph.get(m, ())):
            assert state.get(t) != 1, "import cycle: " + " -> ".join([*path, m, t])
            if t not in state:
                walk(t, [*path, m])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            walk(m, [])


def test_the_split_modules_keep_their_public_import_paths():
    import fost
    import fost.body
    import fost.io.wamit

    assert fost.body.Body is fost.Body and fost.Body.__module__ == "fost.body"
    for name in ("rao", "drift_table", "mean_offset", "augmented_matrices", "prepare", "kernel"):
        assert hasattr(fost.Body, name), name
    assert {"TankLike", "KernelLike", "StateSpaceLike"} <= set(fost.body.__all__)
    for name in ("read_wamit", "read_wamit_rao", "write_wamit", "PrintedRAO"):
        assert getattr(fost.io.wamit, name) is getattr(fost, name)


def test_the_file_methods_are_those_fost_io_registered():
    import fost
    from fost import _exchange
    from fost.io import capytaine_write, hydrodyn, radiation_netcdf

    assert _exchange.implementation("HydroData.to_netcdf") is capytaine_write.write_netcdf
    assert _exchange.implementation("HydroData.from_netcdf") is fost.read_capytaine
    assert _exchange.implementation("StateSpace.to_hydrodyn") is hydrodyn.write_hydrodyn_ss
    assert _exchange.implementation("Kernel.to_netcdf") is radiation_netcdf.save_kernel
    with pytest.raises(RuntimeError, match="fost.io"):
        _exchange.implementation("HydroData.to_parquet")
