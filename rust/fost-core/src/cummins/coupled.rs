//! Loads of an external model that advances its own state forward in time only (a dynamic
//! mooring model such as MoorDyn), coupled to the RK4 integrator as a [`Load`].
//!
//! # What the coupling does
//! Such a model takes the position and velocity of its coupled objects at the start t of an
//! interval, moves them along the straight path `x + xd (tau - t)` over its own internal steps,
//! and returns their loads at the end t + dt (MoorDyn's `Step(x, xd, t, dt)`: "positions and
//! velocities ... at this instant, to be used later for extrapolating motions", MoorDyn2.cpp);
//! it cannot be evaluated at an RK stage and then go back. So it is stepped **once per accepted
//! fost step**:
//!
//! * at the start (index 0) it is initialised with the initial state and returns the loads
//!   `F_0` (MoorDyn: `Init`, then a step of length 0);
//! * after each accepted step k -> k + 1 it is advanced from t_k to t_{k+1} along the chord
//!   from the coupled objects' positions at t_k to those of the accepted state at t_{k+1}
//!   (`x = x_k`, `xd = (x_{k+1} - x_k) / dt`), so that it ends exactly at the accepted state
//!   and returns its loads there, `F_{k+1}` (the chord is within O(dt^2) of the RK4 path);
//! * at the RK stages of the step from t_k (stage fraction c = 0, 1/2, 1 of dt) the load is
//!   [`Coupling::Extrapolate`]: `F_k + c (F_k - F_{k-1})` (linear extrapolation from the last
//!   two accepted steps; `F_0` held over the first step), or [`Coupling::Hold`]: `F_k`.
//!
//! The stage loads therefore do not see the stage's own positions: holding makes the mooring
//! load lag by up to one step (a first-order error in dt, like an explicit Euler coupling), the
//! linear extrapolation is second order in dt. The accuracy this costs is measured against
//! runs with a smaller dt (`docs/moorings.md`).
//!
//! # Coupled objects
//! A coupled object is either a whole body (6 DOFs: the reference point's global position and
//! fost's roll, pitch, yaw, with their rates; the model returns the force and the moment about
//! the reference point in global axes) or a point fixed on a body (3 DOFs: its global position
//! and velocity from the exact rotation of [`super::geometry`]; the model returns the force at
//! the point, whose moment fost takes about the displaced reference point). The model's DOFs
//! are the objects' in the order given.

use super::geometry::{add_point_force, point, rotation, V3};
use super::load::{Accepted, Load, LoadContext, LoadRun, Stage};
use crate::error::{FostError, Result};
use std::sync::Arc;

/// One coupled object of an external model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoupledObject {
    /// The whole body `body` (6 DOFs).
    Body { body: usize },
    /// The point `point` (body axes, relative to the reference point) of body `body` (3 DOFs).
    Point { body: usize, point: V3 },
}

impl CoupledObject {
    /// Number of DOFs of the object (6 or 3).
    pub fn dofs(&self) -> usize {
        match self {
            CoupledObject::Body { .. } => 6,
            CoupledObject::Point { .. } => 3,
        }
    }
    fn body(&self) -> usize {
        match *self {
            CoupledObject::Body { body } | CoupledObject::Point { body, .. } => body,
        }
    }
}

/// One run of an external model: positions `x` and velocities `xd` of its coupled DOFs in,
/// their loads `f` out.
pub trait ExternalModel: Send {
    /// Initialise the model with the initial kinematics and write the initial loads to `f`.
    fn init(&mut self, x: &[f64], xd: &[f64], f: &mut [f64]) -> Result<()>;
    /// Advance from `t` to `t + dt`, the coupled DOFs moving along `x + xd (tau - t)`; write
    /// the loads at `t + dt`.
    fn step(&mut self, x: &[f64], xd: &[f64], t: f64, dt: f64, f: &mut [f64]) -> Result<()>;
}

/// Makes one [`ExternalModel`] per run (shared by the runs of a system).
pub trait ExternalFactory: Send + Sync {
    /// A fresh model for one run.
    fn start(&self, ctx: &LoadContext) -> Result<Box<dyn ExternalModel>>;
}

/// How the loads are taken at the RK stages between two accepted steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// The loads of the step's start, `F_k`, at every stage (first order in dt).
    Hold,
    /// Linear extrapolation from the last two accepted steps, `F_k + c (F_k - F_{k-1})`.
    Extrapolate,
}

/// An external model as a [`Load`] on the hull DOFs (see the module docs).
pub struct SteppedLoad {
    name: String,
    objects: Vec<CoupledObject>,
    origins: Vec<V3>,
    coupling: Coupling,
    factory: Arc<dyn ExternalFactory>,
}

