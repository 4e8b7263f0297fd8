//! Moorings and connectors: geometrically exact linear springs (and dampers) between points.
//!
//! A mooring [`Spring`] joins a fairlead on a body to a fixed anchor; its tension is
//! T = k (L - L0) with L the current fairlead-anchor distance, and L0 = L(x = 0) - T0 / k so
//! that the line carries its pretension T0 at the reference position (thesis section 4.2: four
//! springs of 1e5 N/m with 1000 N pretension). A [`Connector`] joins a point on one body to a
//! point on another body (or to a fixed point) with T = k (L - L0) + c L'. Both act along the
//! current line between the points, so they are exact for finite motions
//! (the rotation of body points is exact, see [`super::geometry`]).

use super::catenary::{apply_all, CatenaryLine, LineState, Warm};
use super::geometry::{add_point_force, apply, point, rotations, M3, V3};

/// A linear mooring line from a fairlead on a body to an anchor.
#[derive(Debug, Clone, PartialEq)]
pub struct Spring {
    /// Index of the body (its DOFs are 6 body .. 6 body + 6).
    pub body: usize,
    /// Fairlead in body axes, relative to the body's reference point (m).
    pub fairlead: V3,
    /// Anchor in global axes (m).
    pub anchor: V3,
    /// Axial stiffness k (N/m).
    pub stiffness: f64,
    /// Unstretched length L0 (m).
    pub rest_length: f64,
    /// A slack line carries no compression (T = max(T, 0)).
    pub tension_only: bool,
}

/// A linear spring and damper between a point on one body and a point on another (or fixed).
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    /// First body and its point in body axes (m).
    pub body_a: usize,
    pub point_a: V3,
    /// Second body and its point in body axes; `None`: `point_b` is a fixed point in global axes.
    pub body_b: Option<usize>,
    pub point_b: V3,
    /// Axial stiffness (N/m), damping (N s/m) and unstretched length (m).
    pub stiffness: f64,
    pub damping: f64,
    pub rest_length: f64,
}

fn dist(a: V3, b: V3) -> (f64, V3) {
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    (l, d)
}

impl Spring {
    /// Tension (N) and add the line's generalised force on its body to `g` (n entries); `rots`
    /// holds each body's rotation at `x` ([`super::geometry::body_rotations`]).
    pub fn apply(&self, origins: &[V3], rots: &[M3], x: &[f64], g: &mut [f64]) -> f64 {
        self.state(origins, rots, x, g).tension
    }

    /// [`Spring::apply`] with the line's state: a straight line carries its tension to the
    /// anchor, lifts it by the vertical component T (z_f - z_a) / L, and lays nothing.
    pub fn state(&self, origins: &[V3], rots: &[M3], x: &[f64], g: &mut [f64]) -> LineState {
        let b = 6 * self.body;
        // The fairlead's position only (a spring needs no point velocity).
        let (o, x6) = (origins[self.body], &x[b..b + 6]);
        let arm = apply(&rots[self.body], self.fairlead);
        let pos = [o[0] + x6[0] + arm[0], o[1] + x6[1] + arm[1], o[2] + x6[2] + arm[2]];
        let (l, d) = dist(pos, self.anchor);
        let mut t = self.stiffness * (l - self.rest_length);
        if self.tension_only && t < 0.0 {
            t = 0.0;
        }
        let mut uplift = 0.0;
        if l > 0.0 {
            let tl = t / l;
            let f = [tl * d[0], tl * d[1], tl * d[2]];
            add_point_force(&mut g[b..b + 6], arm, f);
            uplift = -f[2];
        }
        LineState { tension: t, anchor_tension: t, uplift, laid: 0.0 }
    }

    /// Distance fairlead-anchor with the body at its reference position.
    pub fn initial_length(&self, origins: &[V3]) -> f64 {
        let o = origins[self.body];
        let p = [o[0] + self.fairlead[0], o[1] + self.fairlead[1], o[2] + self.fairlead[2]];
        dist(p, self.anchor).0
    }
}

