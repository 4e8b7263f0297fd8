//! The classical RK4 step of the Cummins equation (module docs of `cummins`).

use super::load::{Accepted, LoadContext, LoadRun, Stage};
use super::memory::MemoryRun;
use super::output::Output;
use super::system::{Radiation, System};
use crate::error::{FostError, Result};
use ndarray::{Array2, ArrayView1, ArrayView2};

/// One wave realisation on the half-step grid t_j = j dt / 2, j = 0 .. 2 n_steps.
#[derive(Debug, Clone, Copy)]
pub struct Forcing<'a> {
    /// Excitation force (2 n_steps + 1, n) in N, N m; (0, n): none (calm water).
    pub excitation: ArrayView2<'a, f64>,
    /// Wave elevation (2 n_steps + 1,) in m, or empty.
    pub elevation: ArrayView1<'a, f64>,
    /// Mean (drift) force (n), ramped like the excitation; empty for none.
    pub mean_force: &'a [f64],
}

/// Settings of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Number of steps of length dt.
    pub n_steps: usize,
    /// Record every `output_every` steps (>= 1).
    pub output_every: usize,
    /// Initial coordinates and velocities (n + m each).
    pub y0: Vec<f64>,
    pub v0: Vec<f64>,
    /// Duration (s) of the start-up ramp r(t) = (1 - cos(pi t / T)) / 2 applied to the
    /// excitation, mean and constant forces (0: none).
    pub ramp: f64,
}

/// Names of the built-in force components, in output order.
pub const COMPONENTS: [&str; 9] = [
    "excitation",
    "drift",
    "constant",
    "radiation",
    "linear_damping",
    "quadratic_damping",
    "restoring",
    "mooring",
    "connector",
];

struct Scratch {
    comp: Vec<Vec<f64>>,
    mu: Vec<f64>,
    f: Vec<f64>,
    tensions: Vec<f64>,
    ctens: Vec<f64>,
}

fn ramp(t: f64, tr: f64) -> f64 {
    if tr > 0.0 && t < tr { 0.5 * (1.0 - (std::f64::consts::PI * t / tr).cos()) } else { 1.0 }
}

struct Ctx<'s, 'f> {
    sys: &'s System,
    /// Excitation, row-major (2 n_steps + 1) x n; empty: none.
    exc: &'f [f64],
    zeros: Vec<f64>,
    /// Mean (drift) force, zero when none (n).
    mean: Vec<f64>,
    ramp: f64,
}

