"""WAMIT's ``.out`` listing.

The run's constants (g, ULEN, depth, rho, bodies) and, where no numeric file is beside it, its
printed tables.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import ParseError
from .._checks import mode_count, positive
from .._text import is_number, numbers, read_lines, to_float

_FLOAT = r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[EeDd][-+]?\d+)?"


@dataclass
class _Out:
    g: float | None = None
    ulen: float | None = None
    depth: float | None = None
    rho: float | None = None
    version: str = ""
    bodies: list[list[float]] | None = None
    gdf: list[str] | None = None
    hst: dict[tuple[int, int], float] | None = None
    # per omega: {(i, j): (Abar, Bbar)}; exciting: {(beta, i): Xbar}; rao likewise
    radiation: dict[float, dict[tuple[int, int], tuple[float, float]]] | None = None
    exciting: dict[float, dict[tuple[float, int], complex]] | None = None
    haskind: dict[float, dict[tuple[float, int], complex]] | None = None
    rao: dict[float, dict[tuple[float, int], complex]] | None = None
    lines: dict[float, int] | None = None
    # per body, as printed under BODY PARAMETERS (body axes): displaced volume (VOLX) and the
    # centre of gravity the hydrostatic restoring was computed with (from VCG)
    volumes: list[float] | None = None
    cogs: list[list[float]] | None = None


def is_wamit_out(lines: list[str]) -> bool:
    """Return True when the text looks like a WAMIT ``.out`` listing."""
    head = "\n".join(lines[:40]).upper()
    return "WAMIT" in head and any(s.lstrip().startswith("Gravity:") for s in lines)


def _read_out(path: Path) -> _Out:
    lines = read_lines(path)
    if not is_wamit_out(lines):
        raise ParseError(
            "not a WAMIT .out listing (no WAMIT banner and 'Gravity:' line)",
            file=path,
            line=1,
            field="header",
        )
    o = _Out(
        bodies=[],
        gdf=[],
        hst={},
        radiation={},
        exciting={},
        haskind={},
        rao={},
        lines={},
        volumes=[],
        cogs=[],
    )
    assert o.bodies is not None and o.hst is not None and o.radiation is not None
    assert o.exciting is not None and o.haskind is not None and o.rao is not None
    assert o.lines is not None
    w: float | None = None
    mode: str | None = None
    beta: float | None = None
    for ln, text in enumerate(lines, 1):
        s = text.strip()
        if not s:
            continue
        if not o.version and (m := re.search(r"WAMIT\s+Version\s+(\S+)", text)):
            o.version = m.group(1)
        m_gdf = re.match(
            r"(?:Input from Geometric Data File:|N=\s*\d+)\s+(\S+\.gdf)\b", s, re.IGNORECASE
        )
        if m_gdf and w is None:
            assert o.gdf is not None
            o.gdf.append(Path(m_gdf.group(1)).stem)
            continue
        if s.startswith("Gravity:"):
            m = re.search(r"Gravity:\s*(" + _FLOAT + ")", s)
            m2 = re.search(r"Length scale:\s*(" + _FLOAT + ")", s)
            if not m or not m2:
                raise ParseError(
                    "cannot read gravity / length scale", file=path, line=ln, field="ULEN"
                )
            o.g = positive(float(m.group(1)), path, ln, "g", "gravity")
            o.ulen = positive(float(m2.group(1)), path, ln, "ULEN", "length scale ULEN")
            continue
        if s.startswith("Water depth:"):
            m = re.search(r"Water depth:\s*(infinite|" + _FLOAT + ")", s)
            if not m:
                raise ParseError("cannot read water depth", file=path, line=ln, field="depth")
            o.depth = (
                math.inf
                if m.group(1) == "infinite"
                else positive(float(m.group(1)), path, ln, "depth", "water depth")
            )
            m = re.search(r"Water density:\s*(\S+)", s)
            if m:
                o.rho = positive(
                    to_float(m.group(1), path, ln, "rho"), path, ln, "rho", "water density"
                )
            continue
        if s.startswith("XBODY ="):
            v = re.findall(r"[XYZ]BODY =\s*(" + _FLOAT + ")", s)
            o.bodies.append([float(x) for x in v[:3]])
            continue
        if s.startswith("Volumes (VOLX,VOLY,VOLZ):") and w is None:
            assert o.volumes is not None
            o.volumes.append(numbers(s.split(":", 1)[1], path, ln, "volume")[0])
            continue
        if s.startswith("Center of Gravity") and w is None:
            assert o.cogs is not None
            vals = numbers(s.split(":", 1)[1], path, ln, "center_of_gravity")
            if len(vals) != 3:
                raise ParseError(
                    "expected Xg, Yg, Zg", file=path, line=ln, field="center_of_gravity"
                )
            o.cogs.append(vals)
            continue
        if (
            s.startswith("C(3,3),C(3,4),C(3,5):")
            or s.startswith("C(4,4),C(4,5),C(4,6):")
            or s.startswith("C(5,5),C(5,6):")
        ):
            label, rest = s.split(":", 1)
            vals = numbers(rest, path, ln, "hydrostatics")
            pairs = [tuple(int(c) for c in p) for p in re.findall(r"C\((\d),(\d)\)", label)]
            if len(vals) != len(pairs):
                raise ParseError(
                    f"expected {len(pairs)} values", file=path, line=ln, field="hydrostatics"
                )
            off = 6 * (len(o.bodies) - 1)
            for (i, j), c in zip(pairs, vals, strict=True):
                o.hst[(i + off, j + off)] = c
                if j in (3, 4, 5) and i != j:  # symmetric part; C(6,4), C(6,5) are zero
                    o.hst[(j + off, i + off)] = c
            continue
        if s.startswith("Wave period") or s.startswith("Wave frequency"):
            if "infinite" in s.split("Wavenumber")[0]:
                w = 0.0
            elif re.match(r"Wave period\s*=\s*zero", s):
                w = math.inf
            else:
                # the value right after the first '=' (never the wavenumber further on)
                m = re.match(r"Wave (?:period|frequency)[^=]*=\s*(\S+)", s)
                if not m:
                    raise ParseError(
                        "cannot read the wave period", file=path, line=ln, field="omega"
                    )
                val = positive(
                    to_float(m.group(1), path, ln, "omega"),
                    path,
                    ln,
                    "omega",
                    "wave period" if s.startswith("Wave period") else "wave frequency",
                )
                w = 2 * math.pi / val if s.startswith("Wave period") else val
            if w in o.lines:
                raise ParseError(
                    f"duplicate frequency {w:g} rad/s (first at line {o.lines[w]})",
                    file=path,
                    line=ln,
                    field="omega",
                )
            o.lines[w] = ln
            mode = None
            continue
        if "ADDED-MASS" in s:
            mode = "radiation"
            continue
        if s.startswith("DIFFRACTION EXCITING"):
            mode = "exciting"
            continue
        if s.startswith("HASKIND EXCITING"):
            mode = "haskind"
            continue
        if s.startswith("RESPONSE AMPLITUDE OPERATORS"):
            mode = "rao"
            continue
        if s.startswith("Wave Heading"):
            beta = numbers(s.split(":", 1)[1], path, ln, "headings")[0]
            continue
        tok = s.split()
        if mode is None or w is None or not tok[0].isdigit():
            if re.fullmatch(r"[A-Z][A-Z &-]{10,}", s) or (s[0].isalpha() and tok[0] != "I"):
                # another section (e.g. "SURGE, SWAY & YAW DRIFT FORCES (Momentum
                # Conservation)"): its rows must not land in the table above it
                mode = None
            elif mode is not None and w is not None and is_number(tok[0]):
                raise ParseError(
                    f"row index {tok[0]!r} is not a positive integer",
                    file=path,
                    line=ln,
                    field="added_mass" if mode == "radiation" else mode,
                )
            continue
        if mode == "radiation":
            if len(tok) < 3 or not tok[1].isdigit():
                if len(tok) >= 2 and is_number(tok[1]):
                    raise ParseError(
                        f"column index {tok[1]!r} is not a positive integer",
                        file=path,
                        line=ln,
                        field="added_mass",
                    )
                continue
            v = numbers(s, path, ln, "added_mass")
            regular = 0 < w < math.inf
            if len(v) != (4 if regular else 3):
                raise ParseError(
                    f"expected 'I J A{' B' if regular else ''}', found {len(v)} numbers",
                    file=path,
                    line=ln,
                    field="damping" if regular and len(v) == 3 else "added_mass",
                )
            ij = (int(v[0]), int(v[1]))
            mode_count(set(ij), path, "added_mass", line=ln)
            block = o.radiation.setdefault(w, {})
            if min(ij) < 1 or ij in block:
                raise ParseError(
                    f"DOF pair {ij} listed twice or invalid", file=path, line=ln, field="added_mass"
                )
            block[ij] = (v[2], v[3] if len(v) == 4 else 0.0)
        elif beta is not None:
            fld = "excitation" if mode != "rao" else "rao"
            v = numbers(s, path, ln, fld)
            if len(v) != 3:
                raise ParseError(
                    f"expected 'I Mod Pha', found {len(v)} numbers", file=path, line=ln, field=fld
                )
            target = {"exciting": o.exciting, "haskind": o.haskind, "rao": o.rao}[mode]
            i = int(v[0])
            mode_count({i}, path, fld, line=ln)
            block_x = target.setdefault(w, {})
            if i < 1 or (beta, i) in block_x:
                raise ParseError(
                    f"mode {i} at heading {beta:g} deg listed twice or invalid",
                    file=path,
                    line=ln,
                    field=fld,
                )
            block_x[(beta, i)] = v[1] * np.exp(1j * np.deg2rad(v[2]))
    if o.g is None or o.ulen is None:
        raise ParseError(
            "no 'Gravity: ... Length scale:' line (truncated listing?)",
            file=path,
            line=len(lines),
            field="ULEN",
        )
    _check_out_whole(o, lines, path)
    return o


_POTEN_ROW = re.compile(r"\s*-?\d+\.\d+\s+\d\d:\d\d:\d\d(\s|$)")


def _check_out_whole(o: _Out, lines: list[str], path: Path) -> None:
    """Check that the listing is whole: every period has every table the others have.

    The POTEN log ("Period  Time  RAD  DIFF") lists each period of the run once; the FORCE part
    prints one "Wave period" block per period. A listing cut between two blocks loses whole
    periods, one cut inside a block loses tables or rows of it: both raise.
    """
    assert o.lines is not None and o.radiation is not None
    start = next((k for k, t in enumerate(lines) if re.match(r"\s*Period\s+Time\s", t)), None)
    if start is not None:
        count = 0
        for t in lines[start + 1 :]:
            if not _POTEN_ROW.match(t):
                break
            count += 1
        if count and count != len(o.lines):
            raise ParseError(
                f"{len(o.lines)} 'Wave period' blocks, but the run's log lists "
                f"{count} periods (truncated listing?)",
                file=path,
                line=len(lines),
                field="omega",
            )
    regular = sorted((ln, w) for w, ln in o.lines.items() if 0 < w < math.inf)
    for name, table in (
        ("added_mass", o.radiation),
        ("excitation", o.exciting),
        ("haskind", o.haskind),
        ("rao", o.rao),
    ):
        if not table:
            continue
        keys = set().union(*(set(e) for w, e in table.items() if 0 < w < math.inf))
        for ln, w in regular:
            missing = sorted(keys - set(table.get(w, {})), key=str)
            if missing:
                raise ParseError(
                    f"the block of {2 * math.pi / w:.6g} s lacks "
                    f"{missing[0]} (and {len(missing) - 1} more entries) that "
                    "other periods list (truncated listing?)",
                    file=path,
                    line=ln,
                    field=name,
                )
    if o.radiation:
        special = [(ln, w) for w, ln in o.lines.items() if w == 0 or math.isinf(w)]
        for ln, w in special:
            if not o.radiation.get(w):
                raise ParseError(
                    "a zero/infinite-period block without its added mass (truncated listing?)",
                    file=path,
                    line=ln,
                    field="added_mass",
                )
    for b in range(len(o.bodies or [])):
        if o.hst and any((k + 6 * b, k + 6 * b) not in o.hst for k in (3, 4, 5)):
            raise ParseError(
                f"hydrostatic restoring of body {b + 1} incomplete (C(3,3), C(4,4), C(5,5) lines)",
                file=path,
                field="hydrostatics",
            )