impl Connector {
    /// Tension (N) and add the connector's generalised forces on both bodies to `g`; `rots` as
    /// in [`Spring::apply`].
    pub fn apply(&self, origins: &[V3], rots: &[M3], x: &[f64], v: &[f64], g: &mut [f64]) -> f64 {
        let a = 6 * self.body_a;
        let (pa, arm_a, va) = point(origins[self.body_a], &rots[self.body_a], &x[a..a + 6], &v[a..a + 6], self.point_a);
        let (pb, arm_b, vb) = match self.body_b {
            Some(bb) => point(origins[bb], &rots[bb], &x[6 * bb..6 * bb + 6], &v[6 * bb..6 * bb + 6], self.point_b),
            None => (self.point_b, [0.0; 3], [0.0; 3]),
        };
        let (l, d) = dist(pa, pb);
        if l <= 0.0 {
            return 0.0;
        }
        let il = 1.0 / l;
        let e = [d[0] * il, d[1] * il, d[2] * il];
        let rate = e[0] * (vb[0] - va[0]) + e[1] * (vb[1] - va[1]) + e[2] * (vb[2] - va[2]);
        let t = self.stiffness * (l - self.rest_length) + self.damping * rate;
        let f = [t * e[0], t * e[1], t * e[2]];
        add_point_force(&mut g[a..a + 6], arm_a, f);
        if let Some(bb) = self.body_b {
            add_point_force(&mut g[6 * bb..6 * bb + 6], arm_b, [-f[0], -f[1], -f[2]]);
        }
        t
    }

    /// Distance between the two points with the bodies at their reference positions.
    pub fn initial_length(&self, origins: &[V3]) -> f64 {
        let (z, eye) = ([0.0; 6], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        let (pa, _, _) = point(origins[self.body_a], &eye, &z, &z, self.point_a);
        let pb = match self.body_b {
            Some(bb) => point(origins[bb], &eye, &z, &z, self.point_b).0,
            None => self.point_b,
        };
        dist(pa, pb).0
    }
}

/// The per-run state and per-stage output of a system's mooring lines: springs first, then
/// catenaries (each catenary's previous solution, the warm start of its next solve).
#[derive(Debug, Clone)]
pub struct LineOutputs {
    /// Fairlead tension, anchor tension, vertical force on the anchor (> 0: uplift), laid
    /// length, per line (N, N, N, m).
    pub tension: Vec<f64>,
    pub anchor_tension: Vec<f64>,
    pub uplift: Vec<f64>,
    pub laid: Vec<f64>,
    warm: Vec<Warm>,
}

impl LineOutputs {
    /// Room for `springs` springs and `catenaries` catenary lines.
    pub fn new(springs: usize, catenaries: usize) -> Self {
        let n = springs + catenaries;
        LineOutputs {
            tension: vec![0.0; n],
            anchor_tension: vec![0.0; n],
            uplift: vec![0.0; n],
            laid: vec![0.0; n],
            warm: vec![Warm::default(); catenaries],
        }
    }
}

/// Add the forces of every mooring line at the body state `x` to `g` and, with `report`, leave
/// the lines' states in `out` (springs first, then catenaries; without it only the catenaries'
/// warm starts are updated); `rots` holds each body's rotation. Inlined into the integrator's
/// stage, so that it is compiled for the processor features the stage is (AVX2).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn apply_lines(
    springs: &[Spring],
    catenaries: &[CatenaryLine],
    origins: &[V3],
    rots: &[M3],
    x: &[f64],
    out: &mut LineOutputs,
    g: &mut [f64],
    report: bool,
) {
    let ns = springs.len();
    apply_springs(springs, origins, rots, x, g, |k, st| {
        if report {
            out.put(k, st)
        }
    });
    let mut warm = std::mem::take(&mut out.warm);
    apply_all(catenaries, origins, rots, x, &mut warm, g, report, |k, st| out.put(ns + k, st));
    out.warm = warm;
}

