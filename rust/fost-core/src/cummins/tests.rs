//! Tests of the integrator against exact answers.

use super::*;
use crate::cummins::load::LoadContext;
use ndarray::{array, Array1, Array2, Array3};
use std::sync::Arc;

/// K(t) = e^{-b t} (p cos c t + q sin c t) and its exact realisation: with the complex state
/// w' = (-b + i c) w + v, mu = Re[(p - i q) w].
const B: f64 = 0.4;
const C: f64 = 1.3;
const P: f64 = 30.0;
const Q: f64 = 8.0;

fn kernel(h: f64, len: f64) -> (Array1<f64>, Array3<f64>) {
    let nt = (len / h).round() as usize + 1;
    let t = Array1::from_iter((0..nt).map(|k| k as f64 * h));
    let v = Array3::from_shape_fn((nt, 1, 1), |(k, _, _)| {
        let s = t[k];
        (-B * s).exp() * (P * (C * s).cos() + Q * (C * s).sin())
    });
    (t, v)
}

fn exact_ss() -> StateSpaceRadiation {
    // z = (Re w, Im w): z1' = -b z1 - c z2 + v, z2' = c z1 - b z2; mu = p z1 + q z2.
    StateSpaceRadiation::new(
        array![[-B, -C], [C, -B]].view(),
        array![[1.0], [0.0]].view(),
        array![[P, Q]].view(),
        array![[0.0]].view(),
    )
    .unwrap()
}

fn one_dof(radiation: Radiation, dt: f64, loads: Vec<Arc<dyn Load>>, k_matrix: f64) -> System {
    System::new(SystemSpec { radiation, loads, ..SystemSpec::one_dof(100.0, 2.0, k_matrix, dt) }).unwrap()
}

/// A one-DOF run of `exc` (its rows on the dt/2 grid) from (y0, v0), every step recorded.
fn run_table(sys: &System, exc: &Array2<f64>, y0: f64, v0: f64) -> Output {
    let forcing = Forcing {
        excitation: exc.view(),
        elevation: ndarray::ArrayView1::from(&[]),
        mean_force: &[],
        source: None,
        drift: None,
    };
    let n_steps = (exc.nrows() - 1) / 2;
    let spec = RunSpec { n_steps, output_every: 1, y0: vec![y0], v0: vec![v0], ramp: 0.0, history: None };
    run(sys, &forcing, &spec, &|| false).unwrap()
}

fn decay(sys: &System, steps: usize) -> Output {
    run_table(sys, &Array2::zeros((2 * steps + 1, 1)), 0.5, 0.1)
}

/// Convolution (trapezoid memory) converges to the exact state-space solution at second order.
#[test]
fn convolution_decay_converges_to_exact_realisation() {
    let reference = decay(&one_dof(Radiation::StateSpace(exact_ss()), 0.0125, vec![], 400.0), 3200);
    let mut errs = Vec::new();
    for (&dt, every) in [0.1_f64, 0.05].iter().zip([8usize, 4]) {
        let (t, v) = kernel(dt / 4.0, 60.0);
        let mk = MemoryKernel::new(t.view(), v.view(), dt, None, Some(16), 1e-12).unwrap();
        let out = decay(&one_dof(Radiation::Convolution(mk), dt, vec![], 400.0), (40.0 / dt) as usize);
        let mut e: f64 = 0.0;
        for (r, &x) in out.y.column(0).iter().enumerate() {
            e = e.max((x - reference.y[[r * every, 0]]).abs());
        }
        errs.push(e);
    }
    let order = (errs[0] / errs[1]).log2();
    eprintln!("convolution decay errors {errs:?} order {order}");
    assert!(errs[1] < 1e-4 * 0.5, "{errs:?}");
    assert!(order > 1.7, "{errs:?} order {order}");
}

fn forced(sys: &System, dt: f64, duration: f64) -> Output {
    let steps = (duration / dt).round() as usize;
    // F = 50 sin(0.9 t), switched on smoothly over 20 s (a C^2 ramp)
    let exc = Array2::from_shape_fn((2 * steps + 1, 1), |(r, _)| {
        let t = r as f64 * dt / 2.0;
        let x = (t / 20.0).min(1.0);
        50.0 * (0.9 * t).sin() * x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
    });
    run_table(sys, &exc, 0.0, 0.0)
}