impl SteppedLoad {
    /// A load named `name` (its force component in the output) whose model couples `objects`
    /// of the bodies with reference points `origins`.
    pub fn new(
        name: impl Into<String>,
        objects: Vec<CoupledObject>,
        origins: Vec<V3>,
        coupling: Coupling,
        factory: Arc<dyn ExternalFactory>,
    ) -> Result<Self> {
        if objects.is_empty() {
            return Err(FostError::input("coupled objects", "the external model couples no object"));
        }
        for (k, o) in objects.iter().enumerate() {
            if o.body() >= origins.len() {
                return Err(FostError::input(
                    format!("coupled objects[{k}]"),
                    format!("body {} out of range ({} bodies)", o.body(), origins.len()),
                ));
            }
            if let CoupledObject::Point { point, .. } = o {
                if point.iter().any(|p| !p.is_finite()) {
                    return Err(FostError::input(format!("coupled objects[{k}]"), "point not finite"));
                }
            }
        }
        Ok(SteppedLoad { name: name.into(), objects, origins, coupling, factory })
    }

    /// Number of coupled DOFs (6 per body, 3 per point).
    pub fn dofs(&self) -> usize {
        self.objects.iter().map(CoupledObject::dofs).sum()
    }

    /// The coupled DOFs' positions and velocities at the hull state (y, v).
    pub fn kinematics(&self, y: &[f64], v: &[f64], x: &mut [f64], xd: &mut [f64]) {
        let mut i = 0;
        for o in &self.objects {
            let b = 6 * o.body();
            let (y6, v6, org) = (&y[b..b + 6], &v[b..b + 6], self.origins[o.body()]);
            match *o {
                CoupledObject::Body { .. } => {
                    for d in 0..6 {
                        x[i + d] = y6[d] + if d < 3 { org[d] } else { 0.0 };
                        xd[i + d] = v6[d];
                    }
                    i += 6;
                }
                CoupledObject::Point { point: p, .. } => {
                    let r = rotation(y6[3], y6[4], y6[5]);
                    let (pos, _, vel) = point(org, &r, y6, v6, p);
                    x[i..i + 3].copy_from_slice(&pos);
                    xd[i..i + 3].copy_from_slice(&vel);
                    i += 3;
                }
            }
        }
    }

    /// Add the generalised hull force of the coupled loads `f` at the hull coordinates `y` to
    /// `g` (a point's force acts at its arm about the displaced reference point).
    pub fn generalised(&self, y: &[f64], f: &[f64], g: &mut [f64]) {
        let mut i = 0;
        for o in &self.objects {
            let b = 6 * o.body();
            match *o {
                CoupledObject::Body { .. } => {
                    for d in 0..6 {
                        g[b + d] += f[i + d];
                    }
                    i += 6;
                }
                CoupledObject::Point { point: p, .. } => {
                    let r = rotation(y[b + 3], y[b + 4], y[b + 5]);
                    let arm = super::geometry::apply(&r, p);
                    add_point_force(&mut g[b..b + 6], arm, [f[i], f[i + 1], f[i + 2]]);
                    i += 3;
                }
            }
        }
    }
}

impl SteppedLoad {
    /// Drive one run of the model along a prescribed hull motion: rows of `y` and `v`
    /// (n_t, n) at the times `t` (increasing); returns the generalised loads (n_t, n), the
    /// first from the model's initialisation at `t[0]` (with the velocities `v[0]`), each next
    /// one from a step from the previous time along the chord, as in a run (the forced-motion
    /// driver of [`super::forced`], for dynamic lines).
    pub fn drive(
        &self,
        t: &[f64],
        y: ndarray::ArrayView2<f64>,
        v: ndarray::ArrayView2<f64>,
    ) -> Result<ndarray::Array2<f64>> {
        let (nt, n) = y.dim();
        if v.dim() != (nt, n) || t.len() != nt || nt == 0 {
            return Err(FostError::input(
                "motion",
                format!("t ({}), y {:?} and v {:?} differ", t.len(), y.dim(), v.dim()),
            ));
        }
        if t.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater)) {
            return Err(FostError::input("t", "must be increasing"));
        }
        let dt = if nt > 1 { t[1] - t[0] } else { 0.0 };
        let ctx = LoadContext { n, m: 0, dt, n_steps: nt.saturating_sub(1), history: None };
        let mut model = self.factory.start(&ctx)?;
        let nd = self.dofs();
        let (mut x, mut xd, mut f) = (vec![0.0; nd], vec![0.0; nd], vec![0.0; nd]);
        let mut x_prev = vec![0.0; nd];
        let mut out = ndarray::Array2::zeros((nt, n));
        for r in 0..nt {
            let (yr, vr) = (y.row(r).to_vec(), v.row(r).to_vec());
            self.kinematics(&yr, &vr, &mut x, &mut xd);
            f.fill(0.0);
            if r == 0 {
                model.init(&x, &xd, &mut f)?;
            } else {
                // Along the chord, as in a run.
                let h = t[r] - t[r - 1];
                for ((d, &a), &b) in xd.iter_mut().zip(&x).zip(&x_prev) {
                    *d = (a - b) / h;
                }
                model.step(&x_prev, &xd, t[r - 1], h, &mut f)?;
            }
            std::mem::swap(&mut x, &mut x_prev);
            let mut g = vec![0.0; n];
            self.generalised(&yr, &f, &mut g);
            out.row_mut(r).assign(&ndarray::ArrayView1::from(&g));
        }
        Ok(out)
    }
}