/// [`Spring::state`] of every spring, handed to `put(k, state)`, four springs at a time: the
/// arms and the spans first, then the four lengths' square roots and tensions' divisions side
/// by side (independent, so they overlap instead of following one another, and vectorise
/// where the target has the lanes), then the forces added to `g` in the springs' order. The
/// same operations per spring, so the same forces and states bit for bit. Inlined (through
/// [`apply_lines`]) into the integrator's stage, which is compiled with AVX2 where the
/// processor has it: the four square roots and divisions in one instruction each.
#[inline(always)]
pub fn apply_springs(
    springs: &[Spring],
    origins: &[V3],
    rots: &[M3],
    x: &[f64],
    g: &mut [f64],
    mut put: impl FnMut(usize, LineState),
) {
    const B: usize = 4;
    for (c, group) in springs.chunks(B).enumerate() {
        let (mut arm, mut d) = ([[0.0; 3]; B], [[0.0; 3]; B]);
        // Unused lanes: unit length, zero tension.
        let (mut l2, mut k, mut l0) = ([1.0; B], [0.0; B], [1.0; B]);
        for (i, s) in group.iter().enumerate() {
            let (o, x6) = (origins[s.body], &x[6 * s.body..6 * s.body + 6]);
            arm[i] = apply(&rots[s.body], s.fairlead);
            let pos = [o[0] + x6[0] + arm[i][0], o[1] + x6[1] + arm[i][1], o[2] + x6[2] + arm[i][2]];
            d[i] = [s.anchor[0] - pos[0], s.anchor[1] - pos[1], s.anchor[2] - pos[2]];
            l2[i] = d[i][0] * d[i][0] + d[i][1] * d[i][1] + d[i][2] * d[i][2];
            (k[i], l0[i]) = (s.stiffness, s.rest_length);
        }
        let l: [f64; B] = std::array::from_fn(|i| l2[i].sqrt());
        let mut t: [f64; B] = std::array::from_fn(|i| k[i] * (l[i] - l0[i]));
        for (i, s) in group.iter().enumerate() {
            if s.tension_only && t[i] < 0.0 {
                t[i] = 0.0;
            }
        }
        let tl: [f64; B] = std::array::from_fn(|i| t[i] / l[i]);
        for (i, s) in group.iter().enumerate() {
            let mut uplift = 0.0;
            if l[i] > 0.0 {
                let f = [tl[i] * d[i][0], tl[i] * d[i][1], tl[i] * d[i][2]];
                add_point_force(&mut g[6 * s.body..6 * s.body + 6], arm[i], f);
                uplift = -f[2];
            }
            put(c * B + i, LineState { tension: t[i], anchor_tension: t[i], uplift, laid: 0.0 });
        }
    }
}

impl LineOutputs {
    #[inline]
    fn put(&mut self, k: usize, st: LineState) {
        self.tension[k] = st.tension;
        self.anchor_tension[k] = st.anchor_tension;
        self.uplift[k] = st.uplift;
        self.laid[k] = st.laid;
    }
}

/// Why a catenary line is malformed (the system names it), or Ok.
pub fn check_catenary(c: &CatenaryLine, n_bodies: usize) -> std::result::Result<(), String> {
    if c.body >= n_bodies {
        return Err(format!("body index {} out of range ({n_bodies} bodies)", c.body));
    }
    for (name, v) in [("length", c.length), ("weight_in_water", c.weight), ("EA", c.ea)] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(format!("{name} must be finite and > 0, got {v}"));
        }
    }
    if !(c.friction >= 0.0 && c.friction.is_finite()) {
        return Err(format!("seabed_friction must be finite and >= 0, got {}", c.friction));
    }
    if c.fairlead.iter().chain(&c.anchor).any(|v| !v.is_finite()) {
        return Err("fairlead and anchor must be finite".into());
    }
    Ok(())
}

/// Generalised force (n) of all the mooring lines at the body state `x` (cold solves).
pub fn lines_force(
    springs: &[Spring],
    catenaries: &[CatenaryLine],
    origins: &[V3],
    x: &[f64],
    out: &mut LineOutputs,
) -> Vec<f64> {
    let mut g = vec![0.0; x.len()];
    apply_lines(springs, catenaries, origins, &rotations(x), x, out, &mut g, true);
    g
}

/// Linear stiffness -dF/dx (n x n, row-major) of springs and catenaries about the body state
/// `x0` (n): the catenaries' analytic Jacobian ([`CatenaryLine::add_stiffness`]) and the
/// springs' central differences ([`lines_stiffness_central`]).
pub fn lines_stiffness(springs: &[Spring], catenaries: &[CatenaryLine], origins: &[V3], x0: &[f64]) -> Vec<f64> {
    let mut k = if springs.is_empty() {
        vec![0.0; x0.len() * x0.len()]
    } else {
        lines_stiffness_central(springs, &[], origins, x0)
    };
    for c in catenaries {
        c.add_stiffness(origins, x0, &mut k);
    }
    k
}