/// From rest, the trapezoid memory integral with its lag-0 end correction (h^2/12 K'(0) v and
/// the mass term -(h^2/12) K(0), cummins::memory) has no O(h^2) error left: the forced response
/// converges faster than second order to the exact realisation's.
#[test]
fn convolution_with_end_correction_converges_beyond_second_order_from_rest() {
    let reference = forced(&one_dof(Radiation::StateSpace(exact_ss()), 0.0125, vec![], 400.0), 0.0125, 80.0);
    let mut errs = Vec::new();
    for &dt in &[0.1_f64, 0.05] {
        let every = (dt / 0.0125).round() as usize;
        let (t, v) = kernel(dt / 4.0, 60.0);
        let mk = MemoryKernel::new(t.view(), v.view(), dt, None, Some(16), 1e-12).unwrap();
        let out = forced(&one_dof(Radiation::Convolution(mk), dt, vec![], 400.0), dt, 80.0);
        let peak = reference.y.column(0).iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let e = out
            .y
            .column(0)
            .iter()
            .enumerate()
            .map(|(r, &x)| (x - reference.y[[r * every, 0]]).abs())
            .fold(0.0, f64::max);
        errs.push(e / peak);
    }
    let order = (errs[0] / errs[1]).log2();
    eprintln!("forced convolution errors {errs:?} order {order}");
    assert!(order > 2.5, "{errs:?} order {order}");
    assert!(errs[1] < 1e-5, "{errs:?}");
}

/// A linear spring -k y on the first coordinate, as an extra load (which makes a system take
/// the four stages).
struct Spring1(f64);
struct Run1(f64, usize);
impl Load for Spring1 {
    fn name(&self) -> &str {
        "spring"
    }
    fn start(&self, _ctx: &LoadContext) -> crate::Result<Box<dyn LoadRun + '_>> {
        Ok(Box::new(Run1(self.0, 0)))
    }
}
impl LoadRun for Run1 {
    fn force(&mut self, stage: &Stage, f: &mut [f64]) {
        f[0] -= self.0 * stage.y[0];
    }
    fn accepted(&mut self, step: &Accepted) -> crate::error::Result<()> {
        assert_eq!(step.index, self.1);
        self.1 += 1;
        Ok(())
    }
}

/// A load implemented through the trait equals the same stiffness in the matrix, to round-off.
#[test]
fn load_trait_force_equals_matrix_term() {
    let a = decay(&one_dof(Radiation::StateSpace(exact_ss()), 0.05, vec![], 400.0), 400);
    let b = decay(&one_dof(Radiation::StateSpace(exact_ss()), 0.05, vec![Arc::new(Spring1(150.0))], 250.0), 400);
    let spring = &b.forces.iter().find(|(n, _)| n == "spring").unwrap().1;
    for r in 0..a.time.len() {
        assert!((a.y[[r, 0]] - b.y[[r, 0]]).abs() < 1e-12);
        assert!((spring[[r, 0]] + 150.0 * b.y[[r, 0]]).abs() < 1e-9);
    }
}

/// Undamped, kernel-free oscillator: RK4's solution is the exact one to O(h^4).
#[test]
fn harmonic_oscillator_is_fourth_order() {
    let sys = System::new(SystemSpec::one_dof(2.0, 0.0, 8.0, 0.01)).unwrap();
    let out = decay(&sys, 1000);
    // x = 0.5 cos 2t + 0.05 sin 2t.
    for (r, &t) in out.time.iter().enumerate() {
        let x = 0.5 * (2.0 * t).cos() + 0.05 * (2.0 * t).sin();
        assert!((out.y[[r, 0]] - x).abs() < 5e-8, "{t}");
        assert!((out.a[[r, 0]] + 4.0 * out.y[[r, 0]]).abs() < 1e-12);
    }
}

