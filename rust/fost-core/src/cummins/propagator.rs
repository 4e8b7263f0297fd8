//! The step of a *linear* system in closed form.
//!
//! When every force is linear in the state (no mooring springs or connectors, whose geometry is
//! exact and so non-linear, no quadratic damping, no extra loads) and the radiation is a
//! state-space realisation (or absent), the whole rate is X' = A X + B g(t) with
//! X = [y, v, z] (coordinates, velocities, radiation states) and g the external hull forces.
//! The integrator's step (classical RK4 on y and v, the exponential weights of `super::etd` on
//! z, with the linear part L = diag(0, 0, A_s) and N = A - L),
//!
//!   k1 = N X + B g0,              k2 = N (F X + h/2 Φ k1) + B g½,
//!   k3 = N (F X + h/2 Φ k2) + B g½,  k4 = N (E X + h/2 (F - I) Φ k1 + h Φ k3) + B g1,
//!   X+ = E X + h (b1 k1 + b2 (k2 + k3) + b4 k4)
//!
//! (on y and v, E, F and Φ are the identity and b1, b2, b4 RK4's 1/6, 1/3, 1/6; on z they are
//! the matrices of `super::etd`), is linear in X and the three forces, so it is exactly
//!
//!   X+ = P X + Q0 g0 + Q1 g½ + Q2 g1,   Q2 = h/6 B
//!
//! (B acts on the velocity rows only, where b4 is 1/6). P, Q0 and Q1 are formed once by
//! running the step on the columns of [X | g0 | g½ | g1] (matrix products of the size of the
//! state, [`LinearStep::new`]); without radiation states they are RK4's stability polynomial,
//! P = I + hA + (hA)²/2 + (hA)³/6 + (hA)⁴/24 (Hairer, Norsett & Wanner 1993, *Solving Ordinary
//! Differential Equations I*, sec. II.1).
//!
//! This is the same step as the stages' (same order, same stability, same answer up to rounding). The
//! integrator carries the shifted state X~ = X - Q2 g0 (g0 the force at the step's start), for
//! which the step reads
//!
//!   X~+ = P X~ + (P Q2 + Q0) g0 + Q1 g½,
//!
//! one dense matrix-vector product of [P | P Q2 + Q0 | Q1] with [X~; g0; g½] instead of four
//! stage evaluations: the product streams through registers with no data-dependent indexing.
//! X = X~ + Q2 g0 is formed only at output times. Between output times the integrator may take
//! m steps at once with the exact composition of m such steps,
//!
//!   X~(k+m) = P^m X~(k) + sum_{i<m} P^(m-1-i) G [g0; g½](k+i),   G = [P Q2 + Q0 | Q1],
//!
//! whose inputs are consecutive rows of the half-step force table, so m steps cost one product
//! with nx + 2 m n columns instead of m products with nx + 2 n columns.
//!
//! Where P has a well-conditioned eigenbasis the run takes the same step in modal coordinates
//! instead (`super::modal`, chosen by [`LinearStep::modal_pays`]): O(nx) per step on the chain,
//! the inputs and the recorded quantities as matrix products over blocks of steps, so that
//! recording every step costs no matrix-vector product per step.
//!
//! Output. What a run records besides X and the forces g is read off the rates of `Ctx::eval`
//! at X = X~ + Q2 g0, whose only non-zero rows are the velocity rows (y and z are y~ and z~,
//! v = v~ + Q2_v g0), block by block: the radiation force -mu = -(Cs z + Ds v) (the
//! realisation's output, n x (nz + n)), the linear damping -D v and the restoring force -C y
//! (nn x nn each, left out when zero), and the acceleration from the equation of motion
//! M a = g0 - mu - D v - C y (the Cummins equation of the module docs of `cummins`, the rate v'
//! of `Ctx::eval`), a = M^-1 (g0 - mu - D v - C y) with the M^-1 of `System::cols`. Each block
//! is a small product like the step's (register-blocked, zero columns skipped): O(n nz + nn^2)
//! multiply-adds per output time, 272 (rows padded to chunks of 8) for 6 coupled DOFs with 16
//! dense radiation states, C and no D, where the same quantities as one product of
//! [O | O Q2 + F] (4 nn rows, nx + n columns; O, F the rows of A and B that give them) cost
//! 816. The result equals the stage evaluation to rounding (tests hold them to 1e-12 of each
//! series' largest value).

use super::etd::StepMatrices;
use super::modal::ModalStep;
use super::system::{Radiation, System};
use std::sync::{Arc, Mutex};

/// Lanes per column chunk: the accumulator of one chunk fills one AVX-512 (or two AVX2)
/// registers.
const LANES: usize = 8;

/// Chunks of rows accumulated at once by the AVX product: 2 registers each, 12 of the 16.
#[cfg(target_arch = "x86_64")]
const AVX_GROUP: usize = 6;

/// Accumulator sets of [`Product::apply_narrow`]: three chains hide the latency of the additions.
const NARROW_SETS: usize = 3;

/// Largest number of steps composed into one product (the matrix has nx + 2 m n columns).
const MAX_STEPS: usize = 16;

/// Cost model of one step, for [`LinearStep::pays`]: the closed form costs about
/// `CLOSED_NS_PER_MADD` per multiply-add of its products (a dense nx x (nx + 2 m n) matrix per
/// m steps, streamed from the L2 cache once nx passes ~60); the four stages cost
/// `STAGE_NS_PER_STEP` of fixed work (stage bookkeeping, four force sums) plus
/// `STAGE_NS_PER_MADD` per multiply-add of their rates (sparse, cache-resident). Fitted on two
/// systems whose costs bracket the crossover, recording cost and wave synthesis subtracted
/// (`benches/bench_coupled.py`, 1-hour runs, AMD EPYC, 2026-12-17): the fully coupled hull
/// (16 shared states: closed form 0.2 to 0.5 ns per multiply-add, four stages 1.4 us per step)
/// and RM3's float (98 per-pair states: 0.3 ns; 1.8 us). Only the choice near the crossover
/// depends on the machine, where both loops cost about the same.
const CLOSED_NS_PER_MADD: f64 = 0.3;
const STAGE_NS_PER_STEP: f64 = 1000.0;
const STAGE_NS_PER_MADD: f64 = 0.22;
/// The modal step's cost per multiply-add of its products (matrix-matrix over blocks of 256
/// steps, faer's register-blocked kernels, and a chain of independent 1 x 1 and 2 x 2
/// updates): about half the dense matrix-vector product's (the coupled hull recorded every
/// step, 2026-12-18: 1616 modal multiply-adds per step, whole runs 0.81 to 0.88 us/step,
/// against 1392 dense ones, 1.06 to 1.10 us/step, synthesis and recording in both; set, not
/// fitted: the choice matters only near the crossover).
const MODAL_NS_PER_MADD: f64 = 0.15;

