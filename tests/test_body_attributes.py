"""A built Body's settable attributes: checked like the constructor's arguments, and every
result that depended on the old value (prepared systems, the fitted realisation, drift
tables) remade, so that a run after ``body.linear_damping = d`` equals a run of a body built
with ``linear_damping=d``, bit for bit. The other attributes are fixed; arrays are read-only."""

from __future__ import annotations

import numpy as np
import pytest
from closed_form import hull6, kernel, sampled_kernel
from ensemble_helpers import moored_hull6

import fost

WAVE = fost.RegularWave(0.2, 8.0)
T_K = np.arange(0, 60.0001, 0.05)


def _run(body, radiation="convolution"):
    return fost.simulate(body, WAVE, 60.0, 0.1, radiation=radiation).motion


def _kernel(terms):
    return sampled_kernel(T_K, kernel(terms, 6, T_K).values)


def _hull(**kw):
    hd, terms = hull6()
    return fost.Body(hd, kernel=_kernel(terms), **kw)


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("linear_damping", np.diag([1e5, 2e5, 3e5, 1e7, 1e7, 1e6])),
        ("quadratic_damping", [1e4, 1e4, 1e4, 0.0, 0.0, 0.0]),
        ("constant_force", [1e4, 0.0, 0.0, 0.0, 0.0, 0.0]),
        ("extra_stiffness", np.diag([1e5, 1e5, 0.0, 0.0, 0.0, 1e7])),
    ],
)
def test_a_changed_attribute_changes_the_next_run(name, value):
    body = moored_hull6()
    before = _run(body)  # prepares (and caches) the system with the old value
    setattr(body, name, value)
    after = _run(body)
    fresh = moored_hull6()
    setattr(fresh, name, value)  # a body that never ran with the old value
    assert np.array_equal(after, _run(fresh))
    assert not np.array_equal(after, before)


def test_the_constructor_and_the_setter_give_the_same_body():
    d = np.diag([1e5, 2e5, 3e5, 1e7, 1e7, 1e6])
    built, set_ = _hull(linear_damping=d, quadratic_damping=np.ones(6)), _hull()
    set_.linear_damping, set_.quadratic_damping = d, np.ones(6)
    assert np.array_equal(built.linear_damping, set_.linear_damping)
    assert np.array_equal(built.quadratic_damping, np.diag(np.ones(6)))
    assert np.array_equal(built.quadratic_damping, set_.quadratic_damping)
    assert np.array_equal(_run(built), _run(set_))


def test_a_fitted_realisation_is_refitted_and_a_given_one_kept():
    body = _hull()
    ss = body.state_space  # fitted, weighted by this body's response
    body.linear_damping = np.diag([1e5] * 6)
    assert body.state_space is not ss
    given = moored_hull6()
    ss = given.state_space
    given.linear_damping = np.diag([1e5] * 6)
    assert given.state_space is ss


def test_bad_values_are_errors_naming_the_attribute():
    body = moored_hull6()
    with pytest.raises(fost.InputError, match=r"quadratic_damping: shape \(5,\), expected"):
        body.quadratic_damping = np.ones(5)
    with pytest.raises(fost.InputError, match=r"mass: shape \(5, 5\), expected \(6, 6\)"):
        body.mass = np.eye(5)
    with pytest.raises(fost.InputError, match="mass: not positive definite"):
        body.mass = -np.eye(6)
    with pytest.raises(fost.InputError, match="linear_damping: non-finite"):
        body.linear_damping = np.full((6, 6), np.nan)
    with pytest.raises(fost.InputError, match="pair_tol: must be finite and >= 0"):
        body.pair_tol = -1.0
    with pytest.raises(fost.InputError, match="drift: expected 'auto', 'own' or 'file'"):
        body.drift = "mine"
    # a refused value leaves the old one
    assert body.quadratic_damping is None and body.mass.shape == (6, 6)


def test_fixed_attributes_and_edits_in_place_are_refused():
    d = np.diag([1e5] * 6)
    body = _hull(linear_damping=d)
    for name in ("hydro", "tanks", "mooring_lines", "mooring_matrix", "n"):
        with pytest.raises(fost.InputError, match=rf"Body\.{name}: fixed when the body is built"):
            setattr(body, name, None)
    with pytest.raises(ValueError, match="read-only"):
        body.linear_damping[0, 0] = 1.0
    # the caller's own array is not made read-only, and the body holds its own copy
    d[0, 0] = 2e5
    assert body.linear_damping[0, 0] == 1e5
    body.note = "my annotation"  # new attributes are the user's own
    assert body.note == "my annotation"


def test_mass_properties_are_dropped_with_a_new_mass():
    hd, terms = hull6()
    props = fost.MassProperties(float(hd.mass[0, 0]), inertia=np.diag(np.diag(hd.mass)[3:]))
    body = fost.Body(hd, props, hydrostatics=hd.hydrostatics, kernel=_kernel(terms))
    assert body.mass_properties is not None
    body.mass = 2 * body.mass
    assert body.mass_properties is None