/// The exponential step of the radiation states (`super::etd`) keeps RK4's fourth order,
/// forced from rest, on the four-stage path (an extra load) and in closed form alike. With a
/// fast pole (a real mode at -200 rad/s, a fifth of the damping) the runs stay stable and
/// accurate at steps where classical RK4 on the states diverges (|lambda dt| = 20 and 10 at
/// dt = 0.1 and 0.05 s; RK4's bound is 2.79): relative error 7e-4 and 2e-4 of the peak. There
/// the order is reduced (about 1.5: the step does not resolve the mode's 5 ms, the known
/// stiff-order reduction of exponential Runge-Kutta methods, Hochbruck & Ostermann 2010,
/// sec. 2.3), rising towards 4 as the step resolves it (3.35 at |lambda dt| = 1.25).
#[test]
fn radiation_states_step_at_fourth_order_at_any_pole_speed() {
    let fast = || {
        let a = array![[-B, -C, 0.0], [C, -B, 0.0], [0.0, 0.0, -200.0]];
        let (b, c) = (array![[1.0], [0.0], [1.0]], array![[P, Q, 4000.0]]);
        StateSpaceRadiation::new(a.view(), b.view(), c.view(), array![[0.0]].view()).unwrap()
    };
    let fine = 0.1 / 128.0;
    for (name, ss) in [("exact", exact_ss as fn() -> StateSpaceRadiation), ("fast pole", fast)] {
        for stages in [false, true] {
            let sys = |dt: f64| {
                let loads: Vec<Arc<dyn Load>> = if stages { vec![Arc::new(Spring1(150.0))] } else { vec![] };
                one_dof(Radiation::StateSpace(ss()), dt, loads, if stages { 250.0 } else { 400.0 })
            };
            assert_eq!(sys(0.1).closed_form(1).unwrap(), !stages);
            let reference = forced(&sys(fine), fine, 40.0);
            let peak = reference.y.column(0).iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            let errs: Vec<f64> = [0.1_f64, 0.05, 0.025, 0.0125, 0.00625]
                .iter()
                .map(|&dt| {
                    let every = (dt / fine).round() as usize;
                    let out = forced(&sys(dt), dt, 40.0);
                    let y = out.y.column(0);
                    y.iter().enumerate().map(|(r, &x)| (x - reference.y[[r * every, 0]]).abs()).fold(0.0, f64::max)
                        / peak
                })
                .collect();
            let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
            eprintln!("{name}, four stages {stages}: errors {errs:?}, orders {orders:.2?}");
            if name == "exact" {
                assert!(orders.iter().all(|&o| (3.9..4.1).contains(&o)), "{errs:?} {orders:?}");
                assert!(errs[1] < 1e-6, "{errs:?}");
            } else {
                assert!(errs[0] < 1e-3 && errs[1] < 3e-4, "{errs:?}");
                assert!(orders.iter().all(|&o| o > 1.4) && orders[3] > 3.2, "{errs:?} {orders:?}");
            }
        }
    }
}

/// A coupled 6-DOF system with a state-space radiation of `modes` 2x2 modes (driven and read by
/// varying DOF pairs) plus one real pole and a D term, and free surge (a double zero eigenvalue).
fn coupled_linear_system(modes: usize, dt: f64) -> System {
    let n = 6;
    let f = |i: usize, j: usize, s: f64| ((i * 7 + j * 3) as f64 * s).sin();
    let mass =
        Array2::from_shape_fn(
            (n, n),
            |(i, j)| if i == j { 1e3 * (1.0 + i as f64) } else { 20.0 * f(i.min(j), i.max(j), 0.7) },
        );
    let damping = Array2::from_shape_fn((n, n), |(i, j)| if i == j { 50.0 } else { 5.0 * f(i.min(j), i.max(j), 1.3) });
    let mut stiffness =
        Array2::from_shape_fn(
            (n, n),
            |(i, j)| if i == j { 4e3 * (1.0 + j as f64) } else { 100.0 * f(i.min(j), i.max(j), 2.1) },
        );
    stiffness.row_mut(0).fill(0.0);
    stiffness.column_mut(0).fill(0.0);
    let nz = 2 * modes + 1;
    let mut a = Array2::zeros((nz, nz));
    let mut b = Array2::zeros((nz, n));
    let mut c = Array2::zeros((n, nz));
    for m in 0..modes {
        let (out, inp) = ((m * 2) % n, (m * 5 + 1) % n);
        let (s, w) = (0.2 + 0.1 * (m % 3) as f64, 0.8 + 0.3 * (m % 4) as f64);
        a[[2 * m, 2 * m]] = -s;
        a[[2 * m, 2 * m + 1]] = -w;
        a[[2 * m + 1, 2 * m]] = w;
        a[[2 * m + 1, 2 * m + 1]] = -s;
        b[[2 * m, inp]] = 1.0;
        c[[out, 2 * m]] = 300.0 * (1.0 + (m % 3) as f64) / modes as f64;
        c[[out, 2 * m + 1]] = 40.0 / modes as f64;
    }
    a[[nz - 1, nz - 1]] = -0.5;
    b[[nz - 1, 1]] = 1.0;
    c[[1, nz - 1]] = 200.0;
    let d = Array2::from_shape_fn((n, n), |(i, j)| if i == j { 3.0 } else { 0.0 });
    let ss = StateSpaceRadiation::new(a.view(), b.view(), c.view(), d.view()).unwrap();
    linear_system(mass, damping, stiffness, Radiation::StateSpace(ss), dt)
}

