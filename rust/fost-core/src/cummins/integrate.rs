//! The classical RK4 step of the Cummins equation (module docs of `cummins`).

use super::geometry::{body_rotations, M3};
use super::load::{Accepted, LoadContext, LoadRun, Stage};
use super::memory::MemoryRun;
use super::modal::{ModalStep, Recorded};
use super::mooring::{apply_lines, LineOutputs};
use super::output::Output;
use super::probe::{Counted, Probe};
use super::propagator::LinearStep;
use super::record::{Block, Recorder, Sample, SeriesRecorder};
use super::source::{ForcingSource, Rows};
use super::system::{Radiation, System};
use crate::error::{FostError, Result};
use ndarray::{Array2, ArrayView1, ArrayView2};

/// One wave realisation on the half-step grid t_j = j dt / 2, j = 0 .. 2 n_steps: tables, or
/// a source that makes their rows a chunk at a time as the run reads them.
#[derive(Debug, Clone, Copy)]
pub struct Forcing<'a> {
    /// Excitation force (2 n_steps + 1, n) in N, N m; (0, n): none (calm water, or `source`).
    pub excitation: ArrayView2<'a, f64>,
    /// Wave elevation (2 n_steps + 1,) in m, or empty.
    pub elevation: ArrayView1<'a, f64>,
    /// Mean (drift) force (n), ramped like the excitation; empty for none.
    pub mean_force: &'a [f64],
    /// The excitation and elevation made on demand instead of the tables (which are then
    /// empty); the run holds one window of its rows (`super::source`).
    pub source: Option<&'a dyn ForcingSource>,
    /// The time-varying (slow) drift force, n per row on the same grid (added to `mean_force`
    /// and ramped like it; reported in the `drift` component), or None.
    pub drift: Option<&'a dyn ForcingSource>,
}

impl<'a> Forcing<'a> {
    /// Forcing from tables (excitation (2 n_steps + 1, n) or (0, n), elevation or empty).
    pub fn table(excitation: ArrayView2<'a, f64>, elevation: ArrayView1<'a, f64>, mean_force: &'a [f64]) -> Self {
        Self { excitation, elevation, mean_force, source: None, drift: None }
    }

    /// Forcing streamed from `source` for `n` DOFs.
    pub fn streamed(source: &'a dyn ForcingSource, n: usize, mean_force: &'a [f64]) -> Self {
        let empty = ArrayView2::from_shape((0, n), &[]).expect("empty view");
        Self { excitation: empty, elevation: ArrayView1::from(&[]), mean_force, source: Some(source), drift: None }
    }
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
    /// The hull velocities before t = 0, (N, n) at t = -N dt, .., -dt, for loads that read the
    /// past (the periodic kernel load reads one period, N = N_P); None: at rest before t = 0.
    pub history: Option<Array2<f64>>,
}

/// Steps per block of forces in the closed-form linear loop (rounded up to a multiple of its
/// composed steps).
const LINEAR_BLOCK: usize = 256;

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
    /// The forces g other than the linear ones (n + m), the input of [`System::acceleration`].
    f: Vec<f64>,
    /// The mooring lines' tensions, anchor loads and laid lengths, and the catenaries' warm starts.
    lines: LineOutputs,
    ctens: Vec<f64>,
    /// Each body's rotation at the stage (for the points of springs and connectors).
    rot: Vec<M3>,
}

fn ramp(t: f64, tr: f64) -> f64 {
    if tr > 0.0 && t < tr {
        0.5 * (1.0 - (std::f64::consts::PI * t / tr).cos())
    } else {
        1.0
    }
}

/// What a stage needs of the radiation states' exponential step (`super::etd`): the stage's
/// index (0 .. 3), the step's projections of the states, and the first and the previous
/// stages' velocities.
#[derive(Clone, Copy)]
struct RadiationStage<'a> {
    index: usize,
    proj: &'a [f64],
    v1: &'a [f64],
    v_prev: &'a [f64],
}

