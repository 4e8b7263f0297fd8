"""Memory a request needs, checked before it is made: refused with :class:`OutOfMemoryError`.

A failed allocation inside the Rust core would abort the interpreter, so the large buffers a
user's arguments size (a run's output series, an ensemble's series, a kernel's time table) are
estimated here first and compared with the memory this process can still get: the smallest of
the machine's available memory (``MemAvailable`` + free swap, ``/proc/meminfo``), the address
space left under ``RLIMIT_AS`` (containers, HPC jobs: ``ulimit -v``) and the cgroup's
``memory.max`` less its ``memory.current``. Where none is known, nothing is refused here (the
core then refuses what it cannot reserve).
"""

from __future__ import annotations

import os
import resource

from .errors import OutOfMemoryError

__all__ = ["available_bytes", "format_bytes", "require"]


def _read(path: str) -> bytes | None:
    """Return the bytes of a small kernel file (``/proc``, ``/sys``), or None when unreadable.

    One ``os.open`` / ``os.read``: these files are made by the kernel on each read, in one
    piece, and a run reads them once each (pathlib's text layers cost ten times the read).
    """
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return None
    try:
        chunks: list[bytes] = []
        while True:
            b = os.read(fd, 1 << 16)
            if not b:
                return b"".join(chunks)
            chunks.append(b)
    except OSError:
        return None
    finally:
        os.close(fd)


def _meminfo(keys: tuple[str, ...] = ("MemAvailable", "SwapFree")) -> dict[str, int]:
    """Return the ``/proc/meminfo`` fields ``keys`` (kB there) in bytes; absent ones left out."""
    out: dict[str, int] = {}
    text = _read("/proc/meminfo")
    if not text:
        return out
    text = b"\n" + text
    for key in keys:
        tag = b"\n" + key.encode("ascii") + b":"
        i = text.find(tag)
        if i < 0:
            continue
        end = text.find(b"\n", i + 1)
        parts = text[i + len(tag) : end if end >= 0 else len(text)].split()
        if parts and parts[0].isdigit():
            out[key] = int(parts[0]) * 1024
    return out


def _vm_size() -> int | None:
    text = _read("/proc/self/status")
    try:
        for line in (text or b"").split(b"\n"):
            if line.startswith(b"VmSize:"):
                return int(line.split()[1]) * 1024
    except (ValueError, IndexError):
        pass
    return None


def _cgroup_left() -> int | None:
    limit = _read("/sys/fs/cgroup/memory.max")
    if limit is None or limit.strip() == b"max":
        return None
    current = _read("/sys/fs/cgroup/memory.current")
    try:
        return int(limit.strip()) - int((current or b"").strip())
    except ValueError:
        return None


def available_bytes() -> int | None:
    """Bytes this process can still allocate (module docstring), or None when unknown."""
    candidates: list[int] = []
    info = _meminfo()
    if "MemAvailable" in info:
        candidates.append(info["MemAvailable"] + info.get("SwapFree", 0))
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    if soft != resource.RLIM_INFINITY:
        used = _vm_size()
        candidates.append(soft - (used or 0))
    left = _cgroup_left()
    if left is not None:
        candidates.append(left)
    return max(min(candidates), 0) if candidates else None


def format_bytes(n: float) -> str:
    """``1.5 GiB``-style size."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024 or unit == "PiB":
            return f"{n:.3g} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    return f"{n:.3g} PiB"


def require(nbytes: float, what: str, hint: str = "") -> None:
    """Raise :class:`OutOfMemoryError` when ``nbytes`` exceeds what is available.

    ``what`` names the request (e.g. ``"simulate: output series of 2e10 samples x 93
    values"``), ``hint`` what to do instead.
    """
    avail = available_bytes()
    if avail is not None and nbytes > avail:
        raise OutOfMemoryError(
            f"{what} needs {format_bytes(nbytes)}, but only "
            f"{format_bytes(avail)} can be allocated here" + (f"; {hint}" if hint else "")
        )
