//! Wave-drift damping by Aranha's formula: the change of the mean drift force with a slow
//! velocity of the body, as a linear damping matrix for a given sea.
//!
//! A body moving slowly with velocity U along the direction of propagation beta of a regular
//! wave of frequency w meets the wave at a Doppler-shifted frequency and scatters it
//! differently; to first order in the Brard number tau = U w / g the mean drift force per unit
//! amplitude squared is (Aranha 1994, *A formula for 'wave damping' in the drift of a floating
//! body*, J. Fluid Mech. 275, pp. 147-155; deep water, the component of the velocity along the
//! waves)
//!
//! ```text
//! D_i(w; U) = D_i(w) - (U / g) w (4 D_i(w) + w dD_i/dw),     U = xdot cos beta + ydot sin beta,
//! ```
//!
//! the minus sign because a body moving *with* the waves meets them more slowly (a fully
//! reflecting wall: D = rho g / 2 per unit length gives D (1 - 4 tau), the classical result).
//! The derivative with respect to the heading that Aranha's formula carries for a velocity
//! *across* the waves is not included: the damping acts on the velocity component along the
//! waves only. In an irregular sea of components a_k (a_k^2 = 2 S(w_k) dw) the linearised
//! damping of DOF i (surge, sway and yaw of each body) against the body's surge and sway
//! velocity is
//!
//! ```text
//! b_i = sum_k a_k^2 (w_k / g) (4 D_i(w_k) + w_k D_i'(w_k)),   B_{i,x} = b_i cos beta,   B_{i,y} = b_i sin beta,
//! ```
//!
//! so that F_i = -B_{i,x} xdot - B_{i,y} ydot, the sum over components being the irregular-sea
//! form 2 int S(w) B(w) dw used for slowly moored bodies (e.g. DNV-RP-C205, wave drift
//! damping). D' is the derivative of the data's
//! D on its own frequency grid (second-order finite differences, exact for a quadratic D),
//! D and D' interpolated linearly to the components and zero outside the data.

use crate::error::{FostError, Result};
use ndarray::{Array1, Array2, ArrayView1, ArrayView2};

/// The horizontal DOFs of a body's six (surge, sway, yaw) that carry wave-drift damping.
const HORIZONTAL: [usize; 3] = [0, 1, 5];

/// dD/dw on a non-uniform grid: the three-point second-order formula inside and at both ends
/// (the formula of `numpy.gradient(..., edge_order=2)`), exact for quadratics.
fn derivative(x: ArrayView1<f64>, y: ArrayView1<f64>) -> Array1<f64> {
    let n = x.len();
    let mut d = Array1::zeros(n);
    if n == 2 {
        let s = (y[1] - y[0]) / (x[1] - x[0]);
        d.fill(s);
        return d;
    }
    // The derivative at x[at] of the parabola through points i0, i0 + 1, i0 + 2.
    let parabola = |i0: usize, at: usize| {
        let (x0, x1, x2) = (x[i0], x[i0 + 1], x[i0 + 2]);
        let (y0, y1, y2) = (y[i0], y[i0 + 1], y[i0 + 2]);
        let t = x[at];
        y0 * ((t - x1) + (t - x2)) / ((x0 - x1) * (x0 - x2))
            + y1 * ((t - x0) + (t - x2)) / ((x1 - x0) * (x1 - x2))
            + y2 * ((t - x0) + (t - x1)) / ((x2 - x0) * (x2 - x1))
    };
    d[0] = parabola(0, 0);
    for i in 1..n - 1 {
        d[i] = parabola(i - 1, i);
    }
    d[n - 1] = parabola(n - 3, n - 1);
    d
}

/// Linear interpolation of `y` on `x` at `t` (the bracket of [`super::drift`]'s QTF grid
/// lookup), zero outside [x[0], x[last]].
fn interp(x: ArrayView1<f64>, y: &[f64], t: f64) -> f64 {
    super::drift::cell(x, t).map_or(0.0, |(j, f)| y[j] * (1.0 - f) + y[(j + 1).min(y.len() - 1)] * f)
}