struct Ctx<'s> {
    sys: &'s System,
    /// Mean (drift) force, zero when none (n).
    mean: Vec<f64>,
    ramp: f64,
    /// The quadratic damping matrix, row-major (n x n), when the system has one.
    quadratic: Option<Vec<f64>>,
    /// Whether the system has mooring lines (springs or catenaries) and connectors: the
    /// components a stage must form (the others stay zero, as they were allocated).
    lines: bool,
    connectors: bool,
}

impl<'s> Ctx<'s> {
    fn new(sys: &'s System, mean: Vec<f64>, ramp: f64) -> Self {
        let spec = &sys.spec;
        Ctx {
            sys,
            mean,
            ramp,
            quadratic: spec.quadratic_damping.as_ref().map(|q| q.iter().copied().collect()),
            lines: !(spec.springs.is_empty() && spec.catenaries.is_empty()),
            connectors: !spec.connectors.is_empty(),
        }
    }
}

impl Ctx<'_> {
    /// The rate [y', y''] = [v, a] of the stage state [y, v] (the radiation states take their
    /// own step, `super::etd`; `rad` gives what the stage's radiation force needs). With
    /// `record`, every force component is also written to `w.comp` for the output (slow path,
    /// output times only). `exc`, `drift`: the excitation and slow-drift force at the stage
    /// time (n each).
    ///
    /// Only the components the system has are formed and added to g (quadratic damping,
    /// mooring, connector, in that order, each summed from zero first: the same sums as at an
    /// output time, so that the output interval changes no bit); an absent one would add
    /// exact zeros.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn eval(
        &self,
        stage: &Stage,
        exc: &[f64],
        drift: &[f64],
        state: &[f64],
        rad: Option<RadiationStage>,
        mem: Option<&MemoryRun>,
        loads: &mut [Box<dyn LoadRun + '_>],
        w: &mut Scratch,
        rate: &mut [f64],
        record: bool,
    ) {
        let spec = &self.sys.spec;
        let (n, nn) = (spec.n, self.sys.size());
        // `state` is the stage's [y, v]; `stage.y` and `stage.v` are its two parts.
        let (y, v) = (stage.y, stage.v);
        let (dy, acc) = rate.split_at_mut(nn);
        dy.copy_from_slice(&v[..nn]);
        let r = ramp(stage.t, self.ramp);
        match (&spec.radiation, mem) {
            (Radiation::Convolution(_), Some(m)) => {
                m.stage((2.0 * stage.fraction).round() as usize, v, &mut w.mu);
            }
            (Radiation::StateSpace(_), _) => {
                if let (Some(st), Some(r)) = (&self.sys.radiation_step, rad) {
                    st.force(r.index, r.proj, r.v1, r.v_prev, v, &mut w.mu);
                }
            }
            _ => {}
        }
        // Non-linear and external forces g (the linear part is applied through M^-1 below).
        let g = &mut w.f[..nn];
        {
            let (exc, mean, drift, cf, mu) =
                (&exc[..n], &self.mean[..n], &drift[..n], &spec.constant_force[..n], &w.mu[..n]);
            for i in 0..n {
                g[i] = r * (exc[i] + mean[i] + drift[i] + cf[i]) - mu[i];
            }
        }
        if nn > n {
            g[n..].fill(0.0);
        }
        if let Some(q) = &self.quadratic {
            let c = &mut w.comp[5][..n];
            for (ci, qi) in c.iter_mut().zip(q.chunks_exact(n)) {
                let mut s = 0.0;
                for j in 0..n {
                    s += qi[j] * v[j].abs() * v[j];
                }
                *ci = -s;
            }
            add(g, c);
        }
        if self.lines || self.connectors {
            // One rotation per body and stage, shared by its points.
            body_rotations(y, &mut w.rot);
        }
        if self.lines {
            let c = &mut w.comp[7][..n];
            c.fill(0.0);
            apply_lines(&spec.springs, &spec.catenaries, &spec.origins, &w.rot, y, &mut w.lines, c, record);
            add(g, c);
        }
        if self.connectors {
            let c = &mut w.comp[8][..n];
            c.fill(0.0);
            for (k, con) in spec.connectors.iter().enumerate() {
                w.ctens[k] = con.apply(&spec.origins, &w.rot, y, v, c);
            }
            add(g, c);
        }
        for (l, run) in loads.iter_mut().enumerate() {
            let f = &mut w.comp[COMPONENTS.len() + l];
            f.iter_mut().for_each(|x| *x = 0.0);
            run.force(stage, f);
            add(g, f);
        }
        self.sys.acceleration(g, state, acc);
        if record {
            for i in 0..n {
                w.comp[0][i] = r * exc[i];
                w.comp[1][i] = r * (self.mean[i] + drift[i]);
                w.comp[2][i] = r * spec.constant_force[i];
                w.comp[3][i] = -w.mu[i];
            }
            if let Radiation::Convolution(k) = &spec.radiation {
                // the memory integral's end correction that the mass matrix carries
                for (i, j, m) in k.mass_correction() {
                    w.comp[3][i] -= m * acc[j];
                }
            }
            // -D v and -C y over the non-zero entries only (`System::state_terms`, which hold
            // -C and -D): the filled FOST's 47 instead of 512 multiply-adds per output step.
            let (head, tail) = w.comp.split_at_mut(6);
            let (dv, cy) = (&mut head[4][..nn], &mut tail[0][..nn]);
            dv.fill(0.0);
            cy.fill(0.0);
            for &(i, j, c) in &self.sys.state_terms {
                if j < nn {
                    cy[i] += c * y[j];
                } else {
                    dv[i] += c * v[j - nn];
                }
            }
        }
    }
}