/// The closed-form step of a linear system (module docs): the one-step product, an
/// optional m-step product, and Q2 for the state shift.
#[derive(Debug)]
pub(crate) struct LinearStep {
    /// State size nx = 2 (n + m) + nz.
    nx: usize,
    /// Hull DOFs n (the length of each force g).
    n: usize,
    /// [P | G]: one step.
    single: Product,
    /// The recorded quantities at output times ([`LinearStep::observe`]).
    observe: Observation,
    /// The m-step composition for output every `output_every` steps, built on demand by
    /// [`LinearStep::composed`].
    p: Vec<f64>,
    g: Vec<f64>,
    /// The m-step products made so far, by output interval: built once per prepared system
    /// and interval, shared by all its runs (an ensemble's included).
    composed: Mutex<Vec<(usize, Option<Arc<Composed>>)>>,
    /// Multiply-adds of one step's four stage evaluations (with the radiation states' step).
    stage_madds: usize,
    /// Take the closed form whatever the cost model says (tests of the two loops' agreement).
    pub(crate) always: bool,
    /// The step in the eigenbasis of P (`super::modal`), where it is well conditioned.
    pub(crate) modal: Option<ModalStep>,
}

/// m and the m-step product [P^m | P^(m-1) G | ... | G].
pub(crate) type Composed = (usize, Product);

impl LinearStep {
    /// The closed-form step of `sys`, or None when the system has a non-linear force (then the
    /// integrator evaluates the four stages). `sm`: the radiation states' step matrices (those
    /// of the system's `EtdStep`), when its radiation is a state-space realisation.
    pub(crate) fn new(sys: &System, sm: Option<&StepMatrices>) -> Option<Self> {
        let s = &sys.spec;
        if !(s.springs.is_empty()
            && s.catenaries.is_empty()
            && s.connectors.is_empty()
            && s.quadratic_damping.is_none()
            && s.loads.is_empty())
        {
            return None;
        }
        let (n, nn, h) = (s.n, sys.size(), s.dt);
        let ss = match &s.radiation {
            Radiation::StateSpace(ss) => Some(ss.dense()),
            Radiation::None => None,
            Radiation::Convolution(_) => return None,
        };
        let nz = ss.as_ref().map_or(0, |d| d.nz);
        let nx = 2 * nn + nz;
        // A (nx x nx) and B (nx x n), row-major, from the rates of `Ctx::eval`:
        // y' = v; v' = M^-1 (g - C y - D v - mu); mu = Cs z + Ds v; z' = As z + Bs v.
        let minv = |i: usize, j: usize| sys.cols[j * nn + i];
        let mut a = vec![0.0; nx * nx];
        let mut b = vec![0.0; nx * n];
        for i in 0..nn {
            a[i * nx + nn + i] = 1.0;
            for j in 0..nn {
                // -M^-1 C and -M^-1 D are the columns nn.. of `sys.cols`.
                a[(nn + i) * nx + j] = sys.cols[(nn + j) * nn + i];
                a[(nn + i) * nx + nn + j] = sys.cols[(2 * nn + j) * nn + i];
            }
            for j in 0..n {
                b[(nn + i) * n + j] = minv(i, j);
            }
        }
        if let Some(d) = &ss {
            for i in 0..nn {
                for k in 0..n {
                    let mik = minv(i, k);
                    if mik == 0.0 {
                        continue;
                    }
                    for j in 0..nz {
                        a[(nn + i) * nx + 2 * nn + j] -= mik * d.c[k * nz + j];
                    }
                    for j in 0..n {
                        a[(nn + i) * nx + nn + j] -= mik * d.d[k * n + j];
                    }
                }
            }
            for r in 0..nz {
                for j in 0..n {
                    a[(2 * nn + r) * nx + nn + j] = d.b[r * n + j];
                }
            }
        }
        // The exponential RK4 step (`super::etd`) with the linear rate N X + B g, N = A
        // without the radiation states' own A_s (taken by the exponential weights): each
        // quantity as a matrix over [X | g0 | g½ | g1], nx + 3 n columns. On y and v every
        // weight is RK4's own (E = F = Φ = I, b = 1/6, 1/3, 1/6).
        let wide = nx + 3 * n;
        // diag(body I (y and v), matrix `which` of the states' step (z)).
        let lift = |which: usize, body: f64| {
            let mut m = eye(nx, body);
            if let Some(sm) = sm {
                let zm = sm.dense(&sm.m[which]);
                for i in 0..nz {
                    m[(2 * nn + i) * nx + 2 * nn..(2 * nn + i + 1) * nx].copy_from_slice(&zm[i * nz..(i + 1) * nz]);
                }
            }
            m
        };
        let (e, f, pp) = (lift(StepMatrices::E, 1.0), lift(StepMatrices::F, 1.0), lift(StepMatrices::PHI, 1.0));
        let (b1, b2, b4) =
            (lift(StepMatrices::B1, 1.0 / 6.0), lift(StepMatrices::B2, 1.0 / 3.0), lift(StepMatrices::B4, 1.0 / 6.0));
        let input = |slot: usize| {
            let mut m = vec![0.0; nx * wide];
            for i in 0..nx {
                m[i * wide + nx + slot * n..i * wide + nx + (slot + 1) * n].copy_from_slice(&b[i * n..(i + 1) * n]);
            }
            m
        };
        let mut x0 = vec![0.0; nx * wide];
        (0..nx).for_each(|i| x0[i * wide + i] = 1.0);
        let axpy = |c: f64, x: &[f64], y: &[f64]| x.iter().zip(y).map(|(xi, yi)| c * xi + yi).collect::<Vec<f64>>();
        let mul = |l: &[f64], r: &[f64]| matmul(l, r, nx, wide);
        let rate = |x: &[f64], slot: usize| axpy(1.0, &mul(&a, x), &input(slot));
        let (fx0, ex0) = (mul(&f, &x0), mul(&e, &x0));
        // X2 = F X + h/2 Φ k1, X3 = F X + h/2 Φ k2, X4 = E X + h/2 (F - I) Φ k1 + h Φ k3.
        let k1 = rate(&x0, 0);
        let pk1 = mul(&pp, &k1);
        let k2 = rate(&axpy(0.5 * h, &pk1, &fx0), 1);
        let k3 = rate(&axpy(0.5 * h, &mul(&pp, &k2), &fx0), 1);
        let fpk1 = axpy(-1.0, &pk1, &mul(&f, &pk1));
        let x4 = axpy(h, &mul(&pp, &k3), &axpy(0.5 * h, &fpk1, &ex0));
        let k4 = rate(&x4, 2);
        // X+ = E X + h (b1 k1 + b2 (k2 + k3) + b4 k4)
        let sum = axpy(1.0, &mul(&b1, &k1), &axpy(1.0, &mul(&b2, &axpy(1.0, &k2, &k3)), &mul(&b4, &k4)));
        let step = axpy(h, &sum, &ex0);
        let cols = |lo: usize, hi: usize| {
            (0..nx).flat_map(|i| step[i * wide + lo..i * wide + hi].iter().copied()).collect::<Vec<f64>>()
        };
        let (p, q0, q1) = (cols(0, nx), cols(nx, nx + n), cols(nx + n, nx + 2 * n));
        let q2: Vec<f64> = b.iter().map(|x| h / 6.0 * x).collect();
        debug_assert!(cols(nx + 2 * n, wide).iter().zip(&q2).all(|(x, y)| (x - y).abs() <= 1e-15 * y.abs()));
        let pq2 = matmul(&p, &q2, nx, n);
        // G = [P Q2 + Q0 | Q1] (nx x 2n, row-major).
        let mut g = vec![0.0; nx * 2 * n];
        for i in 0..nx {
            for j in 0..n {
                g[i * 2 * n + j] = pq2[i * n + j] + q0[i * n + j];
                g[i * 2 * n + n + j] = q1[i * n + j];
            }
        }
        let single = Product::new(nx, &[&p, &g], &[nx, 2 * n]);
        debug_assert!(q2.iter().enumerate().all(|(k, &q)| q == 0.0 || (nn * n..2 * nn * n).contains(&k)));
        let observe = Observation::new(sys, ss, &q2[nn * n..2 * nn * n]);
        // Per step: the radiation states' step (`super::etd`); per stage: the acceleration
        // M^-1 (g - C y - D v) over its non-zero columns, the force sum and the RK4
        // combinations of the 2 nn body states.
        let rates = sys.radiation_step.as_ref().map_or(0, |st| st.madds());
        let stage_madds = rates + 4 * (nn * sys.active_force.len() + sys.state_terms.len() + n + 4 * nn);
        let composed = Mutex::new(Vec::new());
        let modal = ModalStep::new(&p, &g, nx, n, &observe, sys);
        Some(LinearStep { nx, n, single, observe, p, g, composed, stage_madds, always: false, modal })
    }

