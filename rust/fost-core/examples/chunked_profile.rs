//! A fixed workload for timing the streamed (chunked) synthesis: the 3-hour sea of
//! `benches/bench_simulate.py` (n_fft = 437400, bins 1..=7289) or the 1-hour one (n_fft =
//! 145800, bins 1..=2429), 7 channels (the elevation and 6 forces) of which `ZERO` are zero
//! (default 0: a fully coupled hull in oblique seas), all rows filled chunk after chunk into one
//! window of a chunk, as a streamed run reads them (`cummins::source`). Prints the best of
//! `reps` process CPU and wall times, serially (on a rayon worker, as in an ensemble) and on the
//! global pool, for the automatic chunk and the chunks given.
//!
//! Run: cargo run --release -p fost-core --example chunked_profile -- [reps [hours [chunk...]]]
//! (`ZERO=3` for head seas: sway, roll and yaw zero).

#![allow(clippy::print_stdout)]

use fost_core::waves::ChunkedSynthesis;
use ndarray::{Array1, Array2, ArrayViewMut2};
use num_complex::Complex64;
use std::time::Instant;

/// Process CPU seconds (all threads).
fn cpu() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid timespec out-pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

fn main() {
    if std::env::var("FFTS").is_ok() {
        return ffts();
    }
    let arg = |i: usize| std::env::args().nth(i).and_then(|s| s.parse::<usize>().ok());
    let reps = arg(1).unwrap_or(5);
    let hours = arg(2).unwrap_or(3);
    let (n_fft, ns, k0, nk) = match hours {
        1 => (145_800, 144_001, 1, 2429),
        _ => (437_400, 432_001, 1, 7289),
    };
    let nch = 7;
    let zero: usize = std::env::var("ZERO").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let c = Array1::from_iter((0..nk).map(|k| Complex64::from_polar(1e-2, 0.7 * k as f64)));
    let t = Array2::from_shape_fn((nk, nch), |(k, ch)| {
        if ch > 0 && ch <= 2 * zero && ch % 2 == 0 {
            Complex64::new(0.0, 0.0)
        } else {
            Complex64::from_polar(1.0 + ch as f64, 1e-3 * k as f64)
        }
    });
    let chunks: Vec<Option<usize>> =
        std::iter::once(None).chain((3..).map_while(|i| std::env::args().nth(i)).map(|s| s.parse().ok())).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    for chunk in chunks {
        let syn = ChunkedSynthesis::new(c.view(), k0, t.view(), n_fft, chunk).unwrap();
        let p = syn.chunk();
        let mut eta = vec![0.0; p];
        let mut exc = vec![0.0; p * (nch - 1)];
        let mut all = |syn: &ChunkedSynthesis| {
            let mut j = 0;
            while j < ns {
                let r = p.min(ns - j);
                let a = ArrayViewMut2::from_shape((r, 1), &mut eta[..r]).unwrap();
                let b = ArrayViewMut2::from_shape((r, nch - 1), &mut exc[..r * (nch - 1)]).unwrap();
                syn.fill_into(j, &mut [a, b]).unwrap();
                j += r;
            }
            std::hint::black_box(&exc);
        };
        for (label, serial) in [("serial", true), ("pool", false)] {
            let (mut best_cpu, mut best_wall) = (f64::INFINITY, f64::INFINITY);
            for _ in 0..reps + 1 {
                let (c0, w0) = (cpu(), Instant::now());
                if serial {
                    pool.install(|| all(&syn));
                } else {
                    all(&syn);
                }
                best_cpu = best_cpu.min(cpu() - c0);
                best_wall = best_wall.min(w0.elapsed().as_secs_f64());
            }
            println!(
                "{hours} h, {} zero channels, chunk {p:6} ({chunk:?}), held {:.2} MiB, {label:6}: {:6.1} ms CPU, {:6.1} ms wall  [{syn:?}]",
                zero,
                8.0 * syn.held_len() as f64 / (1 << 20) as f64,
                1e3 * best_cpu,
                1e3 * best_wall
            );
        }
    }
}

/// Nanoseconds per point of one in-place complex FFT (forward + inverse, halved) of candidate
/// lengths, best of 20.
fn ffts() {
    let mut planner = rustfft::FftPlanner::<f64>::new();
    for m in [
        16_384, 19_200, 24_000, 29_160, 31_104, 32_768, 40_500, 48_000, 49_152, 65_536, 72_900, 81_000, 98_304,
        102_400, 131_072, 145_800,
    ] {
        let (f, i) = (planner.plan_fft_forward(m), planner.plan_fft_inverse(m));
        let mut buf = vec![Complex64::new(0.5, 0.25); m];
        let mut scratch = vec![Complex64::new(0.0, 0.0); f.get_inplace_scratch_len().max(i.get_inplace_scratch_len())];
        let mut best = f64::INFINITY;
        for _ in 0..20 {
            let t0 = Instant::now();
            f.process_with_scratch(&mut buf, &mut scratch);
            i.process_with_scratch(&mut buf, &mut scratch);
            best = best.min(t0.elapsed().as_secs_f64());
            buf.iter_mut().for_each(|z| *z *= 1.0 / m as f64);
        }
        let mut out = vec![Complex64::new(0.0, 0.0); m];
        let mut sc2 =
            vec![Complex64::new(0.0, 0.0); f.get_outofplace_scratch_len().max(i.get_outofplace_scratch_len())];
        let mut best2 = f64::INFINITY;
        for _ in 0..20 {
            let t0 = Instant::now();
            f.process_outofplace_with_scratch(&mut buf, &mut out, &mut sc2);
            i.process_outofplace_with_scratch(&mut out, &mut buf, &mut sc2);
            best2 = best2.min(t0.elapsed().as_secs_f64());
            buf.iter_mut().for_each(|z| *z *= 1.0 / m as f64);
        }
        println!(
            "M {m:7}: {:6.2} ns/point in place (scratch {}), {:6.2} out of place (scratch {})",
            0.5e9 * best / m as f64,
            scratch.len(),
            0.5e9 * best2 / m as f64,
            sc2.len()
        );
    }
}