/// March one run forward in time from its initial state and return its whole output (the
/// marching half of [`super::run`], which every caller uses). `probe` is polled for
/// cancellation every few thousand steps (a true answer stops the run with
/// [`FostError::Interrupted`]) and told the steps done at every output sample.
pub fn march(sys: &System, forcing: &Forcing, spec: &RunSpec, probe: &dyn Probe) -> Result<Output> {
    let s = &sys.spec;
    let names = COMPONENTS.iter().map(|c| c.to_string()).chain(s.loads.iter().map(|l| l.name().to_string())).collect();
    let n_out = spec.n_steps / spec.output_every.max(1) + 1;
    let elevation = forcing.source.map_or(!forcing.elevation.is_empty(), |src| src.has_elevation());
    let lines = s.springs.len() + s.catenaries.len();
    let mut rec = SeriesRecorder::new(n_out, sys.size(), names, lines, s.connectors.len(), elevation)?
        .with_zero_components(zero_components(sys, forcing).to_vec());
    let every = spec.output_every.max(1);
    let mut counted = Counted { inner: &mut rec, probe, every, total: spec.n_steps };
    run_into(sys, forcing, spec, &|| probe.cancelled(), &mut counted)?;
    probe.progress(spec.n_steps, spec.n_steps);
    Ok(rec.out)
}

/// Which of the built-in [`COMPONENTS`] are identically zero in a run of `sys` under
/// `forcing` (each is a sum of terms that the system or the forcing lacks), so that the
/// recorder need not write them.
fn zero_components(sys: &System, forcing: &Forcing) -> [bool; 9] {
    let s = &sys.spec;
    let none = |v: &[f64]| v.iter().all(|&x| x == 0.0);
    [
        forcing.source.is_none() && forcing.excitation.is_empty(),
        none(forcing.mean_force) && forcing.drift.is_none(),
        none(&s.constant_force),
        matches!(s.radiation, Radiation::None),
        none(&sys.dense_d),
        s.quadratic_damping.is_none(),
        none(&sys.dense_c),
        s.springs.is_empty() && s.catenaries.is_empty(),
        s.connectors.is_empty(),
    ]
}

/// Integrate one run, feeding each output sample to `rec` (the one integrator behind both
/// [`march`] and the ensemble's streaming statistics).
pub fn run_into(
    sys: &System,
    forcing: &Forcing,
    spec: &RunSpec,
    cancel: &(dyn Fn() -> bool + Sync),
    rec: &mut dyn Recorder,
) -> Result<()> {
    // The stage arithmetic (inlined into `run_any`) vectorises twice as wide with AVX2, which
    // the x86-64 baseline lacks. Same operations in the same order (no FMA contraction), so
    // the results are identical either way.
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, checked just above.
        return unsafe { run_avx2(sys, forcing, spec, cancel, rec) };
    }
    run_any(sys, forcing, spec, cancel, rec)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_avx2(
    sys: &System,
    forcing: &Forcing,
    spec: &RunSpec,
    cancel: &(dyn Fn() -> bool + Sync),
    rec: &mut dyn Recorder,
) -> Result<()> {
    run_any(sys, forcing, spec, cancel, rec)
}