    /// Whether the closed form is the cheaper loop for output every `every` steps: its products
    /// (m steps per product, plus the observation's blocks at each output time, O(n nz + nn^2)
    /// multiply-adds: [`Observation`]) against the four stage evaluations per step, by the cost
    /// model of [`CLOSED_NS_PER_MADD`]. A large realisation
    /// recorded every step takes the stages: its dense one-step matrix costs O(nx^2) per step,
    /// the stages O(nnz) (RM3's float, 98 states: 16 500 against 3 900 multiply-adds).
    pub(crate) fn pays(&self, every: usize) -> bool {
        if self.always {
            return true;
        }
        CLOSED_NS_PER_MADD * self.closed_madds(every) <= self.stage_ns()
    }

    /// The modal step (`super::modal`) for output every `every` steps, where there is one and
    /// it costs less than both the dense closed form and the stages: its products are
    /// matrix-matrix ones, [`MODAL_NS_PER_MADD`] each.
    pub(crate) fn modal_pays(&self, every: usize) -> Option<&ModalStep> {
        let m = self.modal.as_ref()?;
        let cost = MODAL_NS_PER_MADD * m.madds(every) as f64;
        let dense = CLOSED_NS_PER_MADD * self.closed_madds(every);
        Some(m).filter(|_| self.always || (cost <= dense && cost <= self.stage_ns()))
    }

    /// Multiply-adds per step of the dense closed form for output every `every` steps.
    fn closed_madds(&self, every: usize) -> f64 {
        let m = steps_per_product(every);
        let step = if m == 1 { self.single.madds() } else { self.single.ld * (self.nx + 2 * self.n * m) };
        step as f64 / m as f64 + self.observe.madds() as f64 / every as f64
    }

    /// The cost model's ns per step of the four stages.
    fn stage_ns(&self) -> f64 {
        STAGE_NS_PER_STEP + STAGE_NS_PER_MADD * self.stage_madds as f64
    }

    /// The observation at output times (module docs, "Output"; [`Observation::apply`]).
    pub(crate) fn observe(&self) -> &Observation {
        &self.observe
    }

    /// The m-step product for output every `every` steps: m the largest divisor of `every` up
    /// to [`MAX_STEPS`]; None when that is 1. Made on the first request for `every`, then
    /// shared.
    pub(crate) fn composed(&self, every: usize) -> Option<Arc<Composed>> {
        // A poisoned lock only means another run panicked while building: the cache stays
        // valid (entries are pushed whole), so take it anyway.
        let mut cache = self.composed.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, c)) = cache.iter().find(|(e, _)| *e == every) {
            return c.clone();
        }
        let c = self.build_composed(every).map(Arc::new);
        cache.push((every, c.clone()));
        c
    }

    fn build_composed(&self, every: usize) -> Option<Composed> {
        let m = Some(steps_per_product(every)).filter(|&m| m > 1)?;
        let (nx, n2) = (self.nx, 2 * self.n);
        // Blocks [P^m | P^(m-1) G | ... | P G | G], built from the right.
        let mut blocks: Vec<Vec<f64>> = Vec::with_capacity(m + 1);
        let mut pk = eye(nx, 1.0);
        for _ in 0..m {
            blocks.push(matmul(&pk, &self.g, nx, n2));
            pk = matmul(&self.p, &pk, nx, nx);
        }
        blocks.reverse();
        let mut parts: Vec<&[f64]> = vec![&pk];
        parts.extend(blocks.iter().map(|b| &b[..]));
        let mut widths = vec![nx];
        widths.extend(std::iter::repeat_n(n2, m));
        Some((m, Product::new(nx, &parts, &widths)))
    }

    /// x -= Q2 g0: from the state X to the shifted state X~ (once per run; the way back at
    /// output times is [`Observation::apply`]'s).
    pub(crate) fn unshift(&self, x: &mut [f64], g0: &[f64]) {
        let o = &self.observe;
        let mut dv = vec![0.0; o.shift.padded_len()];
        o.shift.apply(g0, &[], &mut dv);
        x[o.nn..2 * o.nn].iter_mut().zip(&dv).for_each(|(xi, d)| *xi -= d);
    }

    /// State size nx (the length of X).
    pub(crate) fn state_len(&self) -> usize {
        self.nx
    }

    /// Hull DOFs n.
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    /// The one-step product: out = P x + G [g0; g½].
    pub(crate) fn single(&self) -> &Product {
        &self.single
    }
}

/// Steps m per product for output every `every` steps: the largest divisor of `every` up to
/// [`MAX_STEPS`] (1: one step at a time).
fn steps_per_product(every: usize) -> usize {
    (2..=MAX_STEPS.min(every)).rev().find(|m| every.is_multiple_of(*m)).unwrap_or(1)
}

/// out = M_x x + M_g g for a state x (nx) and inputs g: the matrix column-major with the column
/// length padded to a multiple of [`LANES`], only its non-zero columns accumulated.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Product {
    nx: usize,
    /// Padded column length (a multiple of LANES, >= the rows).
    ld: usize,
    /// Columns of ld / LANES chunks each: the nx state columns, then the input columns.
    mat: Vec<[f64; LANES]>,
    /// Non-zero state columns (j < nx) and input columns (j >= nx).
    active_state: Vec<usize>,
    active_input: Vec<usize>,
}

impl Product {
    /// From row-major blocks of nx rows and the given widths, side by side.
    fn new(nx: usize, blocks: &[&[f64]], widths: &[usize]) -> Self {
        Self::with_rows(nx, nx, blocks, widths)
    }