/// A linear system of 6 hull DOFs (and any extra coordinates: the matrices' size) with the
/// given matrices and radiation, no lines or loads, and a constant force on surge, heave and
/// pitch (so that a run's mean is not zero).
pub(super) fn linear_system(
    mass: Array2<f64>,
    damping: Array2<f64>,
    stiffness: Array2<f64>,
    radiation: Radiation,
    dt: f64,
) -> System {
    System::new(SystemSpec {
        n: 6,
        mass,
        damping,
        stiffness,
        quadratic_damping: None,
        radiation,
        origins: vec![],
        springs: vec![],
        catenaries: vec![],
        connectors: vec![],
        constant_force: vec![10.0, 0.0, -20.0, 0.0, 5.0, 0.0],
        loads: vec![],
        dt,
    })
    .unwrap()
}

/// The closed-form RK4 step (`propagator`) gives the stage-by-stage RK4 answer to rounding in
/// every output series, with ramp, mean and constant forces and an arbitrary excitation, for
/// state sizes that take each code path of the product (3, 9 and 17 chunks of 8: several
/// register sets, one set, memory accumulation) and output intervals that take one step at a
/// time (1, 17) or compose 3, 7, 10 or 16 steps (3, 7, 10, 32), with a run length that is not a
/// multiple of the composed steps; both as the dense product (1e-12 of each series' largest
/// value) and in modal coordinates (`modal`; 5e-12: the basis change, κ1 = 110 and 201 here,
/// costs up to 2.6e-12 in the restoring force of the small heave and pitch beside the free
/// surge).
#[test]
fn closed_form_linear_step_equals_stage_evaluation() {
    let (n, dt) = (6, 0.05);
    let cases = [(3, 3), (3, 1), (3, 10), (3, 7), (3, 32), (3, 17), (24, 10), (60, 10), (60, 1)];
    for ((modes, every), modal) in cases.iter().flat_map(|&c| [(c, false), (c, true)]) {
        let mut closed = coupled_linear_system(modes, dt);
        assert!(closed.is_linear());
        let lin = closed.linear.as_mut().unwrap();
        lin.always = true;
        assert!(lin.modal.is_some(), "{modes} modes: a well-conditioned eigenbasis");
        if !modal {
            lin.modal = None;
        }
        let tol = if modal { 5e-12 } else { 1e-12 };
        let steps = 2000;
        let exc = Array2::from_shape_fn((2 * steps + 1, n), |(j, i)| {
            1e3 * (0.37 * j as f64 * dt * (1.0 + 0.2 * i as f64)).sin()
        });
        let mean = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let forcing = Forcing {
            excitation: exc.view(),
            elevation: ndarray::ArrayView1::from(&[]),
            mean_force: &mean,
            source: None,
            drift: None,
        };
        let rs = RunSpec {
            n_steps: steps,
            output_every: every,
            y0: vec![0.1, 0.0, -0.2, 0.01, 0.0, 0.02],
            v0: vec![0.0, 0.1, 0.0, 0.0, 0.01, 0.0],
            ramp: 10.0,
            history: None,
        };
        let fast = run(&closed, &forcing, &rs, &|| false).unwrap();
        let mut staged = closed;
        staged.linear = None;
        let slow = run(&staged, &forcing, &rs, &|| false).unwrap();
        let close = |x: &Array2<f64>, y: &Array2<f64>, what: &str| {
            let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let diff = x.iter().zip(y.iter()).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
            assert!(
                diff <= tol * scale.max(1e-300),
                "{modes} modes, every {every}, modal {modal}, {what}: {diff:e} of {scale:e}"
            );
        };
        close(&fast.y, &slow.y, "y");
        close(&fast.v, &slow.v, "v");
        close(&fast.a, &slow.a, "a");
        for ((name, p), (_, q)) in fast.forces.iter().zip(&slow.forces) {
            close(p, q, name);
        }
        // The run moved (the comparison is not between two zero series).
        assert!(fast.y.iter().any(|v| v.abs() > 1e-2));
    }
}