/// [`lines_stiffness`] by central differences of the exact force (step 1e-5 of the longest
/// line, 1e-5 rad in rotation; the catenaries are solved to 1e-11 of their length, so the
/// difference quotient carries a relative error below 1e-6; the truncation error is
/// O(step^2)).
pub fn lines_stiffness_central(
    springs: &[Spring],
    catenaries: &[CatenaryLine],
    origins: &[V3],
    x0: &[f64],
) -> Vec<f64> {
    let n = x0.len();
    let scale = springs
        .iter()
        .map(|s| s.initial_length(origins))
        .chain(catenaries.iter().map(|c| c.length.max(c.initial_distance(origins))))
        .fold(1.0_f64, f64::max);
    let h = 1e-5 * scale;
    let mut k = vec![0.0; n * n];
    let mut x = x0.to_vec();
    let mut out = LineOutputs::new(springs.len(), catenaries.len());
    for j in 0..n {
        let hj = if j % 6 >= 3 { h / scale } else { h };
        x[j] = x0[j] + hj;
        let gp = lines_force(springs, catenaries, origins, &x, &mut out);
        x[j] = x0[j] - hj;
        let gm = lines_force(springs, catenaries, origins, &x, &mut out);
        x[j] = x0[j];
        for i in 0..n {
            k[i * n + j] = -(gp[i] - gm[i]) / (2.0 * hj);
        }
    }
    k
}

/// Linear stiffness -dF/dx (n x n, row-major) of a set of springs at x = 0, by central
/// differences of the exact force (relative step 1e-6 of the line lengths); the frequency-domain
/// RAO uses it so that it linearises the same model the time domain integrates.
pub fn linear_stiffness(springs: &[Spring], origins: &[V3], n: usize) -> Vec<f64> {
    let scale = springs.iter().map(|s| s.initial_length(origins)).fold(1.0_f64, f64::max);
    let h = 1e-6 * scale;
    let mut k = vec![0.0; n * n];
    let mut x = vec![0.0; n];
    let mut gp = vec![0.0; n];
    let mut gm = vec![0.0; n];
    for j in 0..n {
        // Rotations are stepped by h / scale radians so the lever arms see the same displacement.
        let hj = if j % 6 >= 3 { h / scale } else { h };
        gp.iter_mut().for_each(|g| *g = 0.0);
        gm.iter_mut().for_each(|g| *g = 0.0);
        x[j] = hj;
        let r = rotations(&x);
        for s in springs {
            s.apply(origins, &r, &x, &mut gp);
        }
        x[j] = -hj;
        let r = rotations(&x);
        for s in springs {
            s.apply(origins, &r, &x, &mut gm);
        }
        x[j] = 0.0;
        for i in 0..n {
            k[i * n + j] = -(gp[i] - gm[i]) / (2.0 * hj);
        }
    }
    k
}