    /// From row-major blocks of `rows` rows and the given widths, side by side, the first nx
    /// columns multiplying the state.
    fn with_rows(rows: usize, nx: usize, blocks: &[&[f64]], widths: &[usize]) -> Self {
        let ld = rows.div_ceil(LANES) * LANES;
        let ncol: usize = widths.iter().sum();
        let mut mat = vec![0.0; ld * ncol];
        let mut first = 0;
        for (blk, &w) in blocks.iter().zip(widths) {
            for i in 0..rows {
                for j in 0..w {
                    mat[(first + j) * ld + i] = blk[i * w + j];
                }
            }
            first += w;
        }
        let active: Vec<usize> = (0..ncol).filter(|&j| mat[j * ld..(j + 1) * ld].iter().any(|&x| x != 0.0)).collect();
        let (active_state, active_input) = active.iter().partition(|&&j| j < nx);
        let mat = mat.chunks_exact(LANES).map(|c| <[f64; LANES]>::try_from(c).expect("LANES entries")).collect();
        Product { nx, ld, mat, active_state, active_input }
    }

    /// Multiply-adds of one [`Product::apply`] (its non-zero columns of `ld` rows).
    fn madds(&self) -> usize {
        self.ld * (self.active_state.len() + self.active_input.len())
    }

    /// Padded length of the output of [`Product::apply`].
    pub(crate) fn padded_len(&self) -> usize {
        self.ld
    }

    /// out[..ld] = M_x x + M_g g.
    #[inline(always)]
    pub(crate) fn apply(&self, x: &[f64], g: &[f64], out: &mut [f64]) {
        // A register-resident accumulator for the sizes of one and two bodies with their
        // radiation states (up to 128 states); larger systems accumulate in memory.
        macro_rules! fixed {
            ($($c:literal)*) => {
                match self.ld / LANES {
                    $($c => return self.apply_fixed::<$c>(x, g, out),)*
                    _ => {}
                }
            };
        }
        fixed!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
        let nc = self.ld / LANES;
        let out = &mut out[..self.ld];
        out.fill(0.0);
        let mut madd = |j: usize, s: f64| {
            for (o, c) in out.chunks_exact_mut(LANES).zip(&self.mat[j * nc..(j + 1) * nc]) {
                for l in 0..LANES {
                    o[l] += c[l] * s;
                }
            }
        };
        self.active_state.iter().for_each(|&j| madd(j, x[j]));
        self.active_input.iter().for_each(|&j| madd(j, g[j - self.nx]));
    }

    /// out[..LANES] = M x for a product of at most [`LANES`] rows and no input columns (the
    /// blocks of [`Observation`]): the columns go to [`NARROW_SETS`] accumulators in turn, so
    /// that successive additions do not wait on each other (one chunk of rows is one chain of
    /// dependent additions in [`Product::apply`]), and the sets are summed in a fixed order at
    /// the end. Separate multiply and add; the AVX and portable loops give identical results.
    #[inline(always)]
    pub(crate) fn apply_narrow(&self, x: &[f64], out: &mut [f64]) {
        debug_assert!(self.ld == LANES && self.active_input.is_empty());
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX, checked just above.
            return unsafe { self.apply_narrow_avx(x, out) };
        }
        let mut acc = [[0.0; LANES]; NARROW_SETS];
        let mut groups = self.active_state.chunks_exact(NARROW_SETS);
        let madd = |a: &mut [f64; LANES], j: usize| {
            for l in 0..LANES {
                a[l] += self.mat[j][l] * x[j];
            }
        };
        for grp in &mut groups {
            for (a, &j) in acc.iter_mut().zip(grp) {
                madd(a, j);
            }
        }
        for (a, &j) in acc.iter_mut().zip(groups.remainder()) {
            madd(a, j);
        }
        for l in 0..LANES {
            out[l] = acc[0][l] + acc[1][l] + acc[2][l];
        }
    }

    /// [`Product::apply_narrow`] with the accumulators in AVX registers (two per set).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn apply_narrow_avx(&self, x: &[f64], out: &mut [f64]) {
        use std::arch::x86_64::{
            __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd,
        };
        #[inline(always)]
        fn madd(a: &mut [__m256d; 2], c: &[f64; LANES], s: f64) {
            // SAFETY: AVX is enabled in the only caller; a chunk holds 8 doubles (two
            // unaligned 4-lane loads).
            unsafe {
                let s = _mm256_set1_pd(s);
                let (lo, hi) = (_mm256_loadu_pd(c.as_ptr()), _mm256_loadu_pd(c.as_ptr().add(4)));
                a[0] = _mm256_add_pd(a[0], _mm256_mul_pd(lo, s));
                a[1] = _mm256_add_pd(a[1], _mm256_mul_pd(hi, s));
            }
        }
        let mut acc = [[_mm256_setzero_pd(); 2]; NARROW_SETS];
        let mut groups = self.active_state.chunks_exact(NARROW_SETS);
        for grp in &mut groups {
            for (a, &j) in acc.iter_mut().zip(grp) {
                madd(a, &self.mat[j], x[j]);
            }
        }
        for (a, &j) in acc.iter_mut().zip(groups.remainder()) {
            madd(a, &self.mat[j], x[j]);
        }
        for h in 0..2 {
            let sum = _mm256_add_pd(_mm256_add_pd(acc[0][h], acc[1][h]), acc[2][h]);
            // SAFETY: `out` holds at least LANES doubles.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr().add(4 * h), sum) };
        }
    }

    #[inline(always)]
    fn column<const C: usize>(&self, j: usize) -> &[[f64; LANES]; C] {
        self.mat[j * C..(j + 1) * C].try_into().expect("C chunks per column")
    }

    #[inline(always)]
    fn apply_fixed<const C: usize>(&self, x: &[f64], g: &[f64], out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU supports AVX-512F and FMA, checked just above.
            unsafe {
                // Independent accumulator sets shorten the chains of dependent additions; as
                // many as the 32 registers hold (2 H C <= 16 leaves room for the operands).
                return match C {
                    1 | 2 => self.apply_avx512::<C, 4>(x, g, out),
                    3 | 4 => self.apply_avx512::<C, 2>(x, g, out),
                    _ => self.apply_avx512::<C, 1>(x, g, out),
                };
            }
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX, checked just above.
            return unsafe { self.apply_avx::<C>(x, g, out) };
        }
        let mut acc = [[0.0; LANES]; C];
        let mut madd = |j: usize, s: f64| {
            for (a, c) in acc.iter_mut().zip(self.column::<C>(j)) {
                for l in 0..LANES {
                    a[l] += c[l] * s;
                }
            }
        };
        self.active_state.iter().for_each(|&j| madd(j, x[j]));
        self.active_input.iter().for_each(|&j| madd(j, g[j - self.nx]));
        for (o, a) in out.chunks_exact_mut(LANES).zip(&acc) {
            o.copy_from_slice(a);
        }
    }

    /// [`Product::apply_fixed`] with the accumulators in AVX-512 registers: H sets for the
    /// state columns and H for the input columns, each column going to the next set in turn,
    /// so that successive additions do not wait on each other; fused multiply-adds; the sets
    /// summed in a fixed order at the end. The result differs from the AVX and portable loops
    /// (one chain, separate multiply and add) by rounding only.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,fma")]
    unsafe fn apply_avx512<const C: usize, const H: usize>(&self, x: &[f64], g: &[f64], out: &mut [f64]) {
        use std::arch::x86_64::{
            __m512d, _mm512_add_pd, _mm512_fmadd_pd, _mm512_loadu_pd, _mm512_set1_pd, _mm512_setzero_pd,
            _mm512_storeu_pd,
        };
        #[inline(always)]
        fn madd<const C: usize>(acc: &mut [__m512d; C], col: &[[f64; LANES]; C], s: f64) {
            // SAFETY: AVX-512F and FMA are enabled in the only caller; each chunk holds 8
            // doubles.
            unsafe {
                let s = _mm512_set1_pd(s);
                for (a, c) in acc.iter_mut().zip(col) {
                    *a = _mm512_fmadd_pd(_mm512_loadu_pd(c.as_ptr()), s, *a);
                }
            }
        }
        let mut st = [[_mm512_setzero_pd(); C]; H];
        let mut inp = [[_mm512_setzero_pd(); C]; H];
        let mut groups = self.active_state.chunks_exact(H);
        for grp in &mut groups {
            for (set, &j) in st.iter_mut().zip(grp) {
                madd(set, self.column(j), x[j]);
            }
        }
        for (set, &j) in st.iter_mut().zip(groups.remainder()) {
            madd(set, self.column(j), x[j]);
        }
        let mut groups = self.active_input.chunks_exact(H);
        for grp in &mut groups {
            for (set, &j) in inp.iter_mut().zip(grp) {
                madd(set, self.column(j), g[j - self.nx]);
            }
        }
        for (set, &j) in inp.iter_mut().zip(groups.remainder()) {
            madd(set, self.column(j), g[j - self.nx]);
        }
        for (k, o) in out.chunks_exact_mut(LANES).take(C).enumerate() {
            let mut sum = st[0][k];
            for set in &st[1..] {
                sum = _mm512_add_pd(sum, set[k]);
            }
            for set in &inp {
                sum = _mm512_add_pd(sum, set[k]);
            }
            // SAFETY: each output chunk holds 8 doubles.
            unsafe { _mm512_storeu_pd(o.as_mut_ptr(), sum) };
        }
    }

    /// [`Product::apply_fixed`] with the accumulators in AVX registers (the compiler keeps the
    /// portable version's accumulator in memory), [`AVX_GROUP`] chunks of rows at a time so
    /// that the accumulators of a group fit in the 16 registers. Separate multiply and add, each
    /// output accumulating the columns in the same order as the portable loop, so both give
    /// identical results.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn apply_avx<const C: usize>(&self, x: &[f64], g: &[f64], out: &mut [f64]) {
        let mut first = 0;
        while first + AVX_GROUP <= C {
            self.apply_avx_rows::<C, AVX_GROUP>(first, x, g, out);
            first += AVX_GROUP;
        }
        match C - first {
            1 => self.apply_avx_rows::<C, 1>(first, x, g, out),
            2 => self.apply_avx_rows::<C, 2>(first, x, g, out),
            3 => self.apply_avx_rows::<C, 3>(first, x, g, out),
            4 => self.apply_avx_rows::<C, 4>(first, x, g, out),
            5 => self.apply_avx_rows::<C, 5>(first, x, g, out),
            _ => {}
        }
    }

    /// Chunks `first .. first + G` of the output of [`Product::apply_avx`] (C chunks per column).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn apply_avx_rows<const C: usize, const G: usize>(
        &self,
        first: usize,
        x: &[f64],
        g: &[f64],
        out: &mut [f64],
    ) {
        use std::arch::x86_64::{
            __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd,
        };
        #[inline(always)]
        fn madd<const G: usize>(acc: &mut [[__m256d; 2]; G], col: &[[f64; LANES]], s: f64) {
            // SAFETY: AVX is enabled in the only caller; each chunk holds 8 doubles (two
            // unaligned 4-lane loads).
            unsafe {
                let s = _mm256_set1_pd(s);
                for (a, c) in acc.iter_mut().zip(col) {
                    let (lo, hi) = (_mm256_loadu_pd(c.as_ptr()), _mm256_loadu_pd(c.as_ptr().add(4)));
                    a[0] = _mm256_add_pd(a[0], _mm256_mul_pd(lo, s));
                    a[1] = _mm256_add_pd(a[1], _mm256_mul_pd(hi, s));
                }
            }
        }
        let part = |j: usize| &self.mat[j * C + first..j * C + first + G];
        let mut acc: [[__m256d; 2]; G] = [[_mm256_setzero_pd(); 2]; G];
        for &j in &self.active_state {
            madd(&mut acc, part(j), x[j]);
        }
        for &j in &self.active_input {
            madd(&mut acc, part(j), g[j - self.nx]);
        }
        for (o, a) in out.chunks_exact_mut(LANES).skip(first).zip(&acc) {
            // SAFETY: each output chunk holds 8 doubles.
            unsafe {
                _mm256_storeu_pd(o.as_mut_ptr(), a[0]);
                _mm256_storeu_pd(o.as_mut_ptr().add(4), a[1]);
            }
        }
    }
}