/// Output every step and every k steps agree at their common samples (k = 10 composes ten
/// steps per product, 7 composes seven, 17 none) to 1e-12 of each series' largest value, in
/// every series, on the closed-form loop and the four-stage one; the components that the
/// system lacks (quadratic damping, mooring, connector) are exact zeros in both.
#[test]
fn output_every_step_equals_output_every_k_steps_at_common_samples() {
    let (n, dt, steps) = (6, 0.05, 1700);
    let exc =
        Array2::from_shape_fn((2 * steps + 1, n), |(j, i)| 1e3 * (0.37 * j as f64 * dt * (1.0 + 0.2 * i as f64)).sin());
    let mean = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let mut closed = coupled_linear_system(5, dt);
    closed.linear.as_mut().unwrap().always = true;
    let mut staged = coupled_linear_system(5, dt);
    staged.linear = None;
    for sys in [&closed, &staged] {
        let spec = |every: usize| RunSpec {
            n_steps: steps,
            output_every: every,
            y0: vec![0.1, 0.0, -0.2, 0.01, 0.0, 0.02],
            v0: vec![0.0, 0.1, 0.0, 0.0, 0.01, 0.0],
            ramp: 10.0,
            history: None,
        };
        let forcing = Forcing::table(exc.view(), ndarray::ArrayView1::from(&[]), &mean);
        let all = run(sys, &forcing, &spec(1), &|| false).unwrap();
        assert_eq!(all.time.len(), steps + 1);
        for k in [10, 7, 17] {
            let some = run(sys, &forcing, &spec(k), &|| false).unwrap();
            assert_eq!(some.time.len(), steps / k + 1);
            let close = |x: &Array2<f64>, y: &Array2<f64>, what: &str| {
                let scale = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                let diff = y
                    .outer_iter()
                    .enumerate()
                    .flat_map(|(r, row)| row.iter().zip(x.row(r * k)).map(|(p, q)| (p - q).abs()).collect::<Vec<_>>())
                    .fold(0.0_f64, f64::max);
                assert!(diff <= 1e-12 * scale.max(1e-300), "every {k}, {what}: {diff:e} of {scale:e}");
            };
            for (r, &t) in some.time.iter().enumerate() {
                assert_eq!(t, all.time[r * k]);
            }
            close(&all.y, &some.y, "y");
            close(&all.v, &some.v, "v");
            close(&all.a, &some.a, "a");
            for ((name, p), (_, q)) in all.forces.iter().zip(&some.forces) {
                close(p, q, name);
                if ["quadratic_damping", "mooring", "connector"].contains(&name.as_str()) {
                    assert!(p.iter().chain(q.iter()).all(|&x| x == 0.0), "{name}");
                } else {
                    assert!(p.iter().any(|&x| x != 0.0), "{name}");
                }
            }
        }
    }
}