#[inline(always)]
fn run_any(
    sys: &System,
    forcing: &Forcing,
    spec: &RunSpec,
    cancel: &(dyn Fn() -> bool + Sync),
    rec: &mut dyn Recorder,
) -> Result<()> {
    let s = &sys.spec;
    let (n, nn, h) = (s.n, sys.size(), s.dt);
    let ns = spec.n_steps;
    if forcing.excitation.dim() != (2 * ns + 1, n) && forcing.excitation.dim() != (0, n) {
        return Err(FostError::input(
            "excitation",
            format!("shape {:?}, expected ({}, {n}) on the dt/2 grid", forcing.excitation.dim(), 2 * ns + 1),
        ));
    }
    let exc_owned;
    let exc = match forcing.excitation.as_slice() {
        Some(sl) => sl,
        None => {
            exc_owned = forcing.excitation.iter().copied().collect::<Vec<f64>>();
            &exc_owned[..]
        }
    };
    // A branch-free scan first; the indexed search runs only to name a bad entry.
    if !all_finite(exc) {
        crate::validate::finite("excitation", forcing.excitation)?;
    }
    if !forcing.elevation.is_empty() && forcing.elevation.len() != 2 * ns + 1 {
        return Err(FostError::input(
            "elevation",
            format!("length {}, expected {}", forcing.elevation.len(), 2 * ns + 1),
        ));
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
    if let Some(past) = &spec.history {
        if past.ncols() != n {
            return Err(FostError::input("history", format!("shape {:?}, expected (N, {n})", past.dim())));
        }
        crate::validate::finite("history", past.view())?;
    }
    let etd = sys.radiation_step.as_ref();
    let nz = etd.map_or(0, |l| l.states());
    let ctx = LoadContext { n, m: nn - n, dt: h, n_steps: ns, history: spec.history.as_ref().map(|a| a.view()) };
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
        lines: LineOutputs::new(s.springs.len(), s.catenaries.len()),
        ctens: vec![0.0; s.connectors.len()],
        rot: vec![[[0.0; 3]; 3]; s.origins.len()],
    };
    let mean = if forcing.mean_force.is_empty() { vec![0.0; n] } else { forcing.mean_force.to_vec() };
    let ev = Ctx::new(sys, mean, spec.ramp);
    // The linear loop reads up to LINEAR_BLOCK + 2 m + 1 rows at once (m <= 16 composed steps).
    let mut rows = Rows::new(forcing, exc, n, 2 * ns + 1, 2 * (LINEAR_BLOCK + 16) + 1)?;
    let mut drift = Rows::stream(forcing.drift, n, 2 * ns + 1, 2 * (LINEAR_BLOCK + 16) + 1)?;
    // The state X = [y, v, z] (coordinates, velocities, radiation states).
    let nb = 2 * nn;
    let mut x = [&spec.y0[..], &spec.v0[..], &vec![0.0; nz][..]].concat();
    // A linear system takes the closed-form step where it is the cheaper loop for this output
    // interval (`LinearStep::pays`); both give the same RK4 answer to rounding.
    if let Some(lin) = sys.linear.as_ref() {
        let constant = &sys.spec.constant_force;
        if let Some(modal) = lin.modal_pays(spec.output_every) {
            return run_modal(lin, modal, &ev, &mut rows, &mut drift, spec, cancel, rec, &mut w, x, constant);
        }
        if lin.pays(spec.output_every) {
            return run_linear(lin, &ev, &mut rows, &mut drift, spec, cancel, rec, &mut w, x, constant);
        }
    }
    // The four stages: [y, v] in one vector, so each RK4 combination is a single loop; `rates`
    // holds its four stage rates k1 .. k4. The radiation states z (zero at the start) take
    // their exponential step after the stages; `proj` holds their projections for the stage
    // forces.
    x.truncate(nb);
    let zlen = etd.map_or(0, |l| l.state_len());
    let (mut z, mut z_next) = (vec![0.0; zlen], vec![0.0; zlen]);
    let mut proj = vec![0.0; etd.map_or(0, |l| l.projections_len())];
    let mut u = vec![0.0; 3 * n];
    if let Some(l) = etd {
        l.project(&z, &mut proj);
    }
    let mut xs = vec![0.0; nb];
    let mut rates = vec![0.0; 4 * nb];
    let zero_a = vec![0.0; nn];
    for l in loads.iter_mut() {
        l.accepted(&Accepted { index: 0, t: 0.0, y: &x[..nn], v: &x[nn..2 * nn], a_previous: &zero_a })?;
    }
    for k in 0..=ns {
        if k % 2048 == 2047 && cancel() {
            return Err(FostError::Interrupted);
        }
        let t = k as f64 * h;
        if let Some(m) = mem.as_mut() {
            m.accept(k, &x[nn..2 * nn])?;
        }
        rows.ensure(2 * k, 3)?;
        drift.ensure(2 * k, 3)?;
        // Stage 1 at t_k: the state itself (recorded at output times).
        let (y, v) = (&x[..nn], &x[nn..2 * nn]);
        let st = Stage { t, step: k, fraction: 0.0, y, v };
        let record = k % spec.output_every == 0;
        let rad = Some(RadiationStage { index: 0, proj: &proj, v1: &[], v_prev: &[] }).filter(|_| etd.is_some());
        let exc = rows.exc(2 * k);
        ev.eval(&st, exc, drift.exc(2 * k), &x, rad, mem.as_ref(), &mut loads, &mut w, &mut rates[..nb], record);
        if record {
            rec.record(&sample(k / spec.output_every, t, y, v, &rates[nn..2 * nn], &w, rows.eta(2 * k)));
        }
        if k == ns {
            break;
        }
        // Stages 2 and 3 at t_k + h/2, stage 4 at t_k + h.
        for (stage, fraction) in [(1, 0.5), (2, 0.5), (3, 1.0)] {
            let (done, todo) = rates.split_at_mut(stage * nb);
            let ch = fraction * h;
            let prev = &done[(stage - 1) * nb..];
            for ((s, &xi), &ki) in xs.iter_mut().zip(&x).zip(prev) {
                *s = xi + ch * ki;
            }
            // A stage's velocity is its rate of y.
            let (v1, v_prev) = (&done[..n], &prev[..n]);
            let rad = Some(RadiationStage { index: stage, proj: &proj, v1, v_prev }).filter(|_| etd.is_some());
            let st = Stage { t: t + ch, step: k, fraction, y: &xs[..nn], v: &xs[nn..2 * nn] };
            let half = 2 * k + (2.0 * fraction) as usize;
            ev.eval(
                &st,
                rows.exc(half),
                drift.exc(half),
                &xs,
                rad,
                mem.as_ref(),
                &mut loads,
                &mut w,
                &mut todo[..nb],
                false,
            );
        }
        let (k1, rest) = rates.split_at(nb);
        let (k2, rest) = rest.split_at(nb);
        let (k3, k4) = rest.split_at(nb);
        for i in 0..nb {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if let Some(l) = etd {
            // The stage velocities are the rates of y.
            l.advance(&z, [&k1[..n], &k2[..n], &k3[..n], &k4[..n]], &mut u, &mut z_next, &mut proj);
            std::mem::swap(&mut z, &mut z_next);
        }
        if !all_finite(&x) {
            return Err(FostError::numerical(
                "RK4",
                format!("the state became non-finite at t = {:.6} s; dt = {h} s is too coarse for the system", t + h),
            ));
        }
        for l in loads.iter_mut() {
            l.accepted(&Accepted {
                index: k + 1,
                t: t + h,
                y: &x[..nn],
                v: &x[nn..2 * nn],
                a_previous: &rates[nn..2 * nn],
            })?;
        }
    }
    Ok(())
}

/// The time loop of a linear system: each step is one product with the closed-form RK4 step
/// matrix (`super::propagator`); the stage rates are evaluated only at output times, for the
/// recorded accelerations and force components.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn run_linear(
    lin: &LinearStep,
    ev: &Ctx,
    rows: &mut Rows,
    drift: &mut Rows,
    spec: &RunSpec,
    cancel: &(dyn Fn() -> bool + Sync),
    rec: &mut dyn Recorder,
    w: &mut Scratch,
    x0: Vec<f64>,
    constant: &[f64],
) -> Result<()> {
    let (n, nn, h, ns) = (ev.sys.spec.n, ev.sys.size(), ev.sys.spec.dt, spec.n_steps);
    let nx = lin.state_len();
    debug_assert_eq!(lin.n(), n);
    // Between output times, m steps at once (their exact composition, `super::propagator`).
    let composed = lin.composed(spec.output_every);
    let m = composed.as_ref().map_or(1, |c| c.0);
    // x: the shifted state X~ = X - Q2 g0 of `super::propagator`; xr: X at output times.
    let mut x = x0;
    let mut xr = vec![0.0; nx];
    let mut next = vec![0.0; lin.single().padded_len()];
    // a, -mu, -D v, -C y at output times (`LinearStep::observe`).
    let mut obs = vec![0.0; lin.observe().buffer_len()];
    // The forces g_j = r(t_j) (F_exc + F_mean + F_drift + F_const) of `Ctx::eval` (the radiation is in
    // the step matrix) on the half-step grid, a block of steps at a time (a multiple of m, so
    // that no composed step straddles two blocks): step k reads rows 2k and 2k + 1, m steps
    // rows 2k .. 2k + 2m, contiguous.
    let block = LINEAR_BLOCK.div_ceil(m) * m;
    let mut gbuf = vec![0.0; (2 * block + 1) * n];
    let mut k = 0;
    let mut polled = 0;
    loop {
        if k >= polled + 2048 {
            polled = k;
            if cancel() {
                return Err(FostError::Interrupted);
            }
        }
        let t = k as f64 * h;
        let kb = k % block;
        if kb == 0 {
            fill_forces(ev, rows, drift, constant, k, block.min(ns - k), &mut gbuf)?;
            if k == 0 {
                lin.unshift(&mut x, &gbuf[..n]);
            }
        }
        if k % spec.output_every == 0 {
            let g0 = &gbuf[2 * kb * n..(2 * kb + 1) * n];
            lin.observe().apply(&x, g0, &mut xr, &mut obs);
            let [e, d, c, ..] = &mut w.comp[..] else { unreachable!("COMPONENTS has more than three") };
            external_components(ev, rows, drift, constant, k, [e, d, c]);
            for (c, part) in [(3, 1), (4, 2), (6, 3)] {
                w.comp[c].copy_from_slice(lin.observe().part(&obs, part));
            }
            let a = lin.observe().part(&obs, 0);
            rec.record(&sample(k / spec.output_every, t, &xr[..nn], &xr[nn..2 * nn], a, w, rows.eta(2 * k)));
        }
        if k == ns {
            break;
        }
        // k is a multiple of m whenever the previous steps were composed ones.
        let steps = match composed.as_deref() {
            Some((m, prod)) if k % m == 0 && k + m <= ns => {
                prod.apply(&x, &gbuf[2 * kb * n..(2 * kb + 2 * m) * n], &mut next);
                *m
            }
            _ => {
                lin.single().apply(&x, &gbuf[2 * kb * n..(2 * kb + 2) * n], &mut next);
                1
            }
        };
        x.copy_from_slice(&next[..nx]);
        k += steps;
        if !all_finite(&x[..2 * nn]) {
            return Err(FostError::numerical(
                "RK4",
                format!(
                    "the state became non-finite by t = {:.6} s; dt = {h} s is too coarse for the system",
                    k as f64 * h
                ),
            ));
        }
    }
    Ok(())
}

