//! Quasi-static elastic catenary mooring lines with seabed contact and seabed friction.
//!
//! A [`CatenaryLine`] hangs from a fairlead on a body to an anchor on a flat seabed (the
//! seabed is the horizontal plane through the anchor). In the vertical plane through both
//! ends, with `X` the horizontal and `Z` the vertical distance from the anchor to the fairlead,
//! `L` the unstretched length, `w` the weight in water per unit length, `EA` the axial
//! stiffness and `C_B` the seabed friction coefficient, the horizontal and vertical fairlead
//! tensions `H`, `V` solve the two equations of the elastic catenary (Jonkman 2007,
//! *Dynamics modeling and loads analysis of an offshore floating wind turbine*,
//! NREL/TP-500-41958, eqs. 2-1, 2-2 and, with seabed contact and friction, 2-3; the same
//! equations as MAP++ and MoorPy's `catenary`). With `V_A = V - w L` and
//! `T = sqrt(H^2 + V^2)`, `T_A = sqrt(H^2 + V_A^2)`:
//!
//! * no seabed contact (`V_A >= 0`, the anchor is pulled up: uplift),
//!   `X = H/w ln((V + T)/(V_A + T_A)) + H L/EA`,
//!   `Z = (T - T_A)/w + (V L - w L^2/2)/EA`;
//! * seabed contact (`V_A < 0`, laid length `L_B = L - V/w`),
//!   `X = L_B + H/w ln((V + T)/H) + H L/EA - C_B w/(2 EA) (L_B^2 - max(x_B, 0)^2)`
//!   with `x_B = L_B - H/(C_B w)` the point of the laid part where the tension reaches zero
//!   (the friction lowers the tension along the laid part by `C_B w` per metre),
//!   `Z = (T - H)/w + V^2/(2 EA w)`.
//!
//! (`asinh(V/H) = ln((V + T)/H)` is used for its stability; `T - T_A` and `T - H` are formed
//! as quotients without cancellation.) The anchor carries `H_A = H`, `V_A` without seabed
//! contact and `H_A = max(H - C_B w L_B, 0)`, `V_A = 0` with it.
//!
//! Limits handled without the equations: a fairlead on the seabed (`Z = 0`, the line wholly on
//! the seabed: tension from its stretch, with friction as MoorPy's profile 0); a line with
//! enough length to lie slack (`X <= L - L_h`, `L_h = 2 Z / (1 + sqrt(1 + 2 Z w / EA))` the
//! unstretched length hanging vertically from the fairlead to the seabed: `H = 0`,
//! `V = w L_h`); and a vertical line (`X = 0`) lifted off the seabed, stretched by
//! `V_A = EA (Z - L)/L - w L/2`.
//!
//! The equations are solved by Newton's method on (H, V) with the analytic Jacobian (the
//! compliance matrix, symmetric without friction), warm-started from the previous solution of
//! the same line with a first-order predictor (the previous stiffness times the change of
//! `X`, `Z`). At an RK stage the predictor is usually within 1e-5 of the solution, so one
//! evaluation and its Newton correction suffice: a correction is accepted without another
//! evaluation when it is below 1e-5 of the tensions (Newton's error is then of the order of
//! its square), and none is made when the residual already meets the tolerance; otherwise
//! Newton goes on from the corrected point until a correction is that small or the end
//! separation is within 1e-11 L (on the FOST's chain spread in a 3 m sea: 29 % of the
//! stages need no correction, 51 % one, 20 % two). The cold solves (no previous solution, a
//! closed-form limit, a design call) converge Newton to 1e-11 L. Without a previous
//! solution Newton starts from Peyrot and Goulois's values, and where it does not
//! converge a bracketed solve that cannot fail is used: for each `H` the vertical equation is
//! monotone in `V` and solved by safeguarded Newton, and the horizontal one is monotone in `H`
//! and solved likewise.

use super::geometry::{add_point_force, apply, M3, V3};

/// A quasi-static elastic catenary from a fairlead on a body to an anchor on the seabed.
#[derive(Debug, Clone, PartialEq)]
pub struct CatenaryLine {
    /// Index of the body (its DOFs are 6 body .. 6 body + 6).
    pub body: usize,
    /// Fairlead in body axes, relative to the body's reference point (m).
    pub fairlead: V3,
    /// Anchor in global axes (m); the seabed is the horizontal plane through it.
    pub anchor: V3,
    /// Unstretched length L (m).
    pub length: f64,
    /// Weight in water per unit length w (N/m, > 0).
    pub weight: f64,
    /// Axial stiffness EA (N, > 0).
    pub ea: f64,
    /// Seabed friction coefficient C_B (>= 0).
    pub friction: f64,
}