/// A linear run takes the dense closed form where its products are cheaper than four stage
/// evaluations (small systems, or output every few steps, which composes steps), and not where
/// the dense one-step matrix is dear (a large realisation recorded every step); there the modal
/// step (O(nx) per step on the chain) is cheaper than both, and gives the forced dense closed
/// form's answer to 5e-12 of each series' largest value (the tolerance of the modal form in
/// `closed_form_linear_step_equals_stage_evaluation`).
#[test]
fn linear_runs_take_the_cheaper_loop() {
    let (n, dt, steps) = (6, 0.05, 600);
    let small = coupled_linear_system(3, dt);
    let large = coupled_linear_system(60, dt);
    let (sl, ll) = (small.linear.as_ref().unwrap(), large.linear.as_ref().unwrap());
    assert!(sl.pays(1) && sl.pays(10));
    assert!(!ll.pays(1), "133 states recorded every step: the dense step costs O(nx^2)");
    assert!(ll.pays(10), "ten steps per product");
    assert!(ll.modal_pays(1).is_some(), "the modal chain costs O(nx) per step");
    let exc =
        Array2::from_shape_fn((2 * steps + 1, n), |(j, i)| 1e3 * (0.37 * j as f64 * dt * (1.0 + 0.2 * i as f64)).sin());
    let mean = [0.0; 6];
    let forcing = Forcing::table(exc.view(), ndarray::ArrayView1::from(&[]), &mean);
    let rs = RunSpec {
        n_steps: steps,
        output_every: 1,
        y0: vec![0.1, 0.0, -0.2, 0.01, 0.0, 0.02],
        v0: vec![0.0; 6],
        ramp: 0.0,
        history: None,
    };
    let chosen = run(&large, &forcing, &rs, &|| false).unwrap();
    let mut closed = large;
    let lin = closed.linear.as_mut().unwrap();
    (lin.always, lin.modal) = (true, None);
    let forced = run(&closed, &forcing, &rs, &|| false).unwrap();
    for (x, y) in [(&chosen.y, &forced.y), (&chosen.v, &forced.v), (&chosen.a, &forced.a)] {
        let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let diff = x.iter().zip(y.iter()).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
        assert!(diff <= 5e-12 * scale && diff > 0.0, "{diff:e} of {scale:e}");
    }
}

/// Non-linear forces take the stage-by-stage path.
#[test]
fn nonlinear_systems_evaluate_the_stages() {
    let q = Array2::from_elem((1, 1), 3.0);
    let sys =
        System::new(SystemSpec { quadratic_damping: Some(q), ..SystemSpec::one_dof(1.0, 0.0, 1.0, 0.1) }).unwrap();
    assert!(!sys.is_linear());
    let (t, v) = kernel(0.1, 10.0);
    let mk = MemoryKernel::new(t.view(), v.view(), 0.1, None, Some(16), 1e-12).unwrap();
    assert!(!one_dof(Radiation::Convolution(mk), 0.1, vec![], 1.0).is_linear());
    assert!(one_dof(Radiation::StateSpace(exact_ss()), 0.1, vec![], 1.0).is_linear());
}

/// A source that copies rows of tables `chunk` at a time (the streamed path on known numbers).
#[derive(Debug)]
struct TableSource {
    exc: Array2<f64>,
    eta: Array1<f64>,
    chunk: usize,
}

impl ForcingSource for TableSource {
    fn chunk(&self) -> usize {
        self.chunk
    }
    fn has_elevation(&self) -> bool {
        !self.eta.is_empty()
    }
    fn fill(&self, j0: usize, rows: usize, exc: &mut [f64], eta: &mut [f64]) -> crate::Result<()> {
        assert!(rows <= self.chunk && j0 + rows <= self.exc.nrows());
        exc.copy_from_slice(self.exc.slice(ndarray::s![j0..j0 + rows, ..]).as_slice().unwrap());
        if !eta.is_empty() {
            eta.copy_from_slice(self.eta.slice(ndarray::s![j0..j0 + rows]).as_slice().unwrap());
        }
        Ok(())
    }
}