impl Load for SteppedLoad {
    fn name(&self) -> &str {
        &self.name
    }

    fn start(&self, ctx: &LoadContext) -> Result<Box<dyn LoadRun + '_>> {
        if 6 * self.origins.len() > ctx.n {
            return Err(FostError::input(
                "coupled objects",
                format!("{} bodies for {} hull DOFs", self.origins.len(), ctx.n),
            ));
        }
        let model = self.factory.start(ctx)?;
        let nd = self.dofs();
        Ok(Box::new(SteppedRun {
            load: self,
            model,
            dt: ctx.dt,
            x: vec![0.0; nd],
            xd: vec![0.0; nd],
            x_prev: vec![0.0; nd],
            f: vec![0.0; nd],
            now: vec![0.0; ctx.n],
            prev: vec![0.0; ctx.n],
            steps: 0,
        }))
    }
}

struct SteppedRun<'a> {
    load: &'a SteppedLoad,
    model: Box<dyn ExternalModel>,
    dt: f64,
    x: Vec<f64>,
    xd: Vec<f64>,
    /// The coupled DOFs' positions at the last accepted step.
    x_prev: Vec<f64>,
    f: Vec<f64>,
    /// Generalised hull loads F_k and F_{k-1} (n).
    now: Vec<f64>,
    prev: Vec<f64>,
    /// Accepted states seen (0 before the initial one).
    steps: usize,
}