/// The recorded quantities of [`LinearStep::observe`] at an output time, block by block
/// (module docs, "Output"): each block a [`Product`] over its own non-zero columns, a block that
/// is identically zero (no radiation, D = 0 or C = 0) left out.
#[derive(Debug)]
pub(crate) struct Observation {
    /// n hull DOFs and nn = n + m coordinates.
    n: usize,
    nn: usize,
    /// Padded length of each block of the output buffer (nn rounded up to [`LANES`]).
    ld: usize,
    /// The velocity rows of Q2 (nn x n) on g0: v - v~.
    shift: Product,
    /// -[Ds | Cs] (n rows) on [v; z] = X[nn..] (the columns of the extra velocities zero): -mu.
    radiation: Option<Product>,
    /// -D on v and -C on y (nn x nn each).
    damping: Option<Product>,
    restoring: Option<Product>,
    /// M^-1 (nn x nn) on the force sum g0 - mu - D v - C y.
    minv: Product,
}

/// Blocks of the output buffer of [`Observation::apply`], each [`Observation`]`::ld` long:
/// a, -mu, -D v, -C y (read by [`Observation::part`]), then the force sum and v - v~.
const BLOCKS: usize = 6;

impl Observation {
    /// The blocks of `sys` with the realisation `ss` (dense) and the velocity rows `q2v` of Q2
    /// (nn x n, row-major).
    fn new(sys: &System, ss: Option<&crate::cummins::statespace::DenseRealisation>, q2v: &[f64]) -> Self {
        let (n, nn) = (sys.spec.n, sys.size());
        let neg = |m: &[f64]| m.iter().map(|x| -x).collect::<Vec<f64>>();
        let square = |m: &[f64]| {
            Some(m).filter(|m| m.iter().any(|&x| x != 0.0)).map(|m| Product::with_rows(nn, nn, &[&neg(m)], &[nn]))
        };
        let radiation = ss.map(|d| {
            // -[Ds | 0 | Cs]: n rows on [v (nn); z (nz)].
            let w = nn + d.nz;
            let mut m = vec![0.0; n * w];
            for i in 0..n {
                for j in 0..n {
                    m[i * w + j] = -d.d[i * n + j];
                }
                for j in 0..d.nz {
                    m[i * w + nn + j] = -d.c[i * d.nz + j];
                }
            }
            Product::with_rows(n, w, &[&m], &[w])
        });
        // M^-1: the first nn columns of `sys.cols` (column-major), row-major here.
        let minv: Vec<f64> = (0..nn * nn).map(|k| sys.cols[(k % nn) * nn + k / nn]).collect();
        Observation {
            n,
            nn,
            ld: nn.div_ceil(LANES) * LANES,
            shift: Product::with_rows(nn, n, &[q2v], &[n]),
            radiation,
            damping: square(&sys.dense_d),
            restoring: square(&sys.dense_c),
            minv: Product::with_rows(nn, nn, &[&minv], &[nn]),
        }
    }