/// The four-stage (`run_any`) and closed-form (`run_linear`) loops give the same output, bit
/// for bit, whether the excitation and elevation come from tables or from a source filling
/// chunks of 1, 7, 600 or all rows (windows refilled mid-block, at block ends, never).
#[test]
fn streamed_forcing_equals_the_tables_bit_for_bit() {
    let (n, dt, steps) = (6, 0.05, 1500);
    let exc =
        Array2::from_shape_fn((2 * steps + 1, n), |(j, i)| 1e3 * (0.37 * j as f64 * dt * (1.0 + 0.2 * i as f64)).sin());
    let eta = Array1::from_shape_fn(2 * steps + 1, |j| (0.41 * j as f64 * dt).cos());
    let mean = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let mut closed = coupled_linear_system(3, dt);
    closed.linear.as_mut().unwrap().always = true;
    let mut staged = coupled_linear_system(3, dt);
    staged.linear = None;
    for (sys, every) in [(&closed, 10), (&closed, 1), (&closed, 7), (&staged, 1), (&staged, 3)] {
        let rs = RunSpec {
            n_steps: steps,
            output_every: every,
            y0: vec![0.1, 0.0, -0.2, 0.01, 0.0, 0.02],
            v0: vec![0.0; 6],
            ramp: 10.0,
            history: None,
        };
        let table = run(sys, &Forcing::table(exc.view(), eta.view(), &mean), &rs, &|| false).unwrap();
        assert_eq!(table.elevation.len(), table.time.len());
        for chunk in [1, 7, 600, 2 * steps + 1] {
            let src = TableSource { exc: exc.clone(), eta: eta.clone(), chunk };
            let streamed = run(sys, &Forcing::streamed(&src, n, &mean), &rs, &|| false).unwrap();
            assert_eq!(streamed, table, "every {every}, chunk {chunk}");
        }
        // Without an elevation, none is recorded.
        let src = TableSource { exc: exc.clone(), eta: Array1::zeros(0), chunk: 100 };
        assert!(run(sys, &Forcing::streamed(&src, n, &mean), &rs, &|| false).unwrap().elevation.is_empty());
    }
    // A streamed forcing takes no tables; a non-finite row is an error.
    let src = TableSource { exc: exc.clone(), eta: eta.clone(), chunk: 100 };
    let both = Forcing { source: Some(&src), ..Forcing::table(exc.view(), eta.view(), &mean) };
    let rs = RunSpec { n_steps: steps, output_every: 1, y0: vec![0.0; 6], v0: vec![0.0; 6], ramp: 0.0, history: None };
    assert_eq!(crate::error::input_field(run(&closed, &both, &rs, &|| false)), "excitation");
    let mut bad = exc.clone();
    bad[[2001, 3]] = f64::NAN;
    let src = TableSource { exc: bad, eta: eta.clone(), chunk: 100 };
    assert!(matches!(
        run(&staged, &Forcing::streamed(&src, n, &mean), &rs, &|| false),
        Err(crate::FostError::Numerical { .. })
    ));
}