/// The previous solution of a line, from which the next solve starts.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Warm {
    valid: bool,
    x: f64,
    z: f64,
    h: f64,
    v: f64,
    /// dH/dX, dH/dZ, dV/dX, dV/dZ at (x, z).
    k: [[f64; 2]; 2],
}

/// The solution of the line in its vertical plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// Horizontal and vertical tension at the fairlead (N; V > 0 pulls the fairlead down).
    pub h: f64,
    pub v: f64,
    /// Horizontal and vertical tension at the anchor (N; `va > 0`: the anchor is pulled up).
    pub ha: f64,
    pub va: f64,
    /// Unstretched length lying on the seabed (m).
    pub laid: f64,
    /// Stiffness [[dH/dX, dH/dZ], [dV/dX, dV/dZ]] (N/m) of the fairlead tensions.
    pub stiffness: [[f64; 2]; 2],
    /// Newton corrections made (0 for the closed-form limits and for a warm predictor that
    /// meets the tolerance; an accepted small correction counts 1 although no evaluation
    /// follows it; the bracketed fallback adds 100).
    pub iterations: u32,
}

impl Solution {
    /// The line's reported state: fairlead and anchor tension, uplift, laid length.
    pub fn state(&self) -> LineState {
        LineState { tension: self.tension(), anchor_tension: self.anchor_tension(), uplift: self.va, laid: self.laid }
    }
    /// Fairlead tension sqrt(H^2 + V^2) (N).
    pub fn tension(&self) -> f64 {
        (self.h * self.h + self.v * self.v).sqrt()
    }
    /// Anchor tension sqrt(H_A^2 + V_A^2) (N).
    pub fn anchor_tension(&self) -> f64 {
        (self.ha * self.ha + self.va * self.va).sqrt()
    }
}

/// What a line reports at one stage: fairlead and anchor tension, the vertical force on the
/// anchor (> 0: uplift) and the laid length.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LineState {
    pub tension: f64,
    pub anchor_tension: f64,
    pub uplift: f64,
    pub laid: f64,
}

/// Line constants in the solver's form.
#[derive(Debug, Clone, Copy, Default)]
struct Params {
    l: f64,
    w: f64,
    ea: f64,
    cb: f64,
    /// 1 / w and 1 / EA.
    iw: f64,
    iea: f64,
}

/// Residual-free evaluation: the end separation (x, z) the tensions (h, v) give, the Jacobian
/// d(x, z)/d(h, v) (rows x, z; columns h, v), the anchor tensions and the laid length.
#[derive(Clone, Copy, Default)]
struct Eval {
    x: f64,
    z: f64,
    j: [[f64; 2]; 2],
    ha: f64,
    va: f64,
    laid: f64,
}

/// Anchor tensions and laid length of the fairlead tensions (h, v): (ha, va, laid).
#[inline]
fn ends(h: f64, v: f64, p: &Params) -> (f64, f64, f64) {
    let va = v - p.w * p.l;
    if va >= 0.0 {
        (h, va, 0.0)
    } else {
        let lb = -va / p.w;
        let ha = if p.cb > 0.0 { (h - p.cb * p.w * lb).max(0.0) } else { h };
        (ha, 0.0, lb)
    }
}

