//! Rigid-body kinematics of points fixed on a body (moorings, connectors).
//!
//! A body's six coordinates are the translation of its reference point and the roll, pitch, yaw
//! angles (phi, theta, psi). Body-fixed vectors rotate with R = Rz(psi) Ry(theta) Rx(phi)
//! (Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2011, eq. 2.18,
//! zyx convention), which is exact for finite rotations. Velocities of points use the
//! small-angle angular velocity omega = (phi', theta', psi'), consistent with linear seakeeping,
//! and moments are taken about the body's displaced reference point in the global frame.

use super::trig::{sin_cos, sin_cos3};

/// 3-vector.
pub type V3 = [f64; 3];

/// 3 x 3 matrix, rows.
pub type M3 = [[f64; 3]; 3];

/// Rotation matrix R = Rz(psi) Ry(theta) Rx(phi) (sines and cosines from `super::trig::sin_cos`, within
/// one ulp of the standard library's, inlined).
#[inline(always)]
pub fn rotation(phi: f64, theta: f64, psi: f64) -> M3 {
    let ([sf, st, sp], [cf, ct, cp]) = sin_cos3([phi, theta, psi]);
    [
        [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
        [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
        [-st, ct * sf, ct * cf],
    ]
}

/// The derivatives dR/dphi, dR/dtheta, dR/dpsi of [`rotation`] (the product rule on
/// R = Rz(psi) Ry(theta) Rx(phi)).
pub fn rotation_derivatives(phi: f64, theta: f64, psi: f64) -> [M3; 3] {
    let (sf, cf) = sin_cos(phi);
    let (st, ct) = sin_cos(theta);
    let (sp, cp) = sin_cos(psi);
    let rx = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]];
    let ry = [[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]];
    let rz = [[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]];
    let drx = [[0.0; 3], [0.0, -sf, -cf], [0.0, cf, -sf]];
    let dry = [[-st, 0.0, ct], [0.0; 3], [-ct, 0.0, -st]];
    let drz = [[-sp, -cp, 0.0], [cp, -sp, 0.0], [0.0; 3]];
    let mul = |a: &M3, b: &M3| {
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
            }
        }
        c
    };
    [mul(&mul(&rz, &ry), &drx), mul(&mul(&rz, &dry), &rx), mul(&mul(&drz, &ry), &rx)]
}

/// R p.
pub fn apply(r: &M3, p: V3) -> V3 {
    [
        r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2],
        r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2],
        r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2],
    ]
}

/// Rotation matrix R = Rz(psi) Ry(theta) Rx(phi) applied to `p`.
pub fn rotate(phi: f64, theta: f64, psi: f64, p: V3) -> V3 {
    apply(&rotation(phi, theta, psi), p)
}

/// The rotation of each body (6 coordinates per body in `x`), formed once per stage and shared
/// by all the points on that body (inlined into the integrator's stage, so that it is compiled
/// for the processor features the stage is).
#[inline(always)]
pub fn body_rotations(x: &[f64], out: &mut [M3]) {
    for (b, r) in out.iter_mut().enumerate() {
        *r = rotation(x[6 * b + 3], x[6 * b + 4], x[6 * b + 5]);
    }
}

/// [`body_rotations`] of every body in the hull coordinates `x` (6 per body), allocated.
pub fn rotations(x: &[f64]) -> Vec<M3> {
    let mut r = vec![[[0.0; 3]; 3]; x.len() / 6];
    body_rotations(x, &mut r);
    r
}

/// Cross product a x b.
pub fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Position, arm (R p) and velocity of the body-fixed point `p` (relative to the reference
/// point `origin`) of a body with coordinates `x6`, velocities `v6` and rotation `r` (that of
/// `x6`, see [`rotation`]).
pub fn point(origin: V3, r: &M3, x6: &[f64], v6: &[f64], p: V3) -> (V3, V3, V3) {
    let arm = apply(r, p);
    let pos = [origin[0] + x6[0] + arm[0], origin[1] + x6[1] + arm[1], origin[2] + x6[2] + arm[2]];
    let w = cross([v6[3], v6[4], v6[5]], arm);
    let vel = [v6[0] + w[0], v6[1] + w[1], v6[2] + w[2]];
    (pos, arm, vel)
}

/// Add the force `f` acting at the point with arm `arm` to the six generalised forces `g6`.
pub fn add_point_force(g6: &mut [f64], arm: V3, f: V3) {
    let m = cross(arm, f);
    for d in 0..3 {
        g6[d] += f[d];
        g6[3 + d] += m[d];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_orthogonal_and_small_angle_is_cross_product() {
        let p = [1.0, 2.0, -3.0];
        let q = rotate(0.3, -0.7, 1.1, p);
        let n = |a: V3| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        assert!((n(p) - n(q)).abs() < 1e-14);
        let e = 1e-7;
        let r = rotate(e, 2.0 * e, -e, p);
        let c = cross([e, 2.0 * e, -e], p);
        for d in 0..3 {
            assert!((r[d] - p[d] - c[d]).abs() < 1e-13);
        }
        // Pure yaw of 90 degrees turns x into y.
        let y = rotate(0.0, 0.0, std::f64::consts::FRAC_PI_2, [1.0, 0.0, 0.0]);
        assert!((y[0]).abs() < 1e-15 && (y[1] - 1.0).abs() < 1e-15);
    }
}