/// A spectral sea streamed by the chunked synthesis equals the run on the polyphase tables to
/// 1e-12 of each series' largest value, on both loops.
#[test]
fn streamed_sea_equals_the_synthesised_tables() {
    let (n, dt, steps, n_fft, k0, nk) = (6, 0.05, 2000, 4050, 1, 300);
    let mut s = 12345u64;
    let mut u = || {
        s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let c = Array1::from_iter((0..nk).map(|_| num_complex::Complex64::new(u(), u())));
    let tr = Array2::from_shape_fn((nk, n + 1), |(_, ch)| {
        if ch == 0 {
            1.0.into()
        } else {
            num_complex::Complex64::new(1e3 * u(), 1e3 * u())
        }
    });
    let grid = crate::waves::synthesize_grid(c.view(), k0, tr.view(), n_fft, 2 * steps + 1).unwrap();
    let (eta, exc) = (grid.column(0).to_owned(), grid.slice(ndarray::s![.., 1..]).to_owned());
    let mut closed = coupled_linear_system(3, dt);
    closed.linear.as_mut().unwrap().always = true;
    let mut staged = coupled_linear_system(3, dt);
    staged.linear = None;
    for (sys, every, chunk) in [(&closed, 10, None), (&closed, 3, Some(333)), (&staged, 1, Some(700))] {
        let rs = RunSpec {
            n_steps: steps,
            output_every: every,
            y0: vec![0.0; 6],
            v0: vec![0.0; 6],
            ramp: 10.0,
            history: None,
        };
        let table = run(sys, &Forcing::table(exc.view(), eta.view(), &[]), &rs, &|| false).unwrap();
        let src =
            SeaSource { synth: crate::waves::ChunkedSynthesis::new(c.view(), k0, tr.view(), n_fft, chunk).unwrap() };
        let streamed = run(sys, &Forcing::streamed(&src, n, &[]), &rs, &|| false).unwrap();
        let close = |x: ndarray::ArrayView2<f64>, y: ndarray::ArrayView2<f64>, what: &str| {
            let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let diff = x.iter().zip(y.iter()).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
            assert!(scale > 0.0 && diff <= 1e-12 * scale, "every {every}, {what}: {diff:e} of {scale:e}");
        };
        close(streamed.y.view(), table.y.view(), "y");
        close(streamed.v.view(), table.v.view(), "v");
        close(streamed.a.view(), table.a.view(), "a");
        close(streamed.forces[0].1.view(), table.forces[0].1.view(), "excitation");
        let el = |o: &Output| Array2::from_shape_vec((o.elevation.len(), 1), o.elevation.clone()).unwrap();
        close(el(&streamed).view(), el(&table).view(), "elevation");
    }
}

/// The m-step product is built once per system and output interval and shared by later runs;
/// an interval of 1 (or a prime above 16) composes nothing.
#[test]
fn composed_steps_are_built_once_per_interval() {
    let sys = coupled_linear_system(3, 0.05);
    let lin = sys.linear.as_ref().unwrap();
    let (a, b) = (lin.composed(10).unwrap(), lin.composed(10).unwrap());
    assert!(std::sync::Arc::ptr_eq(&a, &b));
    assert_eq!(a.0, 10);
    assert_eq!(lin.composed(32).unwrap().0, 16);
    assert!(lin.composed(1).is_none() && lin.composed(17).is_none());
}

/// The stages' acceleration M^-1 (g - C y - D v), from the non-zero entries of C and D and the
/// columns of M^-1, equals the solve of M a = g - C y - D v (nalgebra's LU) to 1e-13 of the
/// largest |a|: 16 coordinates (a fixed size), 9 (the general path) and 6, with C and D sparse
/// (a free surge, D on half the coordinates) and coupled.
#[test]
fn stage_acceleration_equals_the_solve() {
    for nn in [16, 9, 6] {
        let f = |i: usize, j: usize, s: f64| ((i * 7 + j * 3) as f64 * s).sin();
        let mass = Array2::from_shape_fn((nn, nn), |(i, j)| {
            if i == j {
                1e3 * (1.0 + i as f64)
            } else {
                20.0 * f(i.min(j), i.max(j), 0.7)
            }
        });
        let stiffness = Array2::from_shape_fn((nn, nn), |(i, j)| {
            if i == 0 || j == 0 || (i + j) % 3 == 1 {
                0.0
            } else {
                4e3 * f(i.min(j), i.max(j), 2.1) + if i == j { 1e4 } else { 0.0 }
            }
        });
        let damping =
            Array2::from_shape_fn((nn, nn), |(i, j)| if i == j && i % 2 == 0 { 50.0 + i as f64 } else { 0.0 });
        let sys = linear_system(mass.clone(), damping.clone(), stiffness.clone(), Radiation::None, 0.1);
        let state: Vec<f64> = (0..2 * nn).map(|k| f(k, 1, 0.37)).collect();
        let g: Vec<f64> = (0..nn).map(|k| 1e3 * f(k, 2, 0.91)).collect();
        let (y, v) = state.split_at(nn);
        let m = nalgebra::DMatrix::from_fn(nn, nn, |i, j| mass[[i, j]]);
        let rhs = nalgebra::DVector::from_fn(nn, |i, _| {
            g[i] - (0..nn).map(|j| stiffness[[i, j]] * y[j] + damping[[i, j]] * v[j]).sum::<f64>()
        });
        let exact = m.lu().solve(&rhs).unwrap();
        let (mut gg, mut acc) = (g.clone(), vec![0.0; nn]);
        sys.acceleration(&mut gg, &state, &mut acc);
        let scale = exact.amax();
        for i in 0..nn {
            assert!((acc[i] - exact[i]).abs() <= 1e-13 * scale, "nn {nn}, {i}: {} {}", acc[i], exact[i]);
            // g became f = g - C y - D v
            assert!((gg[i] - rhs[i]).abs() <= 1e-13 * rhs.amax());
        }
    }
}