#[inline]
fn eval(h: f64, v: f64, p: &Params) -> Eval {
    // The same expressions as written in the module docs, with the reciprocals of w, EA and of
    // the repeated denominators formed once (a division costs several multiplications).
    let Params { l, w, cb, iw, iea, .. } = *p;
    let va = v - w * l;
    // Tensions of 1e-3 .. 1e9 N: no overflow, so the plain square root (hypot is slower).
    let t = (h * h + v * v).sqrt();
    if va >= 0.0 {
        // Suspended (Jonkman eqs. 2-1, 2-2).
        let ta = (h * h + va * va).sqrt();
        let lg = ((v + t) / (va + ta)).ln();
        let (s, itta) = (1.0 / (t + ta), 1.0 / (t * ta));
        let x = h * iw * lg + h * l * iea;
        let z = l * (v + va) * s + (v * l - 0.5 * w * l * l) * iea;
        // (1/t - 1/ta)/w = -L (v + va) / ((t + ta) t ta), and (v/t - va/ta)/w = q.
        let cross = -h * l * (v + va) * s * itta;
        let q = h * h * l * (v + va) / (v * ta + va * t) * itta;
        let j = [[lg * iw - q + l * iea, cross], [cross, q + l * iea]];
        Eval { x, z, j, ha: h, va, laid: 0.0 }
    } else {
        // Touching down (Jonkman eq. 2-3), laid length lb.
        let lb = -va * iw;
        // 1/h, 1/t and 1/(t + h) from one division (h t (t + h) is 1e-9 .. 1e27 for tensions
        // of 1e-3 .. 1e9 N: no overflow or underflow).
        let (th, tph) = (t * h, t + h);
        let r = 1.0 / (th * tph);
        let (it, ith) = (h * tph * r, th * r);
        let lg = ((v + t) * (t * tph * r)).ln();
        let mut x = lb + h * iw * lg + h * l * iea;
        let vv = v * v * iw;
        let z = vv * ith + 0.5 * vv * iea;
        let cross = -vv * it * ith;
        // dx/dv: d lb/dv = -1/w and d/dv [h/w ln((v + t)/h)] = h/(w t): (h/t - 1)/w = cross.
        let mut j = [[(lg - v * it) * iw + l * iea, cross], [cross, v * it * iw + v * iw * iea]];
        if cb > 0.0 {
            let xb = lb - h / (cb * w);
            if xb <= 0.0 {
                x -= cb * w * lb * lb * 0.5 * iea;
                j[0][1] += cb * lb * iea;
            } else {
                x -= (h * lb - h * h / (2.0 * cb * w)) * iea;
                j[0][0] -= xb * iea;
                j[0][1] += h * iw * iea;
            }
        }
        let (ha, _, _) = ends(h, v, p);
        Eval { x, z, j, ha, va: 0.0, laid: lb }
    }
}

/// Starting values of Peyrot and Goulois (1979) for the fairlead tensions of a line spanning
/// (x, z): lambda_0 = 0.2 for a taut line, else sqrt(3 ((L^2 - z^2)/x^2 - 1));
/// H = w x / (2 lambda_0), V = w (z / tanh(lambda_0) + L) / 2.
fn peyrot_guess(x: f64, z: f64, p: &Params) -> (f64, f64) {
    let (l, w) = (p.l, p.w);
    let lam = if l * l <= x * x + z * z { 0.2 } else { (3.0 * ((l * l - z * z) / (x * x) - 1.0)).sqrt().max(1e-6) };
    let h = (0.5 * w * x / lam).max(1e-9 * w * l);
    let v = (0.5 * w * (z / lam.tanh() + l)).max(1e-9 * w * l);
    (h, v)
}

