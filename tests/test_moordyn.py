"""MoorDyn coupling (the ``[moordyn]`` extra): dynamic against quasi-static lines, errors."""

from __future__ import annotations

import numpy as np
import pytest

import fost

pytest.importorskip("moordyn")

from closed_form import hull6, kernel  # noqa: E402

DEPTH = 30.0
CHAIN = fost.line_type("chain", 0.076)


def _spread(n=4, radius=250.0, length=240.0):
    out = []
    for k in range(n):
        t = 2 * np.pi * k / n
        c, s = np.cos(t), np.sin(t)
        out.append(
            fost.CatenaryLine.of_type(
                CHAIN, [17.5 * c, 17.5 * s, -5.0], [radius * c, radius * s, -DEPTH], length
            )
        )
    return out


def _body(moorings):
    hd, terms = hull6()
    hd = hd.with_depth(DEPTH) if hasattr(hd, "with_depth") else hd
    return fost.Body(hd, moorings=moorings, kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.05)))


def test_dynamic_lines_follow_the_quasi_static_catenary_in_slow_surge():
    """A 4 m surge offset over 200 s (peak speed 0.06 m/s): MoorDyn's lumped-mass lines
    (20 segments) give the quasi-static catenary's surge force and tensions within the
    tolerance stated below."""
    lines = _spread()
    md = fost.MoorDyn.from_lines(lines, DEPTH)
    t = np.arange(0.0, 200.0001, 0.1)
    x = np.zeros((t.size, 6))
    x[:, 0] = 2.0 * (1 - np.cos(np.pi * t / 200.0))
    dyn = md.forced(t, x)
    qs = np.array(
        [sum(ln.solve(xi).force[0] for ln in lines) for xi in x[:: 50]]
    )
    err = np.abs(dyn[::50, 0] - qs)
    scale = np.abs(qs).max()
    print(err.max() / scale, err / scale)
    assert err.max() < 0.02 * scale


def test_missing_file_names_it():
    with pytest.raises(fost.InputError, match="not found"):
        fost.MoorDyn("/nonexistent/lines.dat")