/// The forces g_j = r(t_j) (F_exc + F_mean + F_drift + F_const) of `Ctx::eval` (the
/// radiation is in the closed-form step) on the half-step grid from step k, for `steps` steps:
/// rows 2k .. 2 (k + steps) into `gbuf` (n each; step k + i reads rows 2i and 2i + 1).
fn fill_forces(
    ev: &Ctx,
    rows: &mut Rows,
    drift: &mut Rows,
    constant: &[f64],
    k: usize,
    steps: usize,
    gbuf: &mut [f64],
) -> Result<()> {
    let (n, h) = (ev.sys.spec.n, ev.sys.spec.dt);
    let count = 2 * steps + 1;
    rows.ensure(2 * k, count)?;
    drift.ensure(2 * k, count)?;
    for (r, g) in gbuf.chunks_exact_mut(n).take(count).enumerate() {
        // The stage times of `run_any`: t_k and t_k + h/2.
        let tj = (k + r / 2) as f64 * h + if r % 2 == 1 { 0.5 * h } else { 0.0 };
        let rj = ramp(tj, ev.ramp);
        let (exc, fd) = (rows.exc(2 * k + r), drift.exc(2 * k + r));
        for i in 0..n {
            g[i] = rj * (exc[i] + ev.mean[i] + fd[i] + constant[i]);
        }
    }
    Ok(())
}