/// Linear stiffness K = -dF/dx and damping D = -dF/dv (n x n, row-major) of a set of
/// connectors at x = v = 0, by central differences of the exact force (as [`linear_stiffness`]).
pub fn connector_linearisation(connectors: &[Connector], origins: &[V3], n: usize) -> (Vec<f64>, Vec<f64>) {
    let scale = connectors.iter().map(|c| c.initial_length(origins)).fold(1.0_f64, f64::max);
    let h = 1e-6 * scale;
    let (mut k, mut d) = (vec![0.0; n * n], vec![0.0; n * n]);
    let mut x = vec![0.0; n];
    let mut v = vec![0.0; n];
    let (mut gp, mut gm) = (vec![0.0; n], vec![0.0; n]);
    for (target, by_velocity) in [(&mut k, false), (&mut d, true)] {
        for j in 0..n {
            let hj = if j % 6 >= 3 { h / scale } else { h };
            let mut eval = |sign: f64, g: &mut Vec<f64>| {
                g.iter_mut().for_each(|e| *e = 0.0);
                if by_velocity {
                    v[j] = sign * hj
                } else {
                    x[j] = sign * hj
                }
                let r = rotations(&x);
                for c in connectors {
                    c.apply(origins, &r, &x, &v, g);
                }
                x[j] = 0.0;
                v[j] = 0.0;
            };
            eval(1.0, &mut gp);
            eval(-1.0, &mut gm);
            for i in 0..n {
                target[i * n + j] = -(gp[i] - gm[i]) / (2.0 * hj);
            }
        }
    }
    (k, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A horizontal line along x: axial stiffness k in surge, T0 / L in sway and heave.
    #[test]
    fn horizontal_line_stiffness_is_k_axially_and_t0_over_l_laterally() {
        let (k, t0, l) = (1e5, 1000.0, 50.0);
        let s = Spring {
            body: 0,
            fairlead: [0.0; 3],
            anchor: [l, 0.0, 0.0],
            stiffness: k,
            rest_length: l - t0 / k,
            tension_only: true,
        };
        let o = [[0.0; 3]];
        let mut g = vec![0.0; 6];
        let t = s.apply(&o, &rotations(&[0.0; 6]), &[0.0; 6], &mut g);
        assert!((t - t0).abs() < 1e-9 && (g[0] - t0).abs() < 1e-9);
        let km = linear_stiffness(&[s], &o, 6);
        assert!((km[0] - k).abs() < 1e-4 * k, "{}", km[0]);
        assert!((km[7] - t0 / l).abs() < 1e-4 * t0 / l, "{}", km[7]);
        assert!((km[14] - t0 / l).abs() < 1e-4 * t0 / l);
    }

    /// The springs formed four at a time give each spring's own force and state, bit for bit
    /// (six springs on two bodies, one tension-only and slack, one with zero length).
    #[test]
    fn grouped_springs_equal_springs_one_by_one() {
        let origins = [[0.0, 0.0, 0.0], [30.0, 0.0, -2.0]];
        let spring = |body: usize, fairlead: V3, anchor: V3, rest_length: f64, tension_only: bool| Spring {
            body,
            fairlead,
            anchor,
            stiffness: 1e5,
            rest_length,
            tension_only,
        };
        let springs = [
            spring(0, [10.0, 0.0, -1.0], [60.0, 0.0, -30.0], 50.0, false),
            spring(0, [-10.0, 5.0, -1.0], [-60.0, 20.0, -30.0], 55.0, true),
            spring(0, [0.0, -10.0, 0.0], [0.0, -60.0, -30.0], 70.0, true),
            spring(1, [5.0, 5.0, 1.0], [80.0, 40.0, -30.0], 60.0, false),
            spring(1, [0.0, 0.0, 0.0], [30.0, 0.0, -2.0], 1.0, false),
            spring(1, [-5.0, 0.0, 0.0], [-40.0, 0.0, -30.0], 20.0, false),
        ];
        for t in 0..50 {
            let t = t as f64 * 0.37;
            let mut x = [0.0; 12];
            for (i, xi) in x.iter_mut().enumerate() {
                *xi = if i % 6 < 3 { 2.0 * (0.3 * t + i as f64).sin() } else { 0.1 * (0.5 * t + i as f64).cos() };
            }
            x[6..12].fill(0.0);
            let rots = rotations(&x);
            let (mut ga, mut gb) = (vec![0.0; 12], vec![0.0; 12]);
            let mut sa = [LineState::default(); 6];
            apply_springs(&springs, &origins, &rots, &x, &mut ga, |k, st| sa[k] = st);
            for (k, s) in springs.iter().enumerate() {
                assert_eq!(sa[k], s.state(&origins, &rots, &x, &mut gb), "spring {k} at {t}");
            }
            assert_eq!(ga, gb, "{t}");
        }
    }

    #[test]
    fn connector_forces_are_equal_and_opposite() {
        let c = Connector {
            body_a: 0,
            point_a: [0.0, 0.0, 1.0],
            body_b: Some(1),
            point_b: [0.0, 0.0, -1.0],
            stiffness: 10.0,
            damping: 2.0,
            rest_length: 1.0,
        };
        let o = [[0.0; 3], [0.0, 0.0, 4.0]];
        let mut x = vec![0.0; 12];
        x[8] = 0.5;
        let mut v = vec![0.0; 12];
        v[2] = -0.1;
        let mut g = vec![0.0; 12];
        let t = c.apply(&o, &rotations(&x), &x, &v, &mut g);
        // Length 2.5, stretch 1.5, rate +0.1 (points separate).
        assert!((t - (15.0 + 0.2)).abs() < 1e-12);
        assert!((g[2] - t).abs() < 1e-12 && (g[8] + t).abs() < 1e-12);
        // Along the line (vertical): K = k and D = c on heave, coupling the two bodies.
        let c0 = Connector { rest_length: c.initial_length(&o), ..c };
        let (k, d) = connector_linearisation(&[c0], &o, 12);
        assert!((k[2 * 12 + 2] - 10.0).abs() < 1e-6 && (k[2 * 12 + 8] + 10.0).abs() < 1e-6);
        assert!((d[2 * 12 + 2] - 2.0).abs() < 1e-6 && (d[8 * 12 + 2] + 2.0).abs() < 1e-6);
    }
}