    /// Coordinates nn = n + m.
    pub(crate) fn coordinates(&self) -> usize {
        self.nn
    }

    /// Length of the output buffer of [`Observation::apply`] (zeroed once by the caller).
    pub(crate) fn buffer_len(&self) -> usize {
        BLOCKS * self.ld
    }

    /// Multiply-adds of one [`Observation::apply`].
    fn madds(&self) -> usize {
        let blocks = [Some(&self.shift), self.radiation.as_ref(), self.damping.as_ref(), self.restoring.as_ref()];
        blocks.iter().flatten().map(|p| p.madds()).sum::<usize>() + self.minv.madds()
    }

    /// From the shifted state X~ (`xs`) and the force g0 at an output time: the state
    /// X = X~ + Q2 g0 into `x`, and a, -mu, -D v, -C y into `out` ([`Observation::part`] 0 to 3;
    /// `out` is [`Observation::buffer_len`] long and was zeroed once: the parts of absent
    /// blocks stay zero).
    #[inline(always)]
    pub(crate) fn apply(&self, xs: &[f64], g0: &[f64], x: &mut [f64], out: &mut [f64]) {
        let (n, nn, ld) = (self.n, self.nn, self.ld);
        let (acc, rest) = out.split_at_mut(ld);
        let (mu, rest) = rest.split_at_mut(ld);
        let (dv, rest) = rest.split_at_mut(ld);
        let (cy, rest) = rest.split_at_mut(ld);
        let (f, dq) = rest.split_at_mut(ld);
        // One chunk of rows (nn <= 8, one body with its tanks) takes the narrow product.
        let mul = |p: &Product, x: &[f64], out: &mut [f64]| {
            if ld == LANES {
                p.apply_narrow(x, out)
            } else {
                p.apply(x, &[], out)
            }
        };
        // v = v~ + Q2_v g0 (y = y~, z = z~).
        mul(&self.shift, g0, dq);
        x.copy_from_slice(xs);
        x[nn..2 * nn].iter_mut().zip(&dq[..nn]).for_each(|(xi, d)| *xi += d);
        if let Some(p) = &self.radiation {
            mul(p, &x[nn..], mu);
        }
        if let Some(p) = &self.damping {
            mul(p, &x[nn..2 * nn], dv);
        }
        if let Some(p) = &self.restoring {
            mul(p, &x[..nn], cy);
        }
        // The force sum of the equation of motion, g0 (hull rows only) - mu - D v - C y.
        for i in 0..nn {
            let g = if i < n { g0[i] } else { 0.0 };
            f[i] = g + mu[i] + dv[i] + cy[i];
        }
        mul(&self.minv, f, acc);
    }

    /// Part k of the output of [`Observation::apply`] (nn entries): 0 the acceleration a, 1 the
    /// `radiation` component -mu (rows n .. nn zero), 2 `linear_damping` -D v, 3 `restoring`
    /// -C y.
    pub(crate) fn part<'a>(&self, out: &'a [f64], k: usize) -> &'a [f64] {
        &out[k * self.ld..k * self.ld + self.nn]
    }
}

/// c I (n x n, row-major).
fn eye(n: usize, c: f64) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    (0..n).for_each(|i| m[i * n + i] = c);
    m
}