/// Inverse of a 2 x 2 matrix (None when singular or not finite).
fn inv2(j: &[[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let id = 1.0 / det;
    Some([[j[1][1] * id, -j[0][1] * id], [-j[1][0] * id, j[0][0] * id]])
}

const MAX_NEWTON: u32 = 40;

/// A warm start's Newton correction is accepted without a second evaluation when it moves H
/// and V by at most this fraction: Newton's error is then of the order of the correction
/// squared (quadratic convergence), below 1e-10 of the tensions.
const ONE_STEP: f64 = 1e-5;

impl CatenaryLine {
    fn params(&self) -> Params {
        Params {
            l: self.length,
            w: self.weight,
            ea: self.ea,
            cb: self.friction,
            iw: 1.0 / self.weight,
            iea: 1.0 / self.ea,
        }
    }

    /// Convergence tolerance on the end separation (m).
    fn tol(&self) -> f64 {
        1e-11 * self.length
    }

    /// Solve the line for the anchor-to-fairlead separation `x` (horizontal, >= 0) and `z`
    /// (vertical, the fairlead's height above the seabed), starting from `warm` and leaving
    /// this solution in it. Non-finite input gives a non-finite solution (the integrator's
    /// finiteness check reports it).
    pub fn solve(&self, x: f64, z: f64, warm: &mut Warm) -> Solution {
        let p = self.params();
        if !(x.is_finite() && z.is_finite()) {
            let nan = f64::NAN;
            return Solution { h: nan, v: nan, ha: nan, va: nan, laid: nan, stiffness: [[nan; 2]; 2], iterations: 0 };
        }
        // A fairlead below the seabed (only in a diverging run) is taken as on it.
        let (x, z) = (x.max(0.0), z.max(0.0));
        // The RK stages' path: away from the closed-form limits, warm, and converged from the
        // predictor in one or two evaluations ([`CatenaryLine::iterate`]).
        match self.predict(x, z, warm, &p) {
            Some((h, v)) => self.finish_warm(x, z, h, v, eval(h, v, &p), warm, &p),
            None => self.solve_cold(x, z, warm, &p),
        }
    }

    /// The warm start's guess at (x, z): the previous solution plus the previous stiffness
    /// times the change of (X, Z), at least a fifth of the previous tensions; None without a
    /// previous solution or where (x, z) may be at a closed-form limit.
    #[inline]
    fn predict(&self, x: f64, z: f64, warm: &Warm, p: &Params) -> Option<(f64, f64)> {
        if !warm.valid || self.maybe_limit(x, z, p) {
            return None;
        }
        let (dx, dz) = (x - warm.x, z - warm.z);
        let h = warm.h + warm.k[0][0] * dx + warm.k[0][1] * dz;
        let v = warm.v + warm.k[1][0] * dx + warm.k[1][1] * dz;
        Some((if h > 0.2 * warm.h { h } else { 0.2 * warm.h }, if v > 0.2 * warm.v { v } else { 0.2 * warm.v }))
    }

    /// Newton from the predictor (h, v) with its evaluation `e`, or the cold solve where it
    /// does not converge; the solution is left in `warm`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn finish_warm(&self, x: f64, z: f64, h: f64, v: f64, e: Eval, warm: &mut Warm, p: &Params) -> Solution {
        match self.iterate_from(x, z, h, v, e, p, true) {
            Some(sol) => {
                *warm = Warm { valid: sol.h > 0.0 && sol.v > 0.0, x, z, h: sol.h, v: sol.v, k: sol.stiffness };
                sol
            }
            None => self.solve_cold(x, z, warm, p),
        }
    }

    /// [`CatenaryLine::solve`] at a closed-form limit, without a warm start or where the warm
    /// start failed to converge.
    #[inline(never)]
    fn solve_cold(&self, x: f64, z: f64, warm: &mut Warm, p: &Params) -> Solution {
        let sol = match self.limit(x, z, p) {
            Some(s) => s,
            None => {
                // Cold: Newton from Peyrot and Goulois's starting values (1979, *Analysis of
                // cable structures*, Computers & Structures 10, as MAP++ and MoorPy), then the
                // bracketed solve.
                let (h, v) = peyrot_guess(x, z, p);
                match self.newton(x, z, h, v, p) {
                    Some(s) => s,
                    None => {
                        let (h, v) = self.bracketed(x, z, p);
                        let mut s = self.newton(x, z, h, v, p).unwrap_or_else(|| self.finish(h, v, p, 0));
                        s.iterations += 100;
                        s
                    }
                }
            }
        };
        *warm = Warm { valid: sol.h > 0.0 && sol.v > 0.0, x, z, h: sol.h, v: sol.v, k: sol.stiffness };
        sol
    }

    /// Whether (x, z) may be at a closed-form limit (false: it is not). Not slack and not
    /// vertical, without the square root of L_h in [`CatenaryLine::limit`]: L_h >= z / (1 + z
    /// w / (2 EA)) >= z (1 - z w / (2 EA)), so x > L - z + z^2 w / (2 EA) is never slack
    /// (multiplied by EA > 0, so without a division).
    #[inline]
    fn maybe_limit(&self, x: f64, z: f64, p: &Params) -> bool {
        let Params { l, w, ea, .. } = *p;
        !(z > 1e-12 * l && x > 1e-12 * l && (x - l + z) * ea > 0.5 * z * z * w)
    }

    /// The closed-form limits: the line wholly on the seabed, slack (H = 0), vertical.
    fn limit(&self, x: f64, z: f64, p: &Params) -> Option<Solution> {
        let Params { l, w, ea, cb, .. } = *p;
        if !self.maybe_limit(x, z, p) {
            return None;
        }
        if z <= 1e-12 * l {
            // Wholly on the seabed (MoorPy's profile 0): tension from the stretch only.
            let (h, ha, k) = if x <= l {
                (0.0, 0.0, 0.0)
            } else if cb == 0.0 {
                let h = (x / l - 1.0) * ea;
                (h, h, ea / l)
            } else if 0.5 * l + ea / (cb * w) * (1.0 - x / l) <= 0.0 {
                // Friction along the whole line, tension at the anchor.
                let h = (x / l - 1.0) * ea + 0.5 * cb * w * l;
                (h, (h - cb * w * l).max(0.0), ea / l)
            } else {
                // The tension reaches zero on the seabed: x - L = H^2 / (2 EA C_B w).
                let h = (2.0 * ea * cb * w * (x - l)).sqrt();
                (h, 0.0, ea * cb * w / h)
            };
            return Some(Solution { h, v: 0.0, ha, va: 0.0, laid: l, stiffness: [[k, 0.0], [0.0, w]], iterations: 0 });
        }
        // Unstretched length hanging vertically from the fairlead to the seabed:
        // z = L_h + w L_h^2 / (2 EA).
        let lh = 2.0 * z / (1.0 + (1.0 + 2.0 * z * w / ea).sqrt());
        if lh <= l && x <= l - lh {
            let kz = w / (1.0 + 2.0 * z * w / ea).sqrt();
            return Some(Solution {
                h: 0.0,
                v: w * lh,
                ha: 0.0,
                va: 0.0,
                laid: l - lh,
                stiffness: [[0.0, 0.0], [0.0, kz]],
                iterations: 0,
            });
        }
        if x <= 1e-12 * l && lh > l {
            // Vertical and lifted off the seabed: z = L + (V_A L + w L^2 / 2) / EA.
            let va = ea * (z - l) / l - 0.5 * w * l;
            let v = va + w * l;
            // The horizontal stiffness is the limit h -> 0 of the suspended case's dH/dX:
            // 1 / (ln(V / V_A)/w + L/EA).
            let kx = if va > 0.0 { 1.0 / ((v / va).ln() / w + l / ea) } else { 0.0 };
            return Some(Solution {
                h: 0.0,
                v,
                ha: 0.0,
                va,
                laid: 0.0,
                stiffness: [[kx, 0.0], [0.0, ea / l]],
                iterations: 0,
            });
        }
        None
    }

    fn finish(&self, h: f64, v: f64, p: &Params, iterations: u32) -> Solution {
        let e = eval(h, v, p);
        let k = inv2(&e.j).unwrap_or([[0.0; 2]; 2]);
        Solution { h, v, ha: e.ha, va: e.va, laid: e.laid, stiffness: k, iterations }
    }

    /// Newton on (h, v) from a guess with h, v > 0; None when it does not converge.
    fn newton(&self, x: f64, z: f64, h: f64, v: f64, p: &Params) -> Option<Solution> {
        self.iterate(x, z, h, v, p, false)
    }

    /// Newton on (h, v) from a guess with h, v > 0, converged when the end separation is
    /// within [`CatenaryLine::tol`] of (x, z); with `small_step`, also when a correction moves
    /// H and V by at most [`ONE_STEP`] of themselves, which is then applied without another
    /// evaluation (Newton's error after it is of the order of its square). The warm start
    /// uses that: its predictor is usually within 1e-5, so one evaluation suffices, and where
    /// it is not the iteration goes on from the corrected point. The stiffness returned with
    /// an accepted step is the one at the point it was taken from (a relative difference of
    /// the step's size, below 1e-5; it serves the next predictor). None when it does not
    /// converge.
    #[inline]
    fn iterate(&self, x: f64, z: f64, h: f64, v: f64, p: &Params, small_step: bool) -> Option<Solution> {
        self.iterate_from(x, z, h, v, eval(h, v, p), p, small_step)
    }

    /// [`CatenaryLine::iterate`] with the evaluation at the guess already made.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn iterate_from(
        &self,
        x: f64,
        z: f64,
        mut h: f64,
        mut v: f64,
        first: Eval,
        p: &Params,
        small_step: bool,
    ) -> Option<Solution> {
        let tol = self.tol();
        let mut e = first;
        for it in 0..MAX_NEWTON {
            if it > 0 {
                e = eval(h, v, p);
            }
            let (rx, rz) = (e.x - x, e.z - z);
            let k = inv2(&e.j)?;
            if rx.abs() + rz.abs() <= tol {
                return Some(Solution { h, v, ha: e.ha, va: e.va, laid: e.laid, stiffness: k, iterations: it });
            }
            let dh = -(k[0][0] * rx + k[0][1] * rz);
            let dv = -(k[1][0] * rx + k[1][1] * rz);
            if small_step && dh.abs() <= ONE_STEP * h && dv.abs() <= ONE_STEP * v {
                let (h, v) = (h + dh, v + dv);
                let (ha, va, laid) = ends(h, v, p);
                return Some(Solution { h, v, ha, va, laid, stiffness: k, iterations: it + 1 });
            }
            // Keep h and v positive: at most 90 % of the way to zero.
            let mut a: f64 = 1.0;
            if dh < 0.0 {
                a = a.min(0.9 * h / -dh);
            }
            if dv < 0.0 {
                a = a.min(0.9 * v / -dv);
            }
            h += a * dh;
            v += a * dv;
            if !(h.is_finite() && v.is_finite()) {
                return None;
            }
        }
        None
    }

    /// V solving the vertical equation z(h, V) = z (monotone increasing in V, zero at V = 0),
    /// by Newton safeguarded with bisection.
    fn v_of_h(&self, h: f64, z: f64, p: &Params) -> f64 {
        let tol = self.tol();
        let (mut lo, mut hi) = (0.0, p.w * p.l + h);
        for _ in 0..200 {
            if eval(h, hi, p).z >= z {
                break;
            }
            lo = hi;
            hi *= 2.0;
        }
        let mut v = 0.5 * (lo + hi);
        for _ in 0..200 {
            let e = eval(h, v, p);
            let r = e.z - z;
            if r.abs() <= 0.01 * tol {
                break;
            }
            if r > 0.0 {
                hi = v;
            } else {
                lo = v;
            }
            let step = v - r / e.j[1][1];
            v = if step > lo && step < hi && e.j[1][1] > 0.0 { step } else { 0.5 * (lo + hi) };
            if hi - lo <= 1e-15 * hi {
                break;
            }
        }
        v
    }

    /// The bracketed solve: x(h, V(h)) = x by Newton safeguarded with bisection on h.
    fn bracketed(&self, x: f64, z: f64, p: &Params) -> (f64, f64) {
        let tol = self.tol();
        let (mut lo, mut hi) = (0.0, p.w * p.l);
        for _ in 0..200 {
            let v = self.v_of_h(hi, z, p);
            if eval(hi, v, p).x >= x {
                break;
            }
            lo = hi;
            hi *= 2.0;
        }
        let mut h = 0.5 * (lo + hi);
        let mut v = self.v_of_h(h, z, p);
        for _ in 0..300 {
            let e = eval(h, v, p);
            let r = e.x - x;
            if r.abs() <= 0.01 * tol {
                break;
            }
            if r > 0.0 {
                hi = h;
            } else {
                lo = h;
            }
            // dx/dh along z = const: the Schur complement of the Jacobian.
            let d = e.j[0][0] - e.j[0][1] * e.j[1][0] / e.j[1][1];
            let step = h - r / d;
            h = if step > lo && step < hi && d > 0.0 { step } else { 0.5 * (lo + hi) };
            v = self.v_of_h(h, z, p);
            if hi - lo <= 1e-15 * hi {
                break;
            }
        }
        (h, v)
    }

    /// The fairlead's global position with the body at coordinates `x6` and rotation `r`, and
    /// its arm about the displaced reference point.
    pub fn fairlead_position(&self, origin: V3, r: &M3, x6: &[f64]) -> (V3, V3) {
        let arm = apply(r, self.fairlead);
        ([origin[0] + x6[0] + arm[0], origin[1] + x6[1] + arm[1], origin[2] + x6[2] + arm[2]], arm)
    }

    /// Solve the line for the body state `x` and add its force on the body to `g` (n entries);
    /// `rots` holds each body's rotation ([`super::geometry::body_rotations`]).
    pub fn apply(&self, origins: &[V3], rots: &[M3], x: &[f64], warm: &mut Warm, g: &mut [f64]) -> LineState {
        let s = self.span(origins, rots, x);
        let sol = self.solve(s.x, s.z, warm);
        self.add_force(&s, &sol, g);
        sol.state()
    }

    /// The fairlead's arm and the anchor-to-fairlead spans at the body state `x`.
    #[inline]
    fn span(&self, origins: &[V3], rots: &[M3], x: &[f64]) -> Span {
        let b = 6 * self.body;
        let (pos, arm) = self.fairlead_position(origins[self.body], &rots[self.body], &x[b..b + 6]);
        let (dx, dy) = (self.anchor[0] - pos[0], self.anchor[1] - pos[1]);
        Span { arm, dx, dy, x: (dx * dx + dy * dy).sqrt(), z: pos[2] - self.anchor[2] }
    }

    /// Add the force of the solution `sol` at the span `s` on the line's body to `g`.
    #[inline]
    fn add_force(&self, s: &Span, sol: &Solution, g: &mut [f64]) {
        let b = 6 * self.body;
        // Horizontal force towards the anchor; H = 0 whenever the span is 0 (the limits).
        let (fx, fy) = if s.x > 0.0 {
            let hx = sol.h / s.x;
            (hx * s.dx, hx * s.dy)
        } else {
            (0.0, 0.0)
        };
        add_point_force(&mut g[b..b + 6], s.arm, [fx, fy, -sol.v]);
    }

    /// Add the line's linear stiffness -dg/dx (row-major, `n` x `n` with `n` = `x.len()`) at
    /// the hull state `x` to `k`: the analytic Jacobian of the force [`CatenaryLine::apply`]
    /// puts on its body, by the chain rule through the catenary's 2 x 2 stiffness (the
    /// inverse of the Jacobian d(X, Z)/d(H, V) of Jonkman's eqs. 2-1 to 2-3, [`Solution`]),
    /// the fairlead geometry and the rigid-body kinematics (the point stiffness as MoorPy's
    /// `Line.getStiffnessA` and Jonkman 2007, sec. 2.3, build it; derived here for fost's
    /// zyx rotations). With `e` the horizontal unit vector from the fairlead to the anchor, `X`
    /// and `Z` the horizontal and vertical spans, the force at the fairlead is
    /// `f = (H e, -V)`, and its stiffness with respect to the fairlead position p is
    ///
    /// `K_p = -df/dp = [[dH/dX e e^T + H/X (I - e e^T), -dH/dZ e], [-dV/dX e^T, dV/dZ]]`
    ///
    /// (dX/dp = -e, dZ/dp_z = 1, de/dp = -(I - e e^T)/X; for a vertical line X = 0, H = 0 and
    /// H/X -> dH/dX). With p = o + x_t + R(angles) a, J = dp/d(angles) = [dR/dphi a, dR/dtheta a,
    /// dR/dpsi a] and the arm r = R a, the generalised force g = (f, r x f) has
    ///
    /// `K6 = [[K_p, K_p J], [[r]x K_p, [r]x K_p J + [f]x J]]`.
    pub fn add_stiffness(&self, origins: &[V3], x: &[f64], k: &mut [f64]) {
        let n = x.len();
        let b = 6 * self.body;
        let x6 = &x[b..b + 6];
        let r = super::geometry::rotation(x6[3], x6[4], x6[5]);
        let (pos, arm) = self.fairlead_position(origins[self.body], &r, x6);
        let (dx, dy) = (self.anchor[0] - pos[0], self.anchor[1] - pos[1]);
        let xh = (dx * dx + dy * dy).sqrt();
        // A cold, converged solve: its stiffness is the inverse Jacobian at the solution.
        let s = self.solve(xh, pos[2] - self.anchor[2], &mut Warm::default());
        let kk = s.stiffness;
        let mut kp = [[0.0; 3]; 3];
        let f: V3;
        if xh > 1e-12 * self.length {
            let e = [dx / xh, dy / xh];
            let hx = s.h / xh;
            for i in 0..2 {
                for j in 0..2 {
                    let d = if i == j { 1.0 } else { 0.0 };
                    kp[i][j] = kk[0][0] * e[i] * e[j] + hx * (d - e[i] * e[j]);
                }
                kp[i][2] = -kk[0][1] * e[i];
                kp[2][i] = -kk[1][0] * e[i];
            }
            f = [s.h * e[0], s.h * e[1], -s.v];
        } else {
            kp[0][0] = kk[0][0];
            kp[1][1] = kk[0][0];
            f = [0.0, 0.0, -s.v];
        }
        kp[2][2] = kk[1][1];
        let dr = super::geometry::rotation_derivatives(x6[3], x6[4], x6[5]);
        // J[:, a] = dR/d(angle a) * fairlead.
        let mut jm = [[0.0; 3]; 3];
        for (a, d) in dr.iter().enumerate() {
            let c = apply(d, self.fairlead);
            for i in 0..3 {
                jm[i][a] = c[i];
            }
        }
        let skew = |v: V3| [[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]];
        let mul = |a: &M3, c: &M3| {
            let mut o = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    o[i][j] = a[i][0] * c[0][j] + a[i][1] * c[1][j] + a[i][2] * c[2][j];
                }
            }
            o
        };
        let kpj = mul(&kp, &jm);
        let rk = mul(&skew(arm), &kp);
        let rkj = mul(&skew(arm), &kpj);
        let fj = mul(&skew(f), &jm);
        for i in 0..3 {
            for j in 0..3 {
                k[(b + i) * n + b + j] += kp[i][j];
                k[(b + i) * n + b + 3 + j] += kpj[i][j];
                k[(b + 3 + i) * n + b + j] += rk[i][j];
                k[(b + 3 + i) * n + b + 3 + j] += rkj[i][j] + fj[i][j];
            }
        }
    }

    /// Distance fairlead-anchor with the body at its reference position.
    pub fn initial_distance(&self, origins: &[V3]) -> f64 {
        let o = origins[self.body];
        let d = [
            o[0] + self.fairlead[0] - self.anchor[0],
            o[1] + self.fairlead[1] - self.anchor[1],
            o[2] + self.fairlead[2] - self.anchor[2],
        ];
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    }
}