/// The components of `Ctx::eval`'s recording that the closed forms take from the forcing at
/// step k (excitation, mean and drift, constant; the others are theirs or zero).
/// Into the first n entries of `out`'s three slices.
#[inline(always)]
fn external_components(ev: &Ctx, rows: &Rows, drift: &Rows, constant: &[f64], k: usize, out: [&mut [f64]; 3]) {
    let (n, h) = (ev.sys.spec.n, ev.sys.spec.dt);
    let r = ramp(k as f64 * h, ev.ramp);
    let (exc, fd) = (rows.exc(2 * k), drift.exc(2 * k));
    let [e, d, c] = out;
    for i in 0..n {
        e[i] = r * exc[i];
        d[i] = r * (ev.mean[i] + fd[i]);
        c[i] = r * constant[i];
    }
}

/// The time loop of a linear system in the eigenbasis of its step (`super::modal`): per block
/// of steps, the inputs of all its steps in one product, the chain of modal coordinates, and
/// what its output steps record in a few products, handed to the recorder as one [`Block`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn run_modal(
    lin: &LinearStep,
    modal: &ModalStep,
    ev: &Ctx,
    rows: &mut Rows,
    drift: &mut Rows,
    spec: &RunSpec,
    cancel: &(dyn Fn() -> bool + Sync),
    rec: &mut dyn Recorder,
    w: &mut Scratch,
    x0: Vec<f64>,
    constant: &[f64],
) -> Result<()> {
    let (n, nn, h, ns) = (ev.sys.spec.n, ev.sys.size(), ev.sys.spec.dt, spec.n_steps);
    let (nx, every) = (lin.state_len(), spec.output_every);
    let block = LINEAR_BLOCK;
    let mut gbuf = vec![0.0; (2 * block + 1) * n];
    // Modal coordinates; per block: the inputs, the coordinates before each step (and the
    // last one), what its output steps record, their times, external forces and elevations.
    let mut inputs = vec![0.0; block * nx];
    let mut states = vec![0.0; (block + 1) * nx];
    let most = block / every + 2;
    let mut out = Recorded::new(most, nn);
    let mut external = [vec![0.0; most * nn], vec![0.0; most * nn], vec![0.0; most * nn]];
    let (mut times, mut eta) = (Vec::with_capacity(most), Vec::with_capacity(most));
    let (damped, restored, radiated) = modal.has();
    let (mut k, mut polled) = (0, 0);
    loop {
        if k >= polled + 2048 {
            polled = k;
            if cancel() {
                return Err(FostError::Interrupted);
            }
        }
        let steps = block.min(ns - k);
        fill_forces(ev, rows, drift, constant, k, steps, &mut gbuf)?;
        if k == 0 {
            let mut xs = x0.clone();
            lin.unshift(&mut xs, &gbuf[..n]);
            modal.coordinates(&xs, &mut states[..nx]);
        } else {
            // The coordinates at the block's start: the last row of the block before.
            states.copy_within(block * nx..(block + 1) * nx, 0);
        }
        modal.inputs(&gbuf, steps, &mut inputs);
        modal.march(&inputs, steps, &mut states);
        // The last block also records the final time (row `steps`).
        let last = k + steps == ns;
        if !all_finite(&states[steps * nx..(steps + 1) * nx]) {
            return Err(FostError::numerical(
                "RK4",
                format!(
                    "the state became non-finite by t = {:.6} s; dt = {h} s is too coarse for the system",
                    (k + steps) as f64 * h
                ),
            ));
        }
        // Output steps k + first, k + first + every, .. up to the block's end (inclusive at
        // the last block).
        let first = (every - k % every) % every;
        let end = if last { steps + 1 } else { steps };
        let count = if first < end { (end - first).div_ceil(every) } else { 0 };
        if count > 0 {
            let (sx, sg) = (&states[first * nx..], &gbuf[2 * first * n..]);
            modal.record(sx, every, sg, 2 * n * every, count, &mut out);
            times.clear();
            eta.clear();
            for q in 0..count {
                let kk = k + first + q * every;
                let [e, d, c] = &mut external;
                let at = q * nn..(q + 1) * nn;
                external_components(
                    ev,
                    rows,
                    drift,
                    constant,
                    kk,
                    [&mut e[at.clone()], &mut d[at.clone()], &mut c[at]],
                );
                times.push(kk as f64 * h);
                eta.extend(rows.eta(2 * kk));
            }
            let c = count * nn;
            let forces: Vec<Option<&[f64]>> = (0..w.comp.len())
                .map(|comp| match comp {
                    0..=2 => Some(&external[comp][..c]),
                    3 => radiated.then_some(&out.mu[..c]),
                    4 => damped.then_some(&out.dv[..c]),
                    6 => restored.then_some(&out.cy[..c]),
                    _ => None,
                })
                .collect();
            let elevation = (eta.len() == count).then_some(&eta[..]);
            let b = Block {
                index: (k + first) / every,
                time: &times,
                y: &out.y[..c],
                v: &out.v[..c],
                a: &out.a[..c],
                forces: &forces,
                elevation,
            };
            if !rec.record_block(&b) {
                // One sample per row, its forces through the scratch space (the others zero).
                for (q, &t) in times.iter().enumerate() {
                    for (comp, f) in w.comp.iter_mut().zip(&forces) {
                        if let Some(f) = f {
                            comp.copy_from_slice(&f[q * nn..(q + 1) * nn]);
                        }
                    }
                    let r = q * nn..(q + 1) * nn;
                    let (y, v, a) = (&b.y[r.clone()], &b.v[r.clone()], &b.a[r]);
                    rec.record(&sample(b.index + q, t, y, v, a, w, elevation.map(|e| e[q])));
                }
            }
        }
        if last {
            return Ok(());
        }
        k += steps;
    }
}