impl LoadRun for SteppedRun<'_> {
    fn force(&mut self, stage: &Stage, f: &mut [f64]) {
        let c = if self.load.coupling == Coupling::Extrapolate && self.steps >= 2 { stage.fraction } else { 0.0 };
        for ((fi, &a), &b) in f.iter_mut().zip(&self.now).zip(&self.prev) {
            *fi += a + c * (a - b);
        }
    }

    fn accepted(&mut self, step: &Accepted) -> Result<()> {
        let n = self.now.len();
        let (y, v) = (&step.y[..n], &step.v[..n]);
        self.load.kinematics(y, v, &mut self.x, &mut self.xd);
        self.f.fill(0.0);
        if step.index == 0 {
            self.model.init(&self.x, &self.xd, &mut self.f)?;
        } else {
            // The chord from the last accepted positions to these.
            for ((d, &a), &b) in self.xd.iter_mut().zip(&self.x).zip(&self.x_prev) {
                *d = (a - b) / self.dt;
            }
            self.model.step(&self.x_prev, &self.xd, step.t - self.dt, self.dt, &mut self.f)?;
        }
        std::mem::swap(&mut self.x, &mut self.x_prev);
        if self.f.iter().any(|v| !v.is_finite()) {
            return Err(FostError::numerical("external model", format!("non-finite loads at t = {:.6} s", step.t)));
        }
        std::mem::swap(&mut self.now, &mut self.prev);
        self.now.fill(0.0);
        self.load.generalised(y, &self.f, &mut self.now);
        self.steps += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cummins::system::{Radiation, System, SystemSpec};
    use crate::cummins::{run, Forcing, RunSpec};
    use ndarray::{Array1, Array2};

    /// A linear spring k on the coupled point's x (a "model" with no state of its own), so
    /// that the coupled run can be compared with the same spring in the stiffness matrix.
    struct SpringModel {
        k: f64,
        x0: f64,
    }
    impl ExternalModel for SpringModel {
        fn init(&mut self, x: &[f64], _xd: &[f64], f: &mut [f64]) -> Result<()> {
            f[0] = -self.k * (x[0] - self.x0);
            Ok(())
        }
        fn step(&mut self, x: &[f64], xd: &[f64], _t: f64, dt: f64, f: &mut [f64]) -> Result<()> {
            // The loads at the end of the straight path.
            let end = [x[0] + xd[0] * dt];
            self.init(&end, xd, f)
        }
    }
    struct Factory {
        k: f64,
    }
    impl ExternalFactory for Factory {
        fn start(&self, _ctx: &LoadContext) -> Result<Box<dyn ExternalModel>> {
            Ok(Box::new(SpringModel { k: self.k, x0: 1.0 }))
        }
    }

    fn surge_system(k: f64, load: Option<Arc<dyn Load>>, dt: f64) -> System {
        let n = 6;
        let mut c = Array2::zeros((n, n));
        for d in 1..6 {
            c[[d, d]] = 1.0;
        }
        if load.is_none() {
            c[[0, 0]] = k;
        }
        System::new(SystemSpec {
            n,
            mass: Array2::eye(n),
            damping: Array2::zeros((n, n)),
            stiffness: c,
            quadratic_damping: None,
            radiation: Radiation::None,
            origins: vec![[0.0; 3]],
            springs: vec![],
            catenaries: vec![],
            connectors: vec![],
            constant_force: vec![0.0; n],
            loads: load.into_iter().collect(),
            dt,
        })
        .unwrap()
    }

    fn free_decay(sys: &System, dt: f64, t_end: f64) -> f64 {
        let n_steps = (t_end / dt).round() as usize;
        let empty = Array2::zeros((0, 6));
        let eta = Array1::zeros(0);
        let forcing = Forcing::table(empty.view(), eta.view(), &[]);
        let mut y0 = vec![0.0; 6];
        y0[0] = 1.0;
        let spec = RunSpec { n_steps, output_every: n_steps, y0, v0: vec![0.0; 6], ramp: 0.0, history: None };
        let out = run(sys, &forcing, &spec, &|| false).unwrap();
        out.y[[1, 0]]
    }

    /// The coupled spring's error against the exact cos(w t) shrinks as dt (hold) and dt^2
    /// (extrapolate): the orders the module docs state.
    #[test]
    fn coupling_orders_are_one_for_hold_and_two_for_extrapolation() {
        let (k, t_end): (f64, f64) = (1.0, 10.0);
        let exact = t_end.cos();
        let err = |coupling, dt| {
            let load = SteppedLoad::new(
                "ext",
                vec![CoupledObject::Point { body: 0, point: [1.0, 0.0, 0.0] }],
                vec![[0.0; 3]],
                coupling,
                Arc::new(Factory { k }),
            )
            .unwrap();
            let sys = surge_system(k, Some(Arc::new(load)), dt);
            (free_decay(&sys, dt, t_end) - exact).abs()
        };
        let (h1, h2) = (err(Coupling::Hold, 0.02), err(Coupling::Hold, 0.01));
        let (e1, e2) = (err(Coupling::Extrapolate, 0.02), err(Coupling::Extrapolate, 0.01));
        assert!((h1 / h2 - 2.0).abs() < 0.1, "hold: {h1} {h2}");
        assert!((e1 / e2 - 4.0).abs() < 0.4, "extrapolate: {e1} {e2}");
        // The same spring inside the RK4 stages is fourth order and far more accurate.
        let inside = (free_decay(&surge_system(k, None, 0.02), 0.02, t_end) - exact).abs();
        assert!(inside < 1e-2 * e1, "{inside} {e1}");
    }

    #[test]
    fn kinematics_and_forces_of_points_and_bodies() {
        let load = SteppedLoad::new(
            "ext",
            vec![CoupledObject::Body { body: 0 }, CoupledObject::Point { body: 0, point: [2.0, 0.0, 0.0] }],
            vec![[0.0, 0.0, -1.0]],
            Coupling::Hold,
            Arc::new(Factory { k: 1.0 }),
        )
        .unwrap();
        assert_eq!(load.dofs(), 9);
        let mut y = vec![0.0; 6];
        y[0] = 0.5;
        y[5] = std::f64::consts::FRAC_PI_2; // yaw 90 degrees: the point moves to +y
        let mut v = vec![0.0; 6];
        v[5] = 0.1;
        let (mut x, mut xd) = (vec![0.0; 9], vec![0.0; 9]);
        load.kinematics(&y, &v, &mut x, &mut xd);
        assert_eq!(&x[..3], &[0.5, 0.0, -1.0]);
        assert!((x[6] - 0.5).abs() < 1e-14 && (x[7] - 2.0).abs() < 1e-14 && (x[8] + 1.0).abs() < 1e-14);
        // Velocity omega x arm = 0.1 z x 2 y = -0.2 x.
        assert!((xd[6] + 0.2).abs() < 1e-14);
        // A force of 1 N along x at the point (arm 2 y) gives a yaw moment -2 N m.
        let mut g = vec![0.0; 6];
        let mut f = vec![0.0; 9];
        f[6] = 1.0;
        f[5] = 3.0;
        load.generalised(&y, &f, &mut g);
        assert!((g[0] - 1.0).abs() < 1e-14 && (g[5] - (3.0 - 2.0)).abs() < 1e-14, "{g:?}");
    }
}