/// A line's fairlead arm about its body's displaced reference point, the horizontal vector
/// (dx, dy) from the fairlead to the anchor, and the spans x (horizontal) and z (vertical).
#[derive(Clone, Copy, Default)]
struct Span {
    arm: V3,
    dx: f64,
    dy: f64,
    x: f64,
    z: f64,
}

/// [`CatenaryLine::apply`] for every line, `warm[k]` the warm start of `lines[k]`, with the
/// states handed to `put(k, state)` when `report` (an output time; the tensions' square roots
/// are not formed otherwise): the same solutions and forces, formed four lines at a
/// time with each phase (spans, the predictors' evaluations, the Newton corrections and
/// forces) done for the four before the next, so that their independent square roots,
/// logarithms and divisions overlap in the processor instead of following one another.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn apply_all(
    lines: &[CatenaryLine],
    origins: &[V3],
    rots: &[M3],
    x: &[f64],
    warm: &mut [Warm],
    g: &mut [f64],
    report: bool,
    mut put: impl FnMut(usize, LineState),
) {
    const B: usize = 4;
    for (c, (group, warms)) in lines.chunks(B).zip(warm.chunks_mut(B)).enumerate() {
        // Plain arrays (no Option wrappers moved between the phases); `warm_ok[i]`: line i
        // takes the warm path with the predictor (h[i], v[i]) and its evaluation e[i].
        let mut spans = [Span::default(); B];
        let (mut h, mut v, mut warm_ok) = ([0.0; B], [0.0; B], [false; B]);
        let mut e = [Eval::default(); B];
        let mut ps = [Params::default(); B];
        for (i, ln) in group.iter().enumerate() {
            spans[i] = ln.span(origins, rots, x);
            ps[i] = ln.params();
        }
        for (i, ln) in group.iter().enumerate() {
            let (s, p) = (&spans[i], ps[i]);
            if s.x.is_finite() && s.z.is_finite() {
                if let Some((hp, vp)) = ln.predict(s.x.max(0.0), s.z.max(0.0), &warms[i], &p) {
                    (h[i], v[i], warm_ok[i]) = (hp, vp, true);
                }
            }
        }
        for i in 0..group.len() {
            if warm_ok[i] {
                e[i] = eval(h[i], v[i], &ps[i]);
            }
        }
        for (i, ln) in group.iter().enumerate() {
            let (s, p) = (&spans[i], ps[i]);
            let sol = if warm_ok[i] {
                ln.finish_warm(s.x.max(0.0), s.z.max(0.0), h[i], v[i], e[i], &mut warms[i], &p)
            } else {
                ln.solve(s.x, s.z, &mut warms[i])
            };
            ln.add_force(s, &sol, g);
            if report {
                put(c * B + i, sol.state());
            }
        }
    }
}

#[cfg(test)]
mod tests;