/// The wave-drift damping matrix (n, n) of the module docs for the mean drift coefficients
/// `drift` (n_omega, n; n = 6 per body) on `omega` at the heading `heading` (rad), in the sea
/// of components `a2` (amplitudes squared, m^2) at frequencies `w` (rad/s); `g` in m/s^2.
/// Rows surge, sway and yaw of each body; columns that body's surge and sway.
pub fn wave_drift_damping(
    omega: ArrayView1<f64>,
    drift: ArrayView2<f64>,
    w: ArrayView1<f64>,
    a2: ArrayView1<f64>,
    heading: f64,
    g: f64,
) -> Result<Array2<f64>> {
    crate::validate::frequencies("omega", omega)?;
    crate::validate::finite("drift", drift)?;
    let (nw, n) = drift.dim();
    if nw != omega.len() || nw < 2 {
        return Err(FostError::input("drift", format!("{nw} rows for {} frequencies (at least 2)", omega.len())));
    }
    if n == 0 || n % 6 != 0 {
        return Err(FostError::input("drift", format!("{n} DOFs: wave-drift damping needs 6 per body")));
    }
    if w.len() != a2.len() {
        return Err(FostError::input("a2", format!("{} amplitudes for {} frequencies", a2.len(), w.len())));
    }
    if w.iter().chain(a2.iter()).any(|x| !x.is_finite()) || a2.iter().any(|&x| x < 0.0) {
        return Err(FostError::input("a2", "component frequencies and amplitudes must be finite, a^2 >= 0"));
    }
    if !(g.is_finite() && g > 0.0 && heading.is_finite()) {
        return Err(FostError::input("g", format!("g = {g}, heading = {heading}: must be finite, g > 0")));
    }
    let mut out = Array2::zeros((n, n));
    let (c, s) = (heading.cos(), heading.sin());
    for body in 0..n / 6 {
        for &i in &HORIZONTAL {
            let col = drift.column(6 * body + i);
            if col.iter().all(|&x| x == 0.0) {
                continue;
            }
            let d: Vec<f64> = col.to_vec();
            let dd = derivative(omega, col).to_vec();
            let b: f64 = w
                .iter()
                .zip(a2.iter())
                .map(|(&wk, &ak)| ak * (wk / g) * (4.0 * interp(omega, &d, wk) + wk * interp(omega, &dd, wk)))
                .sum();
            out[[6 * body + i, 6 * body]] = b * c;
            out[[6 * body + i, 6 * body + 1]] = b * s;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derivative is exact for a quadratic on a non-uniform grid, ends included.
    #[test]
    fn derivative_is_exact_for_quadratics() {
        let x = Array1::from_iter((0..9).map(|i| 0.2 + 0.3 * i as f64 + 0.02 * (i * i) as f64));
        let y = x.mapv(|t| 3.0 * t * t - 2.0 * t + 1.0);
        let d = derivative(x.view(), y.view());
        for (t, dv) in x.iter().zip(d.iter()) {
            assert!((dv - (6.0 * t - 2.0)).abs() < 1e-12, "{t}: {dv}");
        }
    }

    /// A short-wave wall: D = rho g L / 2 constant gives B = sum a^2 4 w rho L / 2 (the
    /// classical 4 tau), along the waves; D linear in w gives the formula exactly (the
    /// interpolation and the derivative are exact), rows surge/sway/yaw, columns by heading.
    #[test]
    fn matrix_equals_the_formula() {
        let omega = Array1::linspace(0.1, 3.0, 30);
        let (rho, g, len) = (1025.0, 9.81, 35.0);
        let mut drift = Array2::zeros((30, 6));
        drift.column_mut(0).fill(0.5 * rho * g * len);
        let w = Array1::linspace(0.2, 2.0, 50);
        let a2 = w.mapv(|x| 0.01 * (-(x - 0.9f64).powi(2)).exp());
        let b = wave_drift_damping(omega.view(), drift.view(), w.view(), a2.view(), 0.0, g).unwrap();
        let want: f64 = w.iter().zip(a2.iter()).map(|(&wk, &ak)| ak * 4.0 * wk * 0.5 * rho * len).sum();
        assert!((b[[0, 0]] - want).abs() < 1e-12 * want);
        assert_eq!(b.iter().filter(|&&x| x != 0.0).count(), 1);
        // D linear in w, in sway and yaw, at 30 degrees.
        let mut lin = Array2::zeros((30, 12));
        for (k, &wk) in omega.iter().enumerate() {
            lin[[k, 7]] = 1e4 * (wk - 0.5);
            lin[[k, 11]] = -3e5 * wk;
        }
        let beta = 30f64.to_radians();
        let b = wave_drift_damping(omega.view(), lin.view(), w.view(), a2.view(), beta, g).unwrap();
        let f = |d: &dyn Fn(f64) -> f64, dd: f64| -> f64 {
            w.iter().zip(a2.iter()).map(|(&wk, &ak)| ak * (wk / g) * (4.0 * d(wk) + wk * dd)).sum()
        };
        let sway = f(&|x| 1e4 * (x - 0.5), 1e4);
        let yaw = f(&|x| -3e5 * x, -3e5);
        for (r, want) in [(7, sway), (11, yaw)] {
            assert!((b[[r, 6]] - want * beta.cos()).abs() < 1e-12 * want.abs());
            assert!((b[[r, 7]] - want * beta.sin()).abs() < 1e-12 * want.abs());
        }
        assert!(b.slice(ndarray::s![..6, ..]).iter().all(|&x| x == 0.0));
        // Components outside the data carry nothing.
        let far = Array1::from_vec(vec![5.0, 6.0]);
        let b = wave_drift_damping(omega.view(), drift.view(), far.view(), Array1::ones(2).view(), 0.0, g).unwrap();
        assert!(b.iter().all(|&x| x == 0.0));
    }

    #[test]
    fn bad_input_names_the_field() {
        let omega = Array1::linspace(0.1, 3.0, 5);
        let w = Array1::linspace(0.2, 2.0, 4);
        let a2 = Array1::ones(4);
        let err = |d: Array2<f64>, a: &Array1<f64>| {
            wave_drift_damping(omega.view(), d.view(), w.view(), a.view(), 0.0, 9.81).unwrap_err().to_string()
        };
        assert!(err(Array2::zeros((5, 4)), &a2).contains("6 per body"));
        assert!(err(Array2::zeros((4, 6)), &a2).contains("drift"));
        assert!(err(Array2::zeros((5, 6)), &Array1::ones(3)).contains("a2"));
        assert!(err(Array2::zeros((5, 6)), &Array1::from_elem(4, -1.0)).contains("a2"));
    }
}