/// Row-major (r x k) times (k x c), the zero entries of the left factor skipped.
pub(super) fn matmul(l: &[f64], r: &[f64], k: usize, c: usize) -> Vec<f64> {
    let rows = l.len() / k;
    let mut out = vec![0.0; rows * c];
    for i in 0..rows {
        for m in 0..k {
            let lim = l[i * k + m];
            if lim != 0.0 {
                for j in 0..c {
                    out[i * c + j] += lim * r[m * c + j];
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::{run, Forcing, Radiation, RunSpec, StateSpaceRadiation, System};
    use nalgebra::{DMatrix, DVector};
    use ndarray::Array2;

    /// Which blocks of the observation the test system has.
    #[derive(Clone, Copy)]
    struct Blocks {
        radiation: bool,
        /// The realisation's direct term Ds.
        direct: bool,
        damping: bool,
        restoring: bool,
    }

    const ALL: Blocks = Blocks { radiation: true, direct: true, damping: true, restoring: true };

    /// A fully coupled linear system of 6 hull DOFs and `m` extra coordinates (mass, damping
    /// and stiffness coupled between all of them, the hull's surge free), with the blocks
    /// `b`: a realisation of 5 modes and a real pole read and driven by all DOFs (dense Bs and
    /// Cs, like a shared realisation) and, with `b.direct`, a coupled Ds.
    fn system(m: usize, b: Blocks, dt: f64) -> System {
        let (n, nn) = (6, 6 + m);
        let f = |i: usize, j: usize, s: f64| ((i * 7 + j * 3) as f64 * s).sin();
        let sym =
            |d: f64, o: f64, s: f64| {
                Array2::from_shape_fn((nn, nn), move |(i, j)| {
                    if i == j {
                        d * (1.0 + i as f64)
                    } else {
                        o * f(i.min(j), i.max(j), s)
                    }
                })
            };
        let mass = sym(1e3, 20.0, 0.7);
        let damping = if b.damping { sym(50.0, 5.0, 1.3) } else { Array2::zeros((nn, nn)) };
        let mut stiffness = if b.restoring { sym(4e3, 100.0, 2.1) } else { Array2::zeros((nn, nn)) };
        stiffness.row_mut(0).fill(0.0);
        stiffness.column_mut(0).fill(0.0);
        let radiation = if b.radiation {
            let (modes, nz) = (5, 11);
            let mut a = Array2::zeros((nz, nz));
            for k in 0..modes {
                let (s, w) = (0.2 + 0.1 * (k % 3) as f64, 0.8 + 0.3 * (k % 4) as f64);
                a[[2 * k, 2 * k]] = -s;
                a[[2 * k, 2 * k + 1]] = -w;
                a[[2 * k + 1, 2 * k]] = w;
                a[[2 * k + 1, 2 * k + 1]] = -s;
            }
            a[[nz - 1, nz - 1]] = -0.5;
            let bs = Array2::from_shape_fn((nz, n), |(r, j)| f(r, j, 0.9));
            let cs = Array2::from_shape_fn((n, nz), |(i, r)| 100.0 * f(r, i, 1.7));
            let ds = Array2::from_shape_fn((n, n), |(i, j)| if b.direct { 3.0 * f(i, j, 0.3) + 4.0 } else { 0.0 });
            Radiation::StateSpace(StateSpaceRadiation::new(a.view(), bs.view(), cs.view(), ds.view()).unwrap())
        } else {
            Radiation::None
        };
        crate::cummins::tests::linear_system(mass, damping, stiffness, radiation, dt)
    }

    /// The largest |x|.
    fn largest<'a>(x: impl IntoIterator<Item = &'a f64>) -> f64 {
        x.into_iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// The observation of shifted states X~ and forces g0 equals the equations it stands for
    /// (module docs, "Output"), formed here with nalgebra from the system's matrices: v = v~ +
    /// (h/6) M^-1 [g0; 0] (Q2 = h/6 B), -mu = -(Cs z + Ds v), -D v, -C y and a = M^-1 (g0 - mu -
    /// D v - C y), to 1e-12 of each quantity's largest value over the samples; y and z pass
    /// unchanged (bit for bit), and the parts of absent blocks are exact zeros. On systems with
    /// every block (mass coupling, D, C, a realisation with Ds, two extra coordinates) and with
    /// some left out.
    #[test]
    fn observation_equals_the_equations_of_motion() {
        let none = Blocks { radiation: false, direct: false, damping: false, restoring: false };
        let cases = [
            (2, ALL),
            (0, ALL),
            (3, Blocks { direct: false, damping: false, ..ALL }),
            (1, Blocks { restoring: false, ..ALL }),
            (2, none),
            (0, Blocks { restoring: true, ..none }),
        ];
        for (case, &(m, b)) in cases.iter().enumerate() {
            let (n, nn, h) = (6, 6 + m, 0.05);
            let sys = system(m, b, h);
            let lin = sys.linear.as_ref().expect("linear");
            let obs = lin.observe();
            let spec = &sys.spec;
            let mat = |a: &Array2<f64>| DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[[i, j]]);
            let (mass, dmp, stf) = (mat(&spec.mass), mat(&spec.damping), mat(&spec.stiffness));
            let minv = mass.clone().try_inverse().unwrap();
            let dense = match &spec.radiation {
                Radiation::StateSpace(ss) => Some(ss.dense()),
                _ => None,
            };
            let nz = dense.as_ref().map_or(0, |d| d.nz);
            let nx = 2 * nn + nz;
            let mut seed = 7u64 + case as u64;
            let mut u = || {
                seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            // Per quantity (v, a, -mu, -D v, -C y): the expected and the observed values.
            let (mut want, mut got): (Vec<Vec<f64>>, Vec<Vec<f64>>) = (vec![vec![]; 5], vec![vec![]; 5]);
            let mut buf = vec![0.0; obs.buffer_len()];
            let mut x = vec![0.0; nx];
            for _ in 0..50 {
                let xs: Vec<f64> = (0..nx).map(|k| if k < nn { 0.5 * u() } else { 2.0 * u() }).collect();
                let g0: Vec<f64> = (0..n).map(|_| 1e4 * u()).collect();
                obs.apply(&xs, &g0, &mut x, &mut buf);
                let gext = DVector::from_fn(nn, |i, _| if i < n { g0[i] } else { 0.0 });
                let v = DVector::from_fn(nn, |i, _| xs[nn + i]) + &minv * &gext * (h / 6.0);
                let y = DVector::from_fn(nn, |i, _| xs[i]);
                let mut mu = DVector::zeros(nn);
                if let Some(d) = &dense {
                    for i in 0..n {
                        mu[i] = (0..nz).map(|r| d.c[i * nz + r] * xs[2 * nn + r]).sum::<f64>()
                            + (0..n).map(|j| d.d[i * n + j] * v[j]).sum::<f64>();
                    }
                }
                let (dv, cy) = (&dmp * &v, &stf * &y);
                let a = &minv * (&gext - &mu - &dv - &cy);
                assert_eq!(&x[..nn], &xs[..nn], "case {case}: y");
                assert_eq!(&x[2 * nn..], &xs[2 * nn..], "case {case}: z");
                want[0].extend(v.iter());
                got[0].extend(&x[nn..2 * nn]);
                for (k, e) in [a, -mu, -dv, -cy].iter().enumerate() {
                    want[k + 1].extend(e.iter());
                    got[k + 1].extend(obs.part(&buf, k));
                }
            }
            let names = ["v", "a", "radiation", "linear_damping", "restoring"];
            for (k, name) in names.iter().enumerate() {
                let scale = largest(&want[k]);
                let diff = largest(&want[k].iter().zip(&got[k]).map(|(p, q)| p - q).collect::<Vec<f64>>());
                assert!(diff <= 1e-12 * scale, "case {case}, {name}: {diff:e} of {scale:e}");
                let absent = match k {
                    2 => !b.radiation,
                    3 => !b.damping,
                    4 => !b.restoring,
                    _ => false,
                };
                if absent {
                    assert!(got[k].iter().all(|&q| q == 0.0), "case {case}, {name}: not zero");
                } else {
                    assert!(scale > 0.0, "case {case}, {name}: nothing compared");
                }
            }
            // The extra coordinates feel no radiation force.
            for s in got[2].chunks_exact(nn) {
                assert!(s[n..].iter().all(|&q| q == 0.0), "case {case}");
            }
        }
    }

    /// A whole closed-form run (output every step and every 7, which composes seven steps)
    /// gives the four-stage RK4 answer to 1e-12 of each series' largest value in every series
    /// (5e-12 in modal coordinates), on systems with extra coordinates, with every block and
    /// with some left out (ramp, mean and constant forces, an arbitrary excitation), and on one
    /// whose step matrix has no eigenbasis (the dense product).
    #[test]
    fn closed_form_run_with_extra_coordinates_equals_the_stages() {
        let (n, dt, steps) = (6, 0.05, 1200);
        let exc = Array2::from_shape_fn((2 * steps + 1, n), |(j, i)| {
            1e3 * (0.37 * j as f64 * dt * (1.0 + 0.2 * i as f64)).sin()
        });
        let mean = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let forcing = Forcing::table(exc.view(), ndarray::ArrayView1::from(&[]), &mean);
        let none = Blocks { radiation: false, direct: false, damping: false, restoring: true };
        for (m, b) in [(2, ALL), (3, Blocks { direct: false, damping: false, ..ALL }), (1, none)] {
            for every in [1, 7] {
                let mut closed = system(m, b, dt);
                let lin = closed.linear.as_mut().unwrap();
                lin.always = true;
                // Without damping or radiation the free surge is a Jordan block of P (a
                // defective matrix): no eigenbasis, the dense product.
                if !b.radiation && !b.damping {
                    assert!(lin.modal.is_none(), "m {m}");
                }
                // Modal, forming each of the damping, restoring and radiation forces.
                if m == 2 && b.damping {
                    let modal = lin.modal.as_ref().expect("a well-conditioned eigenbasis");
                    assert_eq!(modal.has(), (true, true, b.radiation));
                }
                let nn = 6 + m;
                let y0: Vec<f64> = (0..nn).map(|i| 0.01 * (i as f64 - 2.0)).collect();
                let rs =
                    RunSpec { n_steps: steps, output_every: every, y0, v0: vec![0.02; nn], ramp: 10.0, history: None };
                let lin_modal = closed.linear.as_ref().unwrap().modal.is_some();
                let fast = run(&closed, &forcing, &rs, &|| false).unwrap();
                let mut staged = closed;
                staged.linear = None;
                let slow = run(&staged, &forcing, &rs, &|| false).unwrap();
                let close = |x: &Array2<f64>, y: &Array2<f64>, what: &str| {
                    let scale = largest(y.iter());
                    let diff = x.iter().zip(y.iter()).fold(0.0_f64, |d, (p, q)| d.max((p - q).abs()));
                    // 5e-12 in modal coordinates (`modal`), 1e-12 with the dense product
                    let tol = if lin_modal { 5e-12 } else { 1e-12 };
                    assert!(diff <= tol * scale.max(1e-300), "m {m}, every {every}, {what}: {diff:e} of {scale:e}");
                };
                close(&fast.y, &slow.y, "y");
                close(&fast.v, &slow.v, "v");
                close(&fast.a, &slow.a, "a");
                for ((name, p), (_, q)) in fast.forces.iter().zip(&slow.forces) {
                    close(p, q, name);
                }
                assert!(largest(fast.y.iter()) > 1e-2, "the run moved");
            }
        }
    }

    /// A recorder that takes samples one by one (as the ensemble's statistics do) gets from a
    /// modal run exactly what the whole-block recording stores: the block's rows, forces and
    /// elevations, at the same times.
    #[test]
    fn modal_samples_one_by_one_equal_the_recorded_blocks() {
        use super::super::record::{Recorder, Sample};
        #[derive(Default)]
        struct Samples {
            rows: Vec<(usize, f64, Vec<f64>, Option<f64>)>,
        }
        impl Recorder for Samples {
            fn record(&mut self, s: &Sample) {
                let mut row = [s.y, s.v, s.a].concat();
                s.forces.iter().for_each(|f| row.extend_from_slice(f));
                self.rows.push((s.index, s.t, row, s.elevation));
            }
        }
        let (n, dt, steps) = (6, 0.05, 700);
        let exc =
            Array2::from_shape_fn((2 * steps + 1, n), |(j, i)| (0.37 * j as f64 * dt * (1.0 + 0.2 * i as f64)).sin());
        let eta: Vec<f64> = (0..2 * steps + 1).map(|j| (0.2 * j as f64).cos()).collect();
        let mean = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let forcing = Forcing::table(exc.view(), ndarray::ArrayView1::from(&eta), &mean);
        let mut sys = system(2, ALL, dt);
        sys.linear.as_mut().unwrap().always = true;
        assert!(sys.linear.as_ref().unwrap().modal.is_some(), "a modal system");
        for every in [1, 3] {
            let rs = RunSpec {
                n_steps: steps,
                output_every: every,
                y0: vec![0.01; 8],
                v0: vec![0.0; 8],
                ramp: 5.0,
                history: None,
            };
            let whole = run(&sys, &forcing, &rs, &|| false).unwrap();
            let mut one = Samples::default();
            super::super::run_into(&sys, &forcing, &rs, &|| false, &mut one).unwrap();
            assert_eq!(one.rows.len(), whole.time.len());
            for (k, (index, t, row, e)) in one.rows.iter().enumerate() {
                assert_eq!((*index, *t, *e), (k, whole.time[k], Some(whole.elevation[k])));
                let mut want =
                    [whole.y.row(k), whole.v.row(k), whole.a.row(k)].iter().flatten().copied().collect::<Vec<f64>>();
                whole.forces.iter().for_each(|(_, f)| want.extend(f.row(k).iter()));
                assert_eq!(row, &want, "every {every}, sample {k}");
            }
        }
    }
}

/// Timing of the observation (not a test: run with `cargo test --release -p fost-core
/// observation_cost -- --ignored --nocapture`): ns per output time on a fully coupled 6-DOF
/// system with 16 dense radiation states, block by block, against a dense product of the shape
/// of the one-piece observation [O | O Q2 + F] (4 nn x (nx + n); its cost does not depend on
/// the entries).
#[cfg(test)]
mod cost {
    use super::super::{Radiation, StateSpaceRadiation, System, SystemSpec};
    use super::{Observation, Product, LANES};
    use ndarray::Array2;
    use std::time::Instant;

    #[test]
    #[ignore]
    #[allow(clippy::print_stdout)]
    fn observation_cost() {
        let (n, nz) = (6, 16);
        let f = |i: usize, j: usize, s: f64| ((i * 7 + j * 3) as f64 * s).sin();
        let full = |d: f64, o: f64| {
            Array2::from_shape_fn((n, n), |(i, j)| if i == j { d } else { o * f(i.min(j), i.max(j), 0.7) })
        };
        let a = Array2::from_shape_fn((nz, nz), |(i, j)| {
            if i == j {
                -0.3
            } else if i / 2 == j / 2 {
                0.8 * (i as f64 - j as f64)
            } else {
                0.0
            }
        });
        let b = Array2::from_shape_fn((nz, n), |(r, j)| f(r, j, 0.9));
        let c = Array2::from_shape_fn((n, nz), |(i, r)| f(r, i, 1.7));
        let ss = StateSpaceRadiation::new(a.view(), b.view(), c.view(), Array2::zeros((n, n)).view()).unwrap();
        let sys = System::new(SystemSpec {
            radiation: Radiation::StateSpace(ss),
            mass: full(1e3, 20.0),
            damping: Array2::zeros((n, n)),
            stiffness: full(4e3, 100.0),
            n,
            constant_force: vec![0.0; n],
            ..SystemSpec::one_dof(1.0, 0.0, 1.0, 0.05)
        })
        .unwrap();
        let obs: &Observation = sys.linear.as_ref().unwrap().observe();
        let nx = 2 * n + nz;
        let dense = Product::with_rows(4 * n, nx, &[&vec![0.5; 4 * n * nx], &vec![0.25; 4 * n * n]], &[nx, n]);
        let (xs, g0) = (vec![0.01; nx], vec![1.0; n]);
        let (mut x, mut buf, mut out) = (vec![0.0; nx], vec![0.0; obs.buffer_len()], vec![0.0; 4 * LANES]);
        let reps = 2_000_000;
        let time = |what: &str, f: &mut dyn FnMut()| {
            let mut best = f64::INFINITY;
            for _ in 0..5 {
                let t0 = Instant::now();
                for _ in 0..reps {
                    f();
                }
                best = best.min(t0.elapsed().as_secs_f64() / reps as f64);
            }
            println!("{what}: {:.1} ns", 1e9 * best);
        };
        time("dense one-piece product", &mut || {
            dense.apply(std::hint::black_box(&xs), &g0, &mut out);
            std::hint::black_box(&out);
        });
        time("block by block", &mut || {
            obs.apply(std::hint::black_box(&xs), &g0, &mut x, &mut buf);
            std::hint::black_box(&buf);
        });
        // What -A_inf a would cost if it were formed here (an n x n block like M^-1).
        let ainf = Product::with_rows(n, n, &[&vec![0.5; n * n]], &[n]);
        time("one n x n block (-A_inf a)", &mut || {
            ainf.apply_narrow(std::hint::black_box(&g0), &mut out);
            std::hint::black_box(&out);
        });
        println!("multiply-adds: dense {}, blocks {}", dense.madds(), obs.madds());
    }
}