impl Ctx<'_, '_> {
    /// Acceleration at one stage (and `dz`, the radiation states' rate). With `record`, every
    /// force component is also written to `w.comp` for the output (slow path, output times only).
    #[allow(clippy::too_many_arguments)]
    fn eval(
        &self,
        stage: &Stage,
        half_index: usize,
        z: &[f64],
        mem: Option<&MemoryRun>,
        loads: &mut [Box<dyn LoadRun + '_>],
        w: &mut Scratch,
        acc: &mut [f64],
        dz: &mut [f64],
        record: bool,
    ) {
        let spec = &self.sys.spec;
        let (n, nn) = (spec.n, self.sys.size());
        let (y, v) = (stage.y, stage.v);
        let r = ramp(stage.t, self.ramp);
        match (&spec.radiation, mem) {
            (Radiation::Convolution(_), Some(m)) => {
                m.stage((2.0 * stage.fraction).round() as usize, v, &mut w.mu);
            }
            (Radiation::StateSpace(ss), _) => ss.eval(z, v, dz, &mut w.mu),
            _ => {}
        }
        // Non-linear and external forces g (the linear part is applied through M^-1 below).
        let exc = if self.exc.is_empty() { &self.zeros[..] } else { &self.exc[half_index * n..(half_index + 1) * n] };
        let g = &mut w.f;
        for i in 0..n {
            g[i] = r * (exc[i] + self.mean[i] + spec.constant_force[i]) - w.mu[i];
        }
        for gi in g[n..].iter_mut() {
            *gi = 0.0;
        }
        let extra = !spec.springs.is_empty() || !spec.connectors.is_empty() || spec.quadratic_damping.is_some();
        if extra || record {
            for c in w.comp[5..9].iter_mut() {
                c.iter_mut().for_each(|x| *x = 0.0);
            }
            if let Some(q) = &spec.quadratic_damping {
                for i in 0..n {
                    let mut s = 0.0;
                    for j in 0..n {
                        s += q[[i, j]] * v[j].abs() * v[j];
                    }
                    w.comp[5][i] = -s;
                }
            }
            for (k, s) in spec.springs.iter().enumerate() {
                w.tensions[k] = s.apply(&spec.origins, y, &mut w.comp[7]);
            }
            for (k, c) in spec.connectors.iter().enumerate() {
                w.ctens[k] = c.apply(&spec.origins, y, v, &mut w.comp[8]);
            }
            for c in [5, 7, 8] {
                for i in 0..n {
                    g[i] += w.comp[c][i];
                }
            }
        }
        for (l, run) in loads.iter_mut().enumerate() {
            let f = &mut w.comp[COMPONENTS.len() + l];
            f.iter_mut().for_each(|x| *x = 0.0);
            run.force(stage, f);
            for i in 0..nn {
                g[i] += f[i];
            }
        }
        let acc = &mut acc[..nn];
        acc.iter_mut().for_each(|a| *a = 0.0);
        for (col, &s) in self.sys.cols.chunks_exact(nn).zip(g.iter().chain(&y[..nn]).chain(&v[..nn])) {
            for (a, &c) in acc.iter_mut().zip(col) {
                *a += c * s;
            }
        }
        if record {
            for i in 0..n {
                w.comp[0][i] = r * exc[i];
                w.comp[1][i] = r * self.mean[i];
                w.comp[2][i] = r * spec.constant_force[i];
                w.comp[3][i] = -w.mu[i];
            }
            let (dd, cc) = (&self.sys.dense_d, &self.sys.dense_c);
            for i in 0..nn {
                let (mut sd, mut sc) = (0.0, 0.0);
                for j in 0..nn {
                    sd += dd[i * nn + j] * v[j];
                    sc += cc[i * nn + j] * y[j];
                }
                w.comp[4][i] = -sd;
                w.comp[6][i] = -sc;
            }
        }
    }
}

/// Integrate one run. `cancel` is polled every few thousand steps; when it returns true the run
/// stops with [`FostError::Interrupted`].
pub fn run(sys: &System, forcing: &Forcing, spec: &RunSpec, cancel: &(dyn Fn() -> bool + Sync)) -> Result<Output> {
    let s = &sys.spec;
    let (n, nn, h) = (s.n, sys.size(), s.dt);
    let ns = spec.n_steps;
    if forcing.excitation.dim() != (2 * ns + 1, n) && forcing.excitation.dim() != (0, n) {
        return Err(FostError::input(
            "excitation",
            format!("shape {:?}, expected ({}, {n}) on the dt/2 grid", forcing.excitation.dim(), 2 * ns + 1),
        ));
    }
    crate::validate::finite("excitation", forcing.excitation)?;
    if !forcing.elevation.is_empty() && forcing.elevation.len() != 2 * ns + 1 {
        return Err(FostError::input("elevation", format!("length {}, expected {}", forcing.elevation.len(), 2 * ns + 1)));
    }
    if !forcing.mean_force.is_empty() && forcing.mean_force.len() != n {
        return Err(FostError::input("mean_force", format!("length {}, expected {n}", forcing.mean_force.len())));
    }
    if spec.y0.len() != nn || spec.v0.len() != nn {
        return Err(FostError::input("initial state", format!("expected {nn} coordinates and velocities")));
    }
    if spec.y0.iter().chain(&spec.v0).any(|x| !x.is_finite()) {
        return Err(FostError::input("initial state", "non-finite value"));
    }
    if spec.output_every == 0 {
        return Err(FostError::input("output_every", "must be >= 1"));
    }
    let nz = match &s.radiation {
        Radiation::StateSpace(ss) => ss.dims().1,
        _ => 0,
    };
    let ctx = LoadContext { n, m: nn - n, dt: h, n_steps: ns };
    let mut loads = s.loads.iter().map(|l| l.start(&ctx)).collect::<Result<Vec<_>>>()?;
    let mut mem = match &s.radiation {
        Radiation::Convolution(k) => Some(k.start()),
        _ => None,
    };
    let ncomp = COMPONENTS.len() + loads.len();
    let mut w = Scratch {
        comp: vec![vec![0.0; nn]; ncomp],
        mu: vec![0.0; nn],
        f: vec![0.0; nn],
        tensions: vec![0.0; s.springs.len()],
        ctens: vec![0.0; s.connectors.len()],
    };
    let n_out = ns / spec.output_every + 1;
    let mut out = Output {
        time: Vec::with_capacity(n_out),
        y: Array2::zeros((n_out, nn)),
        v: Array2::zeros((n_out, nn)),
        a: Array2::zeros((n_out, nn)),
        forces: COMPONENTS
            .iter()
            .map(|c| c.to_string())
            .chain(s.loads.iter().map(|l| l.name().to_string()))
            .map(|name| (name, Array2::zeros((n_out, nn))))
            .collect(),
        tensions: Array2::zeros((n_out, s.springs.len())),
        connector_tensions: Array2::zeros((n_out, s.connectors.len())),
        elevation: Vec::with_capacity(if forcing.elevation.is_empty() { 0 } else { n_out }),
    };
    let exc_owned;
    let exc = match forcing.excitation.as_slice() {
        Some(sl) => sl,
        None => {
            exc_owned = forcing.excitation.iter().copied().collect::<Vec<f64>>();
            &exc_owned[..]
        }
    };
    let mean = if forcing.mean_force.is_empty() { vec![0.0; n] } else { forcing.mean_force.to_vec() };
    let ev = Ctx { sys, exc, zeros: vec![0.0; n], mean, ramp: spec.ramp };
    let (mut y, mut v) = (spec.y0.clone(), spec.v0.clone());
    let mut z = vec![0.0; nz];
    let (mut a1, mut a2, mut a3, mut a4) = (vec![0.0; nn], vec![0.0; nn], vec![0.0; nn], vec![0.0; nn]);
    let (mut d1, mut d2, mut d3, mut d4) = (vec![0.0; nz], vec![0.0; nz], vec![0.0; nz], vec![0.0; nz]);
    let (mut ys, mut zs) = (vec![0.0; nn], vec![0.0; nz]);
    let (mut v2, mut v3, mut v4) = (vec![0.0; nn], vec![0.0; nn], vec![0.0; nn]);
    let zero_a = vec![0.0; nn];
    for l in loads.iter_mut() {
        l.accepted(&Accepted { index: 0, t: 0.0, y: &y, v: &v, a_previous: &zero_a });
    }
    for k in 0..=ns {
        if k % 2048 == 2047 && cancel() {
            return Err(FostError::Interrupted);
        }
        let t = k as f64 * h;
        if let Some(m) = mem.as_mut() {
            m.accept(k, &v)?;
        }
        // Stage 1 at t_k: the state itself (recorded at output times).
        let st = Stage { t, step: k, fraction: 0.0, y: &y, v: &v };
        let record = k % spec.output_every == 0;
        ev.eval(&st, 2 * k, &z, mem.as_ref(), &mut loads, &mut w, &mut a1, &mut d1, record);
        if record {
            let r = k / spec.output_every;
            out.time.push(t);
            for i in 0..nn {
                out.y[[r, i]] = y[i];
                out.v[[r, i]] = v[i];
                out.a[[r, i]] = a1[i];
            }
            for (c, (_, arr)) in out.forces.iter_mut().enumerate() {
                for i in 0..nn {
                    arr[[r, i]] = w.comp[c][i];
                }
            }
            for (j, tv) in w.tensions.iter().enumerate() {
                out.tensions[[r, j]] = *tv;
            }
            for (j, tv) in w.ctens.iter().enumerate() {
                out.connector_tensions[[r, j]] = *tv;
            }
            if !forcing.elevation.is_empty() {
                out.elevation.push(forcing.elevation[2 * k]);
            }
        }
        if k == ns {
            break;
        }
        // Stage 2 at t_k + h/2.
        for i in 0..nn {
            ys[i] = y[i] + 0.5 * h * v[i];
            v2[i] = v[i] + 0.5 * h * a1[i];
        }
        for i in 0..nz {
            zs[i] = z[i] + 0.5 * h * d1[i];
        }
        let st = Stage { t: t + 0.5 * h, step: k, fraction: 0.5, y: &ys, v: &v2 };
        ev.eval(&st, 2 * k + 1, &zs, mem.as_ref(), &mut loads, &mut w, &mut a2, &mut d2, false);
        // Stage 3 at t_k + h/2.
        for i in 0..nn {
            ys[i] = y[i] + 0.5 * h * v2[i];
            v3[i] = v[i] + 0.5 * h * a2[i];
        }
        for i in 0..nz {
            zs[i] = z[i] + 0.5 * h * d2[i];
        }
        let st = Stage { t: t + 0.5 * h, step: k, fraction: 0.5, y: &ys, v: &v3 };
        ev.eval(&st, 2 * k + 1, &zs, mem.as_ref(), &mut loads, &mut w, &mut a3, &mut d3, false);
        // Stage 4 at t_k + h.
        for i in 0..nn {
            ys[i] = y[i] + h * v3[i];
            v4[i] = v[i] + h * a3[i];
        }
        for i in 0..nz {
            zs[i] = z[i] + h * d3[i];
        }
        let st = Stage { t: t + h, step: k, fraction: 1.0, y: &ys, v: &v4 };
        ev.eval(&st, 2 * k + 2, &zs, mem.as_ref(), &mut loads, &mut w, &mut a4, &mut d4, false);
        for i in 0..nn {
            y[i] += h / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            v[i] += h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
        }
        for i in 0..nz {
            z[i] += h / 6.0 * (d1[i] + 2.0 * d2[i] + 2.0 * d3[i] + d4[i]);
        }
        if y.iter().chain(&v).any(|x| !x.is_finite()) {
            return Err(FostError::numerical(
                "RK4",
                format!("the state became non-finite at t = {:.6} s; dt = {h} s is too coarse for the system", t + h),
            ));
        }
        for l in loads.iter_mut() {
            l.accepted(&Accepted { index: k + 1, t: t + h, y: &y, v: &v, a_previous: &a1 });
        }
    }
    Ok(out)
}