/// The output sample `index` at time t: state, acceleration, and the forces and tensions the
/// stage evaluation left in `w`.
fn sample<'a>(
    index: usize,
    t: f64,
    y: &'a [f64],
    v: &'a [f64],
    a: &'a [f64],
    w: &'a Scratch,
    elevation: Option<f64>,
) -> Sample<'a> {
    let l = &w.lines;
    Sample {
        index,
        t,
        y,
        v,
        a,
        forces: &w.comp,
        tensions: &l.tension,
        anchor_tensions: &l.anchor_tension,
        anchor_uplift: &l.uplift,
        laid_lengths: &l.laid,
        connector_tensions: &w.ctens,
        elevation,
    }
}

/// g += c, entry by entry (over the shorter of the two).
#[inline(always)]
fn add(g: &mut [f64], c: &[f64]) {
    for (gi, ci) in g.iter_mut().zip(c) {
        *gi += ci;
    }
}

/// True when every entry is finite: x * 0 is 0 for a finite x and NaN for an infinite or NaN
/// one, so the sum is exactly 0 only then (branch-free, unlike a short-circuiting search).
pub(crate) fn all_finite(x: &[f64]) -> bool {
    // Four partial sums: a short dependency chain.
    let mut s = [0.0; 4];
    let mut chunks = x.chunks_exact(4);
    for c in &mut chunks {
        for l in 0..4 {
            s[l] += c[l] * 0.0;
        }
    }
    let tail = chunks.remainder().iter().fold(0.0, |t, &xi| t + xi * 0.0);
    s[0] + s[1] + s[2] + s[3] + tail == 0.0
}
