//! A fixed workload for profiling the Cummins integrator (instruction counts with
//! `valgrind --tool=callgrind`, or `perf stat`): the 6-DOF coupled hull of
//! `tests/closed_form.py::hull6` (10 closed-form kernel terms, their exact 20-state realisation),
//! dt = 0.05 s, 60 s kernel, harmonic excitation.
//!
//! Run: cargo run --release -p fost-core --example cummins_profile -- [state_space|convolution] [steps] [repeats]
//! [output_every] [lines: add the thesis's four mooring springs]

#![allow(clippy::print_stdout)]

use fost_core::cummins::{
    run, Forcing, MemoryKernel, Radiation, RunSpec, Spring, StateSpaceRadiation, System, SystemSpec,
};
use ndarray::{Array1, Array2, Array3};

/// (i, j, p, beta, gamma): K_ij(t) = p e^{-beta t} cos(gamma t).
fn terms() -> Vec<(usize, usize, f64, f64, f64)> {
    let diag: [(usize, f64, f64, f64); 6] = [
        (0, 2e5, 0.35, 0.9),
        (1, 2e5, 0.35, 0.9),
        (2, 6e5, 0.5, 1.2),
        (3, 3e7, 0.4, 1.0),
        (4, 3e7, 0.4, 1.0),
        (5, 1e6, 0.5, 1.0),
    ];
    let mut t: Vec<_> = diag.iter().map(|&(i, p, b, g)| (i, i, p, b, g)).collect();
    for (i, j) in [(0, 4), (1, 3)] {
        let p = 0.3 * (diag[i].1 * diag[j].1).sqrt();
        t.push((i, j, p, 0.35, 0.9));
        t.push((j, i, p, 0.35, 0.9));
    }
    t
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(String::as_str).unwrap_or("state_space");
    let steps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let (n, dt) = (6, 0.05);
    let terms = terms();
    let radiation = if mode == "convolution" {
        let nt = 1201;
        let t = Array1::from_iter((0..nt).map(|k| k as f64 * dt));
        let mut v = Array3::zeros((nt, n, n));
        for &(i, j, p, b, g) in &terms {
            for k in 0..nt {
                v[[k, i, j]] += p * (-b * t[k]).exp() * (g * t[k]).cos();
            }
        }
        Radiation::Convolution(MemoryKernel::new(t.view(), v.view(), dt, None, None, 1e-3).unwrap())
    } else {
        let nz = 2 * terms.len();
        let (mut a, mut b, mut c) = (Array2::zeros((nz, nz)), Array2::zeros((nz, n)), Array2::zeros((n, nz)));
        for (k, &(i, j, p, be, g)) in terms.iter().enumerate() {
            a[[2 * k, 2 * k]] = -be;
            a[[2 * k, 2 * k + 1]] = -g;
            a[[2 * k + 1, 2 * k]] = g;
            a[[2 * k + 1, 2 * k + 1]] = -be;
            b[[2 * k, j]] = 1.0;
            c[[i, 2 * k]] = p;
        }
        Radiation::StateSpace(
            StateSpaceRadiation::new(a.view(), b.view(), c.view(), Array2::zeros((n, n)).view()).unwrap(),
        )
    };
    let mut mass = Array2::from_diag(&Array1::from(vec![1.3e6, 1.3e6, 1.8e6, 5e8, 5e8, 6.1e8]));
    mass[[0, 4]] = 0.2 * (3e5f64 * 1e8).sqrt();
    mass[[4, 0]] = mass[[0, 4]];
    mass[[1, 3]] = mass[[0, 4]];
    mass[[3, 1]] = mass[[0, 4]];
    let stiffness = Array2::from_diag(&Array1::from(vec![2e5, 2e5, 4e6, 6e8, 6e8, 3e7]));
    let sys = System::new(SystemSpec {
        n,
        mass,
        damping: Array2::zeros((n, n)),
        stiffness,
        quadratic_damping: None,
        radiation,
        origins: vec![[0.0; 3]],
        springs: if args.get(5).map(String::as_str) == Some("lines") {
            // The thesis's four lines: 1e5 N/m, 1000 N pretension (geometrically exact).
            [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
                .iter()
                .map(|&(c, s)| {
                    let (f, a): ([f64; 3], [f64; 3]) = ([17.5 * c, 17.5 * s, -5.0], [80.0 * c, 80.0 * s, -30.0]);
                    let l =
                        ((a[0] - f[0]) * (a[0] - f[0]) + (a[1] - f[1]) * (a[1] - f[1]) + (a[2] - f[2]) * (a[2] - f[2]))
                            .sqrt();
                    Spring {
                        body: 0,
                        fairlead: f,
                        anchor: a,
                        stiffness: 1e5,
                        rest_length: l - 1000.0 / 1e5,
                        tension_only: true,
                    }
                })
                .collect()
        } else {
            vec![]
        },
        catenaries: vec![],
        connectors: vec![],
        constant_force: vec![0.0; n],
        loads: vec![],
        dt,
    })
    .unwrap();
    let exc = Array2::from_shape_fn((2 * steps + 1, n), |(k, i)| {
        1e5 * (1.0 + i as f64) * (0.7 * k as f64 * dt / 2.0 + 0.1 * i as f64).sin()
    });
    let no_elevation = Array1::zeros(0);
    let forcing =
        Forcing { excitation: exc.view(), elevation: no_elevation.view(), mean_force: &[], source: None, drift: None };
    let every: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(10);
    let spec =
        RunSpec { n_steps: steps, output_every: every, y0: vec![0.0; n], v0: vec![0.0; n], ramp: 20.0, history: None };
    // On-CPU time of this thread (Linux /proc/thread-self/schedstat, ns): unlike the wall
    // clock it does not count the time other processes hold the core.
    let cpu = || -> Option<f64> {
        let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
        s.split_whitespace().next()?.parse::<f64>().ok().map(|ns| ns * 1e-9)
    };
    let repeats: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..repeats {
        let (t0, c0) = (std::time::Instant::now(), cpu());
        out = Some(run(&sys, &forcing, &spec, &|| false).unwrap());
        let el = match (c0, cpu()) {
            (Some(a), Some(b)) => b - a,
            _ => t0.elapsed().as_secs_f64(),
        };
        best = best.min(el);
    }
    let out = out.expect("at least one run");
    let last = out.y.row(out.y.nrows() - 1);
    println!(
        "{mode}: {steps} steps, {:.3} us/step (best of {repeats}, thread CPU time), y_end = {:?}",
        1e6 * best / steps as f64,
        last.to_vec()
    );
}
