"""MoorDyn coupling (the ``[moordyn]`` extra): dynamic against quasi-static lines, errors.

Tolerances: MoorDyn's lumped-mass line of N segments represents the catenary's sag with an error
that falls as 1/N^2 (measured on this spread in slow surge: 0.9 to 1.1 % of the peak surge force
with 20 segments, 0.2 % with 40; the speed of a 200 s or 800 s offset changes it by under
0.1 %), so 20-segment lines are checked against the quasi-static catenary to 2 %.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("moordyn")

from closed_form import hull6, kernel  # noqa: E402

import fost  # noqa: E402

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
    return fost.Body(hd, moorings=moorings, kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.05)))


def test_dynamic_line_follows_the_quasi_static_catenary_in_slow_surge():
    """One chain, the body moved 2 m away from its anchor and back over 200 s from rest (peak
    speed 0.031 m/s): MoorDyn's fairlead force equals the quasi-static catenary's within 2 % of
    the peak (module docstring), and it is not the same model (differences above 0.01 %)."""
    line = _spread()[0]
    md = fost.MoorDyn.from_lines([line], DEPTH)
    t = np.arange(0.0, 200.0001, 0.1)
    x = np.zeros((t.size, 6))
    x[:, 0] = -1.0 * (1 - np.cos(2 * np.pi * t / 200.0))
    dyn = md.forced(t, x)
    k = np.arange(0, t.size, 25)
    qs = np.array([line.solve(x[i]).force for i in k])
    scale = np.abs(qs).max()
    err = np.abs(dyn[k, :3] - qs).max(axis=1) / scale
    assert err.max() < 0.02, err.max()
    assert err.max() > 1e-4
    # The tension rises by half over the motion, and MoorDyn follows it.
    tq = np.linalg.norm(qs, axis=1)
    assert tq.max() > 1.5 * tq.min()
    np.testing.assert_allclose(np.linalg.norm(dyn[k, :3], axis=1), tq, rtol=0.03)


def test_simulate_couples_moordyn_in_place_of_the_quasi_static_lines():
    """Free surge decay from 2 m (surge period 40 s) on the four chains, quasi-static and through
    MoorDyn: the same motion within 0.15 m (the lines' drag damps the dynamic run a little more;
    measured 0.14 m over 60 s) and the fairlead tensions within 8 % (measured 5.9 %: at the
    decay's peak speed of 0.3 m/s the lines' drag and inertia, about 12 kN per m/s of surge on
    one chain, add to the 1 % of the lumped-mass statics)."""
    lines = _spread()
    body = _body(lines)
    x0 = [2.0, 0, 0, 0, 0, 0]
    qs = fost.simulate(body, None, 30.0, 0.05, x0=x0, output_dt=0.5)
    md = fost.MoorDyn.from_body(body, depth=DEPTH)
    dyn = fost.simulate(body, None, 30.0, 0.05, x0=x0, output_dt=0.5, moordyn=md)
    assert "moordyn" in dyn.forces and "moordyn" not in qs.forces
    # The quasi-static lines are out of the run: their load is all in "moordyn".
    assert np.abs(dyn.forces["mooring"]).max() == 0
    # The initial loads (the lumped-mass statics, module docstring): 2 % of the largest
    # force, with the fairlead's 17.5 m lever arm for the moments.
    f0, q0 = dyn.forces["moordyn"][0, :6], qs.forces["mooring"][0, :6]
    tol = 0.02 * np.abs(q0[:3]).max()
    assert np.abs(f0[:3] - q0[:3]).max() < tol
    assert np.abs(f0[3:] - q0[3:]).max() < tol * 17.5
    assert np.abs(dyn.motion[:, 0] - qs.motion[:, 0]).max() < 0.15
    assert dyn.line_tensions.shape == qs.line_tensions.shape == (61, 4)
    np.testing.assert_allclose(dyn.line_tensions, qs.line_tensions, rtol=0.08)
    assert np.isnan(dyn.laid_lengths).all()
    np.testing.assert_array_equal(md.tensions, dyn.line_tensions)


def _user_file(tmp_path, body_coupled, dtm=0.0025, extra=""):
    """A MoorDyn file of the first chain of the spread, coupled by its point or by a body."""
    line = _spread()[0]
    w = line.weight_in_water
    d = np.sqrt(4 * w / (9.81 * np.pi * (7850 - 1025)))
    m = w / 9.81 + 1025 * np.pi * d**2 / 4
    fx, fy, fz = line.fairlead
    ax, ay, az = line.anchor
    bodies = (
        "---------------------- BODIES ------------------\n"
        "ID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG* I* Volume CdA* Ca*\n"
        "(#) (word) (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)\n"
        "1 coupled 0 0 0 0 0 0 0 0 0 0 0 0\n"
        if body_coupled
        else ""
    )
    fair = "Body1" if body_coupled else "Coupled"
    text = f"""--------------------- MoorDyn Input File ------------------------------------
