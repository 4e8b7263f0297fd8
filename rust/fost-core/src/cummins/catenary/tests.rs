use super::*;

fn line(l: f64, w: f64, ea: f64, cb: f64) -> CatenaryLine {
    CatenaryLine { body: 0, fairlead: [0.0; 3], anchor: [0.0; 3], length: l, weight: w, ea, friction: cb }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The inextensible catenary in closed form (Irvine 1981, *Cable Structures*, eqs. 1.8-1.9):
/// a suspended length L_s from the touchdown point has x_s = H/w asinh(w L_s / H) and
/// z = H/w (sqrt(1 + (w L_s / H)^2) - 1); the rest of the line lies straight on the seabed.
#[test]
fn inextensible_touchdown_matches_the_closed_form() {
    let (l, w, h, ls) = (300.0, 1200.0, 2.0e5, 110.0);
    let c = line(l, w, 1e18, 0.0);
    let xs = h / w * (w * ls / h).asinh();
    let z = h / w * ((1.0 + (w * ls / h).powi(2)).sqrt() - 1.0);
    let s = c.solve(l - ls + xs, z, &mut Warm::default());
    assert!(rel(s.h, h) < 1e-8, "{} {}", s.h, h);
    assert!(rel(s.v, w * ls) < 1e-8);
    assert!(rel(s.laid, l - ls) < 1e-8 && s.va == 0.0 && rel(s.ha, h) < 1e-8);
}

/// Fully suspended inextensible catenary with anchor uplift: x = H/w (asinh(V/H) -
/// asinh(V_A/H)), z = H/w (sqrt(1 + (V/H)^2) - sqrt(1 + (V_A/H)^2)) (Irvine 1981, eq. 1.8).
#[test]
fn inextensible_suspended_matches_the_closed_form() {
    let (l, w, h, va) = (120.0, 800.0, 3.0e5, 2.0e4);
    let v = va + w * l;
    let c = line(l, w, 1e18, 0.0);
    let x = h / w * ((v / h).asinh() - (va / h).asinh());
    let z = h / w * ((1.0 + (v / h).powi(2)).sqrt() - (1.0 + (va / h).powi(2)).sqrt());
    let s = c.solve(x, z, &mut Warm::default());
    assert!(rel(s.h, h) < 1e-8 && rel(s.v, v) < 1e-8 && rel(s.va, va) < 1e-7, "{s:?}");
    assert_eq!(s.laid, 0.0);
}

/// Simpson quadrature of the elastic line's equilibrium: along the unstretched arc s from the
/// anchor, the tension components are (H(s), V(s)) and the position grows by
/// (H/T, V/T)(1 + T/EA) ds; on the seabed (V = 0) the tension falls by C_B w per metre towards
/// the anchor and stops at zero.
fn quadrature(l: f64, w: f64, ea: f64, cb: f64, h: f64, v: f64) -> (f64, f64) {
    let n = 200_000;
    let va = v - w * l;
    let lb = if va < 0.0 { -va / w } else { 0.0 };
    let simpson = |a: f64, b: f64, f: &dyn Fn(f64) -> (f64, f64)| {
        let d = (b - a) / n as f64;
        let (mut sx, mut sz) = (0.0, 0.0);
        for i in 0..=n {
            let c = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let (fx, fz) = f(a + i as f64 * d);
            sx += c * fx;
            sz += c * fz;
        }
        (sx * d / 3.0, sz * d / 3.0)
    };
    let laid = if lb > 0.0 { simpson(0.0, lb, &|s| (1.0 + (h - cb * w * (lb - s)).max(0.0) / ea, 0.0)).0 } else { 0.0 };
    let vmin = va.max(0.0);
    let (xs, zs) = simpson(lb, l, &|s| {
        let vs = vmin + w * (s - lb);
        let t = h.hypot(vs);
        (h / t * (1.0 + t / ea), vs / t * (1.0 + t / ea))
    });
    (laid + xs, zs)
}

#[test]
fn elastic_line_matches_the_quadrature_of_its_equilibrium() {
    // (L, w, EA, C_B, H, V): touchdown without and with friction (tension at the anchor and
    // zero tension along part of the laid length), and suspended with uplift.
    for &(l, w, ea, cb, h, v) in &[
        (250.0, 1500.0, 6e8, 0.0, 1.5e5, 1.2e5),
        (250.0, 1500.0, 6e8, 0.6, 1.5e5, 1.2e5),
        (250.0, 1500.0, 6e8, 1.0, 2.0e4, 1.0e5),
        (100.0, 1500.0, 2e8, 0.0, 4.0e5, 2.0e5),
        (900.0, 30.0, 5e7, 0.0, 1.0e6, 4.0e5),
    ] {
        let (x, z) = quadrature(l, w, ea, cb, h, v);
        let s = line(l, w, ea, cb).solve(x, z, &mut Warm::default());
        assert!(rel(s.h, h) < 1e-7 && rel(s.v, v) < 1e-7, "{l} {cb} {h} {v}: {s:?}");
        if cb > 0.0 {
            let lb = l - v / w;
            assert!((s.ha - (h - cb * w * lb).max(0.0)).abs() < 1e-6 * h);
        }
    }
}

#[test]
fn slack_vertical_and_seabed_limits() {
    let (l, w, ea) = (200.0, 1000.0, 5e8);
    let c = line(l, w, ea, 0.0);
    // Slack: the hanging length solves z = L_h + w L_h^2 / (2 EA).
    let z = 30.0;
    let s = c.solve(100.0, z, &mut Warm::default());
    let lh = s.v / w;
    assert!((lh + w * lh * lh / (2.0 * ea) - z).abs() < 1e-9 && s.h == 0.0 && rel(s.laid, l - lh) < 1e-12);
    // Vertical and taut: z = L + (V_A L + w L^2 / 2)/EA.
    let z = 200.5;
    let s = c.solve(0.0, z, &mut Warm::default());
    assert!((l + (s.va * l + 0.5 * w * l * l) / ea - z).abs() < 1e-9 && s.h == 0.0 && s.va > 0.0);
    // Nearly vertical: continuous with the vertical limit, stiffness as its limit.
    let t = c.solve(1e-6, z, &mut Warm::default());
    assert!(rel(t.v, s.v) < 1e-6 && rel(t.h / 1e-6, s.stiffness[0][0]) < 1e-2, "{t:?} {s:?}");
    // Wholly on the seabed, stretched: H = EA (X/L - 1).
    let s = c.solve(201.0, 0.0, &mut Warm::default());
    assert!(rel(s.h, ea * (201.0 / l - 1.0)) < 1e-12 && s.laid == l);
    // With friction and zero tension at the anchor: X - L = H^2 / (2 EA C_B w).
    let s = line(l, w, ea, 0.5).solve(200.01, 0.0, &mut Warm::default());
    assert!(rel(s.h * s.h / (2.0 * ea * 0.5 * w), 0.01) < 1e-9 && s.ha == 0.0);
}

/// From slack to taut: the warm-started sweep equals cold solves, H grows monotonically and
/// continuously, and the analytic stiffness equals central differences of the solution.
#[test]
fn sweep_from_slack_to_taut_is_continuous_and_warm_equals_cold() {
    let (l, w, ea, z) = (180.0, 1100.0, 7e8, 28.0);
    for cb in [0.0, 0.8] {
        let c = line(l, w, ea, cb);
        let mut warm = Warm::default();
        let mut prev = -1.0;
        let x_taut = (l * l - z * z).sqrt() * 1.004;
        let n = 4000;
        for i in 0..=n {
            let x = 120.0 + (x_taut - 120.0) * i as f64 / n as f64;
            let a = c.solve(x, z, &mut warm);
            let b = c.solve(x, z, &mut Warm::default());
            assert!((a.h - b.h).abs() <= 1e-7 * b.h.max(1.0) && (a.v - b.v).abs() <= 1e-7 * b.v, "{x}: {a:?} {b:?}");
            assert!(a.h >= prev, "{x}: {} < {prev}", a.h);
            prev = a.h;
            if i > 0 && i % 400 == 0 && a.h > 0.0 {
                let d = 1e-5 * l;
                let (hp, hm) = (c.solve(x + d, z, &mut Warm::default()), c.solve(x - d, z, &mut Warm::default()));
                let (vp, vm) = (c.solve(x, z + d, &mut Warm::default()), c.solve(x, z - d, &mut Warm::default()));
                let k = a.stiffness;
                let fd = [
                    [(hp.h - hm.h) / (2.0 * d), (vp.h - vm.h) / (2.0 * d)],
                    [(hp.v - hm.v) / (2.0 * d), (vp.v - vm.v) / (2.0 * d)],
                ];
                for r in 0..2 {
                    for q in 0..2 {
                        assert!(
                            (k[r][q] - fd[r][q]).abs() < 1e-4 * k[0][0].abs().max(k[1][1].abs()),
                            "{x} {cb}: {k:?} {fd:?}"
                        );
                    }
                }
                if cb == 0.0 {
                    assert!((k[0][1] - k[1][0]).abs() < 1e-9 * k[0][0].abs().max(k[1][1]));
                }
            }
        }
        assert!(prev > 1e6, "taut at the end: {prev}");
    }
}

#[test]
fn warm_start_takes_one_evaluation_for_small_steps() {
    let c = line(250.0, 1400.0, 8e8, 0.0);
    let mut warm = Warm::default();
    let s0 = c.solve(235.0, 29.0, &mut warm);
    assert!(s0.iterations < 100, "cold start converges from Peyrot's values: {}", s0.iterations);
    let (mut worst, mut more) = (0, 0);
    for i in 1..=2000 {
        let t = i as f64 * 0.025;
        let (x, z) = (235.0 + 0.8 * (0.6 * t).sin(), 29.0 + 0.5 * (0.9 * t).cos());
        let s = c.solve(x, z, &mut warm);
        worst = worst.max(s.iterations);
        more += usize::from(s.iterations > 1);
        // The accepted one-step correction equals the converged cold solve.
        let r = c.solve(x, z, &mut Warm::default());
        assert!(rel(s.h, r.h) < 1e-9 && rel(s.v, r.v) < 1e-9, "{s:?} {r:?}");
    }
    // Motions of about 1 cm per stage (0.5 m/s over half a 0.05 s step): one evaluation per
    // solve for all but a few.
    assert!(worst <= 2 && more < 40, "{worst} {more}");
}

#[test]
fn force_on_the_body_points_to_the_anchor_and_down() {
    let c = CatenaryLine {
        body: 0,
        fairlead: [10.0, 0.0, -5.0],
        anchor: [200.0, 50.0, -30.0],
        length: 205.0,
        weight: 1000.0,
        ea: 5e8,
        friction: 0.0,
    };
    let o = [[0.0; 3]];
    let r = [[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]];
    let mut g = [0.0; 6];
    let st = c.apply(&o, &r, &[0.0; 6], &mut Warm::default(), &mut g);
    let (dx, dy) = (190.0, 50.0);
    let xh = f64::hypot(dx, dy);
    let s = c.solve(xh, 25.0, &mut Warm::default());
    assert!(rel(g[0], s.h * dx / xh) < 1e-12 && rel(g[1], s.h * dy / xh) < 1e-12 && rel(g[2], -s.v) < 1e-12);
    // Moment of the fairlead force about the reference point: arm x force.
    let m = crate::cummins::geometry::cross([10.0, 0.0, -5.0], [g[0], g[1], g[2]]);
    for d in 0..3 {
        assert!((g[3 + d] - m[d]).abs() < 1e-9 * s.h);
    }
    assert!(rel(st.tension, s.h.hypot(s.v)) < 1e-12 && st.laid > 0.0 && st.uplift == 0.0);
}

/// The analytic 6 x 6 stiffness equals the central differences of the exact force, to 1e-5 of
/// each 3 x 3 block's largest entry (the differences carry about 1e-6 from the solver's
/// tolerance), in every regime away from its switching surfaces, with the body displaced and
/// rotated: suspended with anchor uplift (taut), touchdown, touchdown with friction (the
/// Jacobian is not symmetric then), slack (H = 0) and a line on a second body.
#[test]
fn analytic_stiffness_matches_central_differences() {
    use crate::cummins::mooring::{lines_stiffness, lines_stiffness_central};
    let origins = [[0.0, 0.0, 0.0], [40.0, 10.0, 0.0]];
    let mut x = vec![0.0; 12];
    x[..6].copy_from_slice(&[1.5, -0.7, 0.3, 0.05, -0.03, 0.2]);
    x[6..].copy_from_slice(&[-0.4, 0.2, -0.1, -0.02, 0.04, -0.1]);
    let cases = [
        // (body, fairlead, anchor, L, w, EA, C_B)
        (0, [10.0, -5.0, -3.0], [160.0, -20.0, -30.0], 150.0, 1200.0, 6e8, 0.0), // suspended, uplift
        (0, [10.0, -5.0, -3.0], [260.0, -40.0, -30.0], 300.0, 1200.0, 6e8, 0.0), // touchdown
        (0, [-8.0, 6.0, -2.0], [-250.0, 180.0, -30.0], 320.0, 900.0, 3e8, 0.6),  // friction
        (0, [5.0, 5.0, -2.0], [90.0, 60.0, -30.0], 200.0, 1000.0, 4e8, 0.0),     // slack, H = 0
        (1, [3.0, 2.0, -1.0], [240.0, 90.0, -30.0], 240.0, 300.0, 5e7, 0.0),     // second body
    ];
    for (ci, &(body, fairlead, anchor, length, weight, ea, friction)) in cases.iter().enumerate() {
        let c = CatenaryLine { body, fairlead, anchor, length, weight, ea, friction };
        let ka = lines_stiffness(&[], std::slice::from_ref(&c), &origins, &x);
        let kc = lines_stiffness_central(&[], std::slice::from_ref(&c), &origins, &x);
        let b = 6 * body;
        for (bi, bj) in [(0, 0), (0, 3), (3, 0), (3, 3)] {
            let at = |k: &[f64], i: usize, j: usize| k[(b + bi + i) * 12 + b + bj + j];
            let scale = (0..9).map(|e| at(&kc, e / 3, e % 3).abs()).fold(0.0, f64::max).max(1e-3);
            for e in 0..9 {
                let (i, j) = (e / 3, e % 3);
                let d = (at(&ka, i, j) - at(&kc, i, j)).abs();
                assert!(
                    d <= 1e-5 * scale,
                    "case {ci} block ({bi},{bj}) [{i}][{j}]: {} vs {}",
                    at(&ka, i, j),
                    at(&kc, i, j)
                );
            }
        }
        // Nothing outside the line's body block.
        for i in 0..12 {
            for j in 0..12 {
                if !(b..b + 6).contains(&i) || !(b..b + 6).contains(&j) {
                    assert_eq!(ka[i * 12 + j], 0.0);
                }
            }
        }
    }
}

/// The RK stages' fast path (warm predictor, accepted small Newton corrections) gives the
/// fairlead force of the full solve (cold, Newton converged to 1e-11 L in the end
/// separation) to 1e-9 of the tension plus the full solve's own tolerance in force (its
/// stiffness times 1e-11 L, which is about 2e-9 of the tension on a taut line), over a slow-drift-like motion at the stages of an RK4
/// step of 0.05 s: a slow surge of +-17 m (period 200 s) with a wave-frequency surge of 1.2 m
/// (9 s) and heave of 0.6 m, so that the line goes from slack (H = 0) through touchdown to
/// taut with anchor uplift and back, with and without seabed friction.
#[test]
fn fast_path_equals_the_full_solve_from_slack_to_taut() {
    let (l, w, ea, z0) = (180.0, 1100.0, 7e8, 28.0);
    for cb in [0.0, 0.6] {
        let c = line(l, w, ea, cb);
        let mut warm = Warm::default();
        let (mut slack, mut touchdown, mut uplift, mut fast) = (0, 0, 0, 0);
        let mut worst: f64 = 0.0;
        let dt = 0.05;
        for n in 0..8000 {
            for frac in [0.0, 0.5, 0.5, 1.0] {
                let t = (n as f64 + frac) * dt;
                let x = 162.0 + 17.0 * (std::f64::consts::TAU * t / 200.0).sin() + 1.2 * (0.7 * t).sin();
                let z = z0 + 0.6 * (0.7 * t + 0.4).sin();
                let was_warm = warm.valid;
                let a = c.solve(x, z, &mut warm);
                let b = c.solve(x, z, &mut Warm::default());
                // 1e-9 of the tension, plus the force the full solve's own tolerance allows
                // (its stiffness times 1e-11 L: about 2e-9 of the tension when taut).
                let tension = b.h.hypot(b.v);
                let k = b.stiffness;
                let allowed =
                    1e-9 * tension + (k[0][0].abs() + k[0][1].abs() + k[1][0].abs() + k[1][1].abs()) * 1e-11 * l;
                let d = (a.h - b.h).hypot(a.v - b.v);
                worst = worst.max(d / allowed);
                assert!(d <= allowed, "cb {cb} t {t} x {x} z {z}: {a:?} {b:?}");
                assert!((a.ha - b.ha).abs() <= allowed && (a.va - b.va).abs() <= allowed);
                slack += usize::from(b.h == 0.0);
                touchdown += usize::from(b.h > 0.0 && b.laid > 0.0);
                uplift += usize::from(b.va > 0.0);
                fast += usize::from(was_warm && a.iterations <= 2);
            }
        }
        // Every regime is visited, and nearly all stages away from slack take the fast path.
        assert!(slack > 1000 && touchdown > 1000 && uplift > 1000, "{slack} {touchdown} {uplift}");
        assert!(fast as f64 > 0.99 * (32000 - slack) as f64, "{fast} of {}", 32000 - slack);
        eprintln!("cb {cb}: worst force difference {worst:.2} of the allowed; {slack} slack, {touchdown} touchdown, {uplift} uplift, {fast} fast");
    }
}

/// The grouped evaluation of a stage's lines ([`apply_all`]) gives, bit for bit, the forces,
/// states and warm starts of solving the lines one after another ([`CatenaryLine::apply`]):
/// six lines (a group of four and one of two) on two bodies, one of them slack at times,
/// through a moving sequence of states.
#[test]
fn grouped_lines_equal_lines_one_by_one() {
    let origins = [[0.0, 0.0, 0.0], [60.0, 0.0, 0.0]];
    let mk = |body, fairlead, anchor, length| CatenaryLine {
        body,
        fairlead,
        anchor,
        length,
        weight: 1200.0,
        ea: 6e8,
        friction: 0.3,
    };
    let lines = [
        mk(0, [10.0, 10.0, 0.0], [150.0, 150.0, -30.0], 205.0),
        mk(0, [-10.0, 10.0, 0.0], [-150.0, 150.0, -30.0], 205.0),
        mk(0, [-10.0, -10.0, 0.0], [-150.0, -150.0, -30.0], 220.0),
        mk(0, [10.0, -10.0, 0.0], [150.0, -150.0, -30.0], 199.0),
        mk(1, [5.0, 0.0, -2.0], [240.0, 0.0, -30.0], 210.0),
        mk(1, [-5.0, 0.0, -2.0], [-60.0, 0.0, -30.0], 140.0),
    ];
    let (mut wa, mut wb) = (vec![Warm::default(); 6], vec![Warm::default(); 6]);
    let mut slack = 0;
    for n in 0..2000 {
        let t = 0.025 * n as f64;
        let mut x = vec![0.0; 12];
        x[..6].copy_from_slice(&[
            6.0 * (0.05 * t).sin(),
            0.5 * (0.7 * t).cos(),
            0.4 * (0.8 * t).sin(),
            0.02,
            0.05 * (0.7 * t).sin(),
            0.01,
        ]);
        x[6..].copy_from_slice(&[
            -9.0 * (0.05 * t).sin(),
            0.2,
            -0.3 * (0.8 * t).sin(),
            0.0,
            -0.03 * (0.7 * t).cos(),
            0.0,
        ]);
        let rots = crate::cummins::geometry::rotations(&x);
        let (mut ga, mut gb) = (vec![0.0; 12], vec![0.0; 12]);
        let mut sa = [LineState::default(); 6];
        apply_all(&lines, &origins, &rots, &x, &mut wa, &mut ga, true, |k, st| sa[k] = st);
        for (k, ln) in lines.iter().enumerate() {
            let sb = ln.apply(&origins, &rots, &x, &mut wb[k], &mut gb);
            assert_eq!(sa[k], sb, "line {k} at {t}");
        }
        assert_eq!(ga, gb, "{t}");
        assert_eq!(wa, wb, "{t}");
        // The last line is slack (H = 0, no warm start) part of the time.
        slack += usize::from(!wb[5].valid);
    }
    assert!(slack > 100 && slack < 1900, "{slack}");
}
