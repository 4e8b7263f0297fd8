"""A fingerprint of everything that determines a run's results (body, data, settings, version).

:func:`fingerprint` hashes (SHA-256) a canonical walk of the objects it is given: arrays by
dtype, shape and bytes; numbers by their exact ``repr``; strings; lists and tuples in order;
dicts and sets sorted; any other object by its class name and its attributes (``__dict__`` or
``__slots__``), so that a body's hydrodynamic data, mass, stiffness, damping, moorings,
connectors, tanks and kernel all enter. Caches a run fills (``_SKIP``) are left out. Two
bodies built the same way from the same files give the same fingerprint in any process; a
changed number anywhere gives another. :func:`fost.sweep` stores it in its output file and
refuses to resume a file of another body.
"""

from __future__ import annotations

import hashlib
import re
from typing import Any

import numpy as np

__all__ = ["fingerprint"]

# attributes that are caches of what the others determine, filled by a body's first runs
# (never hashed): the prepared Rust systems, the drift tables and whether their source was
# announced, so that a body that has run has the fingerprint it had before
_SKIP = frozenset({"_prepared", "_drift_cache", "_drift_warned"})


def _feed(h: Any, obj: Any, depth: int, seen: set[int]) -> None:
    if depth > 40:
        h.update(b"<deep>")
        return
    if obj is None or isinstance(obj, bool | int | float | complex | str | bytes):
        h.update(f"{type(obj).__name__}:{obj!r};".encode())
        return
    if isinstance(obj, np.generic):
        _feed(h, obj.item(), depth, seen)
        return
    if isinstance(obj, np.ndarray):
        a = np.ascontiguousarray(obj)
        h.update(f"nd:{a.dtype.str}:{a.shape};".encode())
        if a.dtype.kind == "O":
            for x in a.reshape(-1):
                _feed(h, x, depth + 1, seen)
        else:
            h.update(a.tobytes())
        return
    if isinstance(obj, list | tuple):
        h.update(f"{type(obj).__name__}[{len(obj)}];".encode())
        for x in obj:
            _feed(h, x, depth + 1, seen)
        return
    if isinstance(obj, dict):
        h.update(f"dict[{len(obj)}];".encode())
        for k in sorted(obj, key=repr):
            if k in _SKIP:
                continue
            _feed(h, k, depth + 1, seen)
            _feed(h, obj[k], depth + 1, seen)
        return
    if isinstance(obj, set | frozenset):
        h.update(f"set[{len(obj)}];".encode())
        for x in sorted(obj, key=repr):
            _feed(h, x, depth + 1, seen)
        return
    if callable(obj) and not hasattr(obj, "__dict__"):
        h.update(f"callable:{getattr(obj, '__qualname__', type(obj).__name__)};".encode())
        return
    if id(obj) in seen:
        h.update(b"<cycle>")
        return
    seen.add(id(obj))
    cls = type(obj)
    h.update(f"obj:{cls.__module__}.{cls.__qualname__};".encode())
    state: dict[str, Any] = {}
    if hasattr(obj, "__dict__"):
        state.update(vars(obj))
    for klass in cls.__mro__:
        for name in getattr(klass, "__slots__", ()):
            if hasattr(obj, name):
                state[name] = getattr(obj, name)
    if not state and hasattr(obj, "__getstate__"):
        try:
            got = obj.__getstate__()
        except TypeError:
            got = None
        if got is not None:
            state = {"state": got}
    if not state:
        # an opaque (e.g. Rust) object: its repr without memory addresses
        h.update(re.sub(r" at 0x[0-9a-fA-F]+", "", repr(obj)).encode())
    _feed(h, state, depth + 1, seen)


def fingerprint(*objects: Any) -> str:
    """Return the SHA-256 hex digest of a canonical walk of ``objects`` (module docstring)."""
    h = hashlib.sha256()
    for obj in objects:
        _feed(h, obj, 0, set())
    return h.hexdigest()