user file
----------------------- LINE TYPES ------------------------------------------
TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx
(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)
chain {d} {m} {line.EA} -0.8 0 1.333 1.0 0.639 0.5
{bodies}---------------------- POINTS --------------------------------
ID Attachment X Y Z Mass Volume CdA Ca
(#) (-) (m) (m) (m) (kg) (m^3) (m^2) (-)
1 Fixed {ax} {ay} {az} 0 0 0 0
2 {fair} {fx} {fy} {fz} 0 0 0 0
---------------------- LINES --------------------------------------
ID LineType AttachA AttachB UnstrLen NumSegs Outputs
(#) (name) (#) (#) (m) (-) (-)
1 {extra or "chain"} 1 2 {line.length} 20 -
---------------------- OPTIONS -----------------------------------------
{dtm} dtM
{DEPTH} WtrDpth
1 ICgenDynamic
1 disableOutput
1 disableOutTime
------------------------- need this line -------------------------------------
"""
    p = tmp_path / ("body.dat" if body_coupled else "point.dat")
    p.write_text(text)
    return p


def test_a_coupled_body_and_a_coupled_point_give_the_same_loads(tmp_path):
    """The same line coupled through a MoorDyn body at the reference point (6 DOFs: force and
    moment from MoorDyn) and through its fairlead point (3 DOFs, moment taken by fost): the same
    generalised loads along a surge and yaw motion (a pure yaw is the same rotation in any Euler
    convention) to 0.5 % of the force, and 0.5 % of force x arm for the moments: MoorDyn's own
    two couplings differ by up to 0.35 % in surge alone (measured; identical at rest), while a
    wrong sign, arm or DOF order would be off by the whole load."""
    t = np.arange(0.0, 5.0001, 0.05)
    x = np.zeros((t.size, 6))
    x[:, 0] = 0.5 * np.sin(0.8 * t)
    x[:, 5] = 0.05 * np.sin(0.6 * t)
    by_body = fost.MoorDyn(_user_file(tmp_path, True))
    by_point = fost.MoorDyn(_user_file(tmp_path, False))
    assert by_body.dofs == 6 and by_point.dofs == 3
    a, b = by_body.forced(t, x), by_point.forced(t, x)
    f = np.abs(b[:, :3]).max()
    assert np.abs(a[:, :3] - b[:, :3]).max() < 5e-3 * f
    assert np.abs(a[:, 3:] - b[:, 3:]).max() < 5e-3 * f * 17.5
    # The yaw moment (64 kN m) is ten times the tolerance: a sign error would show.
    assert np.abs(b[:, 5]).max() > 0.05 * f * 17.5


def test_errors_name_the_file_and_say_what_is_wrong(tmp_path):
    with pytest.raises(fost.InputError, match="not found"):
        fost.MoorDyn(tmp_path / "missing.dat")
    body = _body(_spread())
    t = np.arange(0.0, 0.2001, 0.05)
    # Two coupled bodies for a hull of one.
    two = _user_file(tmp_path, True)
    text = two.read_text().replace(
        "1 coupled 0 0 0 0 0 0 0 0 0 0 0 0\n",
        "1 coupled 0 0 0 0 0 0 0 0 0 0 0 0\n2 coupled 50 0 0 0 0 0 0 0 0 0 0 0\n",
    )
    two.write_text(text)
    with pytest.raises(fost.InputError, match="couples 2 bodies; the body has 1"):
        fost.simulate(body, None, 1.0, 0.05, moordyn=fost.MoorDyn(two))
    # A file MoorDyn cannot read: the reason is MoorDyn's own line.
    bad = _user_file(tmp_path, False, extra="nosuchtype")
    with pytest.raises(fost.InputError, match="could not read .*point.dat.*nosuchtype"):
        fost.MoorDyn(bad).forced(t, np.zeros((t.size, 6)))
    # An internal step far too long to be stable: the initial state blows up.
    unstable = _user_file(tmp_path, False, dtm=0.05)
    with pytest.raises(fost.NumericalError, match="failed to initialise .*point.dat"):
        fost.MoorDyn(unstable).forced(t, np.zeros((t.size, 6)))
    # A built model's own internal step is checked against its stability limit.
    with pytest.raises(fost.InputError, match="internal step must be in"):
        fost.MoorDyn.from_lines(_spread(), DEPTH, dt=0.1)
    # A model built for another body's lines.
    other = fost.MoorDyn.from_body(_body(_spread(length=245.0)), depth=DEPTH)
    with pytest.raises(fost.InputError, match="another body's catenary lines"):
        fost.simulate(body, None, 1.0, 0.05, moordyn=other)
