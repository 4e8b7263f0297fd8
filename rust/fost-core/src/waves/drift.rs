//! The second-order (difference-frequency) wave force of a sea of components, synthesised one
//! time chunk at a time like the first-order sea (`chunked`), so that a run's memory does not
//! grow with its duration.
//!
//! For a sea eta(t) = Re sum_i c_i e^{i w_i t} (complex amplitudes c_i at w_i = (k0 + i) dw),
//! the difference-frequency force of a body with the QTF Q-(w_i, w_j) (Hermitian,
//! Q-(w_j, w_i) = conj Q-(w_i, w_j); its diagonal the mean drift coefficient D(w_i); WAMIT's
//! normalisation with fost's phase convention, `docs/conventions.md`) is
//!
//!   F2(t) = Re sum_i sum_j c_i conj(c_j) Q-_ij e^{i (w_i - w_j) t}
//!
//! (Pinkster 1980, *Low frequency second order wave exciting forces on floating structures*,
//! thesis TU Delft, eq. IV.18; WAMIT User Manual v7, sec. 11.1). A regular wave of amplitude A
//! gives the mean force A^2 D(w). Two syntheses are offered:
//!
//! * **Newman's approximation** (Newman 1974, *Second-order, slowly-varying forces on vessels
//!   in irregular waves*, Proc. Int. Symp. Dynamics of Marine Vehicles and Structures in Waves,
//!   London, pp. 182-186): Q-_ij ~ (D(w_i) + D(w_j)) / 2, real, the sign of D kept. Then the
//!   double sum factorises exactly into a product of two analytic signals,
//!
//!     F2(t) = Re[ u(t) conj(z(t)) ],  z(t) = sum_i c_i e^{i w_i t},  u(t) = sum_i c_i D_i e^{i w_i t},
//!
//!   because the pair (i, j) and (j, i) of u conj(z) carry D_i + D_j on Re[c_i conj(c_j) e^{..}].
//!   z and u are complex first-order syntheses (the chirp-z transform of `chunked` gives the
//!   complex series whose real part is the first-order channel), so the cost per step is that
//!   of 1 + n_dof first-order channels, independent of the number of component pairs; every
//!   pair is kept (no cut-off in the difference frequency).
//! * **Full QTF**: with w_i - w_j = m dw on the FFT grid, the force is a sum over the difference
//!   frequencies m dw, m = 0 .. M,
//!
//!   ```text
//!   F2(t) = b_0 + Re sum_{m=1}^{M} b_m e^{i m dw t},
//!   b_0 = sum_i |c_i|^2 Q-_ii,   b_m = 2 sum_j c_{j+m} conj(c_j) Q-(w_{j+m}, w_j),
//!   ```
//!
//!   (the pairs (i, j) and (j, i) are one term by the Hermitian symmetry), so the b_m are made
//!   once per run (O(K M) per DOF) and synthesised at m dw by the chunked chirp-z transform of
//!   `chunked` with k0 = 1: the cost per step is that of one first-order channel per DOF. M dw
//!   is the highest difference frequency kept. Q- is interpolated bilinearly in (w_i, w_j) on
//!   the QTF's own frequency grid (so its values at the grid nodes, and any steep variation
//!   away from the diagonal that the grid resolves, are kept as they are), zero for a pair with
//!   either frequency outside the grid.
//!
//! The sum-frequency part is not synthesised (it excites no slow motion of a moored body).

use super::chunked::ChunkedSynthesis;
use crate::error::{FostError, Result};
use ndarray::{Array1, Array2, ArrayView1, ArrayView2, ArrayView3};
use num_complex::Complex64;
use rayon::prelude::*;

/// Bilinear weights of a component frequency on a grid: the cell's lower node and the
/// fraction towards the upper one, None outside [grid[0], grid[last]].
pub(super) fn cell(grid: ArrayView1<f64>, w: f64) -> Option<(usize, f64)> {
    let n = grid.len();
    if n < 2 || !(w >= grid[0] && w <= grid[n - 1]) {
        return None;
    }
    let j = grid.iter().position(|&g| g > w).unwrap_or(n - 1).clamp(1, n - 1);
    let (a, b) = (grid[j - 1], grid[j]);
    Some((j - 1, (w - a) / (b - a)))
}

/// The QTF Q-(w_a, w_b) of every DOF (n values into `out`) by bilinear interpolation in
/// (w_a, w_b) on its grid; zeros when either frequency lies outside it (the tests' oracle).
#[cfg(test)]
fn qtf_at(q: &ArrayView3<Complex64>, ca: Option<(usize, f64)>, cb: Option<(usize, f64)>, out: &mut [Complex64]) {
    let (Some((ia, fa)), Some((ib, fb))) = (ca, cb) else {
        out.iter_mut().for_each(|z| *z = Complex64::new(0.0, 0.0));
        return;
    };
    let nq = q.dim().0;
    let (ia1, ib1) = ((ia + 1).min(nq - 1), (ib + 1).min(nq - 1));
    let w = [(1.0 - fa) * (1.0 - fb), fa * (1.0 - fb), (1.0 - fa) * fb, fa * fb];
    for (d, o) in out.iter_mut().enumerate() {
        *o = q[[ia, ib, d]] * w[0] + q[[ia1, ib, d]] * w[1] + q[[ia, ib1, d]] * w[2] + q[[ia1, ib1, d]] * w[3];
    }
}

/// The difference-frequency components b_0 .. b_M (M + 1, n) of the module docs for the
/// components `c` at w_i = (k0 + i) dw and the QTF `q` (n_q, n_q, n) on `qtf_omega` (rad/s,
/// increasing): b_0 (real) the mean force, b_m the complex amplitude at m dw.
pub fn difference_components(
    c: ArrayView1<Complex64>,
    k0: usize,
    dw: f64,
    qtf_omega: ArrayView1<f64>,
    q: ArrayView3<Complex64>,
    m_max: usize,
) -> Result<Array2<Complex64>> {
    crate::validate::frequencies("qtf_omega", qtf_omega)?;
    let (na, nb, n) = q.dim();
    if na != qtf_omega.len() || nb != na || na < 2 {
        return Err(FostError::input(
            "qtf",
            format!("shape {:?}, expected ({nq}, {nq}, n) on qtf_omega (at least 2)", q.dim(), nq = qtf_omega.len()),
        ));
    }
    if q.iter().chain(c.iter()).any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(FostError::input("qtf", "non-finite QTF value or component amplitude"));
    }
    if dw.is_nan() || dw <= 0.0 {
        return Err(FostError::input("dw", format!("must be > 0, got {dw}")));
    }
    let nk = c.len();
    let m_max = m_max.min(nk.saturating_sub(1));
    let mut out = Array2::zeros((m_max + 1, n));
    // Only the DOFs whose QTF is not identically zero (a symmetric hull in head seas has none in
    // sway, roll and yaw) and only the components inside the QTF's grid (the others carry no
    // force) enter the O(K M) pair sums; the result is the same, exactly.
    let active: Vec<usize> =
        (0..n).filter(|&d| q.index_axis(ndarray::Axis(2), d).iter().any(|z| z.norm_sqr() > 0.0)).collect();
    let cells: Vec<Option<(usize, f64)>> = (0..nk).map(|i| cell(qtf_omega, (k0 + i) as f64 * dw)).collect();
    let (Some(lo), Some(hi)) = (cells.iter().position(Option::is_some), cells.iter().rposition(Option::is_some)) else {
        return Ok(out);
    };
    if active.is_empty() {
        return Ok(out);
    }
    // The active DOFs' QTF, contiguous per node pair: qa[(ia * nq + ib) * na + a].
    let nq = qtf_omega.len();
    let na = active.len();
    let mut qa = vec![Complex64::new(0.0, 0.0); nq * nq * na];
    for ia in 0..nq {
        for ib in 0..nq {
            for (a, &d) in active.iter().enumerate() {
                qa[(ia * nq + ib) * na + a] = q[[ia, ib, d]];
            }
        }
    }
    // Within one cell pair (ia, ib) the bilinear weights are 1 - fa - fb + fa fb, fa - fa fb,
    // fb - fa fb and fa fb, so each pair adds its product p to four moment sums
    // (sum p, sum fa p, sum fb p, sum fa fb p), and the DOFs' QTF values enter once per cell
    // pair (flush), not once per component pair: the same sums, in a different order.
    let rows: Vec<Vec<Complex64>> = (0..=m_max.min(hi - lo))
        .into_par_iter()
        .map(|m| {
            let mut acc = vec![Complex64::new(0.0, 0.0); na];
            let zero = Complex64::new(0.0, 0.0);
            let mut sums = [zero; 4];
            let mut current: Option<(usize, usize)> = None;
            let flush = |acc: &mut [Complex64], key: (usize, usize), s: &[Complex64; 4]| {
                let (ia, ib) = key;
                let (ia1, ib1) = ((ia + 1).min(nq - 1), (ib + 1).min(nq - 1));
                let w = [s[0] - s[1] - s[2] + s[3], s[1] - s[3], s[2] - s[3], s[3]];
                let nodes = [(ia * nq + ib) * na, (ia1 * nq + ib) * na, (ia * nq + ib1) * na, (ia1 * nq + ib1) * na];
                for (a, acc_a) in acc.iter_mut().enumerate() {
                    *acc_a += w[0] * qa[nodes[0] + a]
                        + w[1] * qa[nodes[1] + a]
                        + w[2] * qa[nodes[2] + a]
                        + w[3] * qa[nodes[3] + a];
                }
            };
            // Pairs (i, j) = (j + m, j), both inside the grid.
            for j in lo..=(hi - m) {
                let (Some((ia, fa)), Some((ib, fb))) = (cells[j + m], cells[j]) else { continue };
                if current != Some((ia, ib)) {
                    if let Some(key) = current {
                        flush(&mut acc, key, &sums);
                    }
                    current = Some((ia, ib));
                    sums = [zero; 4];
                }
                let p = c[j + m] * c[j].conj();
                sums[0] += p;
                sums[1] += p * fa;
                sums[2] += p * fb;
                sums[3] += p * (fa * fb);
            }
            if let Some(key) = current {
                flush(&mut acc, key, &sums);
            }
            // b_0 is real: |c_i|^2 times the (real) diagonal of a Hermitian QTF; b_m = 2 sum.
            acc.iter().map(|a| if m == 0 { Complex64::new(a.re, 0.0) } else { a * 2.0 }).collect()
        })
        .collect();
    for (m, r) in rows.iter().enumerate() {
        for (a, z) in r.iter().enumerate() {
            out[[m, active[a]]] = *z;
        }
    }
    Ok(out)
}

#[derive(Debug)]
enum Kind {
    /// Channels [z, u_d for d in `dofs`], synthesised as complex (analytic) series.
    Newman { synth: ChunkedSynthesis, dofs: Vec<usize> },
    /// One channel per DOF: Re sum_m b_m e^{i m dw t}, plus the constant b_0.
    Qtf { synth: ChunkedSynthesis, mean: Vec<f64> },
}

/// The slow-drift force of one realisation, rows of the half-step grid made on demand.
#[derive(Debug)]
pub struct DriftSynthesis {
    n: usize,
    kind: Kind,
}

impl DriftSynthesis {
    /// Newman's approximation for the components `c` (K) at w_k = (k0 + k) dw on the grid of
    /// `n_fft` and the mean drift coefficients `d` (K, n) at those components (module docs).
    pub fn newman(
        c: ArrayView1<Complex64>,
        k0: usize,
        d: ArrayView2<f64>,
        n_fft: usize,
        chunk: Option<usize>,
    ) -> Result<Self> {
        let (nk, n) = d.dim();
        if nk != c.len() {
            return Err(FostError::input("drift", format!("{nk} rows for {} components", c.len())));
        }
        crate::validate::finite("drift", d)?;
        let dofs: Vec<usize> = (0..n).filter(|&i| d.column(i).iter().any(|&x| x != 0.0)).collect();
        let mut tr = Array2::zeros((nk, 1 + dofs.len()));
        for k in 0..nk {
            tr[[k, 0]] = Complex64::new(1.0, 0.0);
            for (a, &i) in dofs.iter().enumerate() {
                tr[[k, 1 + a]] = Complex64::new(d[[k, i]], 0.0);
            }
        }
        let synth = ChunkedSynthesis::analytic(c, k0, tr.view(), n_fft, chunk)?;
        Ok(Self { n, kind: Kind::Newman { synth, dofs } })
    }

    /// The full difference-frequency QTF `q` (n_q, n_q, n) on `qtf_omega`, for the components
    /// `c` at w_k = (k0 + k) dw, dw = 2 pi / (n_fft h), keeping the difference frequencies
    /// m dw for m <= `m_max` (module docs).
    #[allow(clippy::too_many_arguments)]
    pub fn qtf(
        c: ArrayView1<Complex64>,
        k0: usize,
        dw: f64,
        qtf_omega: ArrayView1<f64>,
        q: ArrayView3<Complex64>,
        m_max: usize,
        n_fft: usize,
        chunk: Option<usize>,
    ) -> Result<Self> {
        let b = difference_components(c, k0, dw, qtf_omega, q, m_max)?;
        let n = b.ncols();
        let mean = b.row(0).iter().map(|z| z.re).collect();
        let mm = b.nrows() - 1;
        let ones = Array1::from_elem(mm, Complex64::new(1.0, 0.0));
        let synth = ChunkedSynthesis::new(ones.view(), 1, b.slice(ndarray::s![1.., ..]), n_fft, chunk)?;
        Ok(Self { n, kind: Kind::Qtf { synth, mean } })
    }

    /// Number of DOFs (values per row).
    pub fn dofs(&self) -> usize {
        self.n
    }

    /// Rows filled per call at most.
    pub fn chunk(&self) -> usize {
        match &self.kind {
            Kind::Newman { synth, .. } | Kind::Qtf { synth, .. } => synth.chunk(),
        }
    }

    /// Numbers held (complex counted as two).
    pub fn held_len(&self) -> usize {
        match &self.kind {
            Kind::Newman { synth, .. } | Kind::Qtf { synth, .. } => synth.held_len(),
        }
    }

    /// Rows [j0, j0 + rows) of the force into `out` (rows x n, row-major), rows <= chunk.
    pub fn fill(&self, j0: usize, rows: usize, out: &mut [f64]) -> Result<()> {
        let n = self.n;
        if out.len() != rows * n {
            return Err(FostError::input("rows", format!("{} values for {rows} rows of {n}", out.len())));
        }
        match &self.kind {
            Kind::Newman { synth, dofs } => {
                // z and u_d as complex (analytic) series, one transform each.
                let s = synth.fill_analytic(j0, rows)?;
                out.iter_mut().for_each(|x| *x = 0.0);
                if s[0].is_empty() {
                    return Ok(());
                }
                for (a, &i) in dofs.iter().enumerate() {
                    if s[1 + a].is_empty() {
                        continue;
                    }
                    for (r, (u, z)) in s[1 + a].iter().zip(&s[0]).enumerate() {
                        out[r * n + i] = u.re * z.re + u.im * z.im;
                    }
                }
            }
            Kind::Qtf { synth, mean } => {
                let mut view = ndarray::ArrayViewMut2::from_shape((rows, n), out)
                    .map_err(|e| FostError::input("rows", e.to_string()))?;
                synth.fill_into(j0, &mut [view.view_mut()])?;
                for mut row in view.rows_mut() {
                    for (x, m) in row.iter_mut().zip(mean) {
                        *x += m;
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array3;

    /// A random-ish Hermitian QTF (n_q, n_q, n) varying steeply away from the diagonal.
    fn hermitian(qw: &Array1<f64>, n: usize) -> Array3<Complex64> {
        let nq = qw.len();
        Array3::from_shape_fn((nq, nq, n), |(a, b, d)| {
            let (wa, wb) = (qw[a], qw[b]);
            let re = (1.0 + d as f64) * (wa * wa + wb * wb) * (1.0 + 3.0 * ((wa - wb) * 7.0).cos());
            let im = (d as f64 - 0.5) * (wa - wb) * 40.0 * (wa + wb);
            Complex64::new(re, im)
        })
    }

    /// The double sum over pairs of the module docs at t_j = j h, with the QTF given per pair.
    fn direct(
        c: &Array1<Complex64>,
        w: &Array1<f64>,
        qij: &dyn Fn(usize, usize, usize) -> Complex64,
        n: usize,
        h: f64,
        rows: std::ops::Range<usize>,
    ) -> Array2<f64> {
        let mut out = Array2::zeros((rows.len(), n));
        for (r, j) in rows.enumerate() {
            let t = j as f64 * h;
            for d in 0..n {
                let mut s = 0.0;
                for a in 0..c.len() {
                    for b in 0..c.len() {
                        s += (c[a] * c[b].conj() * qij(a, b, d) * Complex64::from_polar(1.0, (w[a] - w[b]) * t)).re;
                    }
                }
                out[[r, d]] = s;
            }
        }
        out
    }

    fn chunks(syn: &DriftSynthesis, j0: usize, len: usize) -> Array2<f64> {
        let n = syn.dofs();
        let mut out = Array2::zeros((len, n));
        let mut j = 0;
        while j < len {
            let r = syn.chunk().min(len - j);
            let mut buf = vec![f64::NAN; r * n];
            syn.fill(j0 + j, r, &mut buf).unwrap();
            for q in 0..r {
                for d in 0..n {
                    out[[j + q, d]] = buf[q * n + d];
                }
            }
            j += r;
        }
        out
    }

    fn max_rel(a: &Array2<f64>, b: &Array2<f64>) -> f64 {
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        a.iter().zip(b.iter()).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
    }

    fn components(nk: usize, seed: u64) -> Array1<Complex64> {
        let ph = crate::waves::phases::phases(seed, nk);
        Array1::from_iter((0..nk).map(|k| Complex64::from_polar(0.2 + (k as f64 * 0.37).sin().abs(), ph[k])))
    }

    /// Newman's product of analytic signals equals the double sum with Q = (D_i + D_j) / 2 to
    /// 1e-12 of the largest value (D of both signs, a zero DOF written as exact zeros), in
    /// chunks of 1 .. all rows and from starts past 0.
    #[test]
    fn newman_equals_the_double_sum() {
        let (n_fft, k0, nk, h) = (600, 5, 45, 0.2);
        let dw = std::f64::consts::TAU / (n_fft as f64 * h);
        let w = Array1::from_iter((0..nk).map(|k| (k0 + k) as f64 * dw));
        let c = components(nk, 3);
        let d =
            Array2::from_shape_fn(
                (nk, 3),
                |(k, i)| if i == 1 { 0.0 } else { (w[k] * (2.0 + i as f64)).sin() * 1e3 - 200.0 },
            );
        let want = direct(&c, &w, &|a, b, i| Complex64::new(0.5 * (d[[a, i]] + d[[b, i]]), 0.0), 3, h, 0..300);
        for chunk in [Some(1), Some(17), None] {
            let syn = DriftSynthesis::newman(c.view(), k0, d.view(), n_fft, chunk).unwrap();
            let got = chunks(&syn, 0, 300);
            assert!(max_rel(&got, &want) < 1e-12, "{chunk:?}: {:e}", max_rel(&got, &want));
            assert!(got.column(1).iter().all(|&x| x == 0.0));
        }
        let syn = DriftSynthesis::newman(c.view(), k0, d.view(), n_fft, Some(40)).unwrap();
        let late = direct(&c, &w, &|a, b, i| Complex64::new(0.5 * (d[[a, i]] + d[[b, i]]), 0.0), 3, h, 450..520);
        assert!(max_rel(&chunks(&syn, 450, 70), &late) < 1e-12);
    }

    /// The full-QTF synthesis (all differences kept) equals the double sum with the QTF
    /// interpolated bilinearly per pair, to 1e-12 of the largest value; the components outside
    /// the QTF's grid carry no force; with M < K - 1 it equals the double sum over the pairs
    /// with |i - j| <= M.
    #[test]
    fn qtf_synthesis_equals_the_double_sum() {
        let (n_fft, k0, nk, h) = (512, 3, 40, 0.25);
        let dw = std::f64::consts::TAU / (n_fft as f64 * h);
        let w = Array1::from_iter((0..nk).map(|k| (k0 + k) as f64 * dw));
        let qw = Array1::from_iter((0..9).map(|i| 0.3 + 0.17 * i as f64 + 0.005 * (i * i) as f64));
        // DOF 1 identically zero (skipped by the pair sums, and must come out exactly zero).
        let mut q = hermitian(&qw, 3);
        q.index_axis_mut(ndarray::Axis(2), 1).fill(Complex64::new(0.0, 0.0));
        let c = components(nk, 11);
        let pair = |a: usize, b: usize, d: usize| {
            let mut v = [Complex64::new(0.0, 0.0); 3];
            qtf_at(&q.view(), cell(qw.view(), w[a]), cell(qw.view(), w[b]), &mut v);
            v[d]
        };
        assert!(
            cell(qw.view(), w[0]).is_none() && cell(qw.view(), w[nk - 1]).is_none(),
            "test components must straddle the grid"
        );
        // The interpolated QTF is Hermitian and equals the grid's values at its nodes.
        let mut v = [Complex64::new(0.0, 0.0); 3];
        qtf_at(&q.view(), cell(qw.view(), qw[3]), cell(qw.view(), qw[5]), &mut v);
        assert!((v[2] - q[[3, 5, 2]]).norm() < 1e-12 * q[[3, 5, 2]].norm());
        assert!((pair(20, 9, 2) - pair(9, 20, 2).conj()).norm() < 1e-12);
        let want = direct(&c, &w, &pair, 3, h, 0..260);
        for chunk in [Some(1), Some(50), None] {
            let syn = DriftSynthesis::qtf(c.view(), k0, dw, qw.view(), q.view(), nk, n_fft, chunk).unwrap();
            let got = chunks(&syn, 0, 260);
            assert!(max_rel(&got, &want) < 1e-12, "{chunk:?}: {:e}", max_rel(&got, &want));
            assert!(got.column(1).iter().all(|&x| x == 0.0));
        }
        let mm = 6;
        let band = direct(
            &c,
            &w,
            &|a, b, d| if a.abs_diff(b) <= mm { pair(a, b, d) } else { Complex64::new(0.0, 0.0) },
            3,
            h,
            100..200,
        );
        let syn = DriftSynthesis::qtf(c.view(), k0, dw, qw.view(), q.view(), mm, n_fft, None).unwrap();
        assert!(max_rel(&chunks(&syn, 100, 100), &band) < 1e-12);
    }

    /// With the Newman QTF Q_ij = (D_i + D_j) / 2 on the components' own grid, the two
    /// syntheses agree to 1e-12, and the mean over one period equals sum |c_k|^2 D_k.
    #[test]
    fn newman_and_qtf_agree_on_a_newman_qtf_and_the_mean_is_exact() {
        let (n_fft, k0, nk, h) = (400, 4, 30, 0.3);
        let dw = std::f64::consts::TAU / (n_fft as f64 * h);
        let w = Array1::from_iter((0..nk).map(|k| (k0 + k) as f64 * dw));
        let dd = w.mapv(|x| 1e4 * (x - 0.8) * x);
        let q = Array3::from_shape_fn((nk, nk, 1), |(a, b, _)| Complex64::new(0.5 * (dd[a] + dd[b]), 0.0));
        let c = components(nk, 5);
        let d2 = dd.clone().insert_axis(ndarray::Axis(1));
        let newman = DriftSynthesis::newman(c.view(), k0, d2.view(), n_fft, None).unwrap();
        let full = DriftSynthesis::qtf(c.view(), k0, dw, w.view(), q.view(), nk, n_fft, None).unwrap();
        let (a, b) = (chunks(&newman, 0, n_fft), chunks(&full, 0, n_fft));
        assert!(max_rel(&a, &b) < 1e-12, "{:e}", max_rel(&a, &b));
        let mean: f64 = c.iter().zip(dd.iter()).map(|(c, d)| c.norm_sqr() * d).sum();
        let got = a.column(0).sum() / n_fft as f64;
        assert!((got - mean).abs() < 1e-12 * mean.abs(), "{got} {mean}");
    }

    #[test]
    fn bad_shapes_are_refused() {
        let c = components(10, 1);
        let qw = Array1::from_vec(vec![0.5, 1.0]);
        assert!(DriftSynthesis::newman(c.view(), 1, Array2::zeros((9, 2)).view(), 64, None).is_err());
        assert!(difference_components(c.view(), 1, 0.1, qw.view(), Array3::zeros((3, 3, 1)).view(), 5).is_err());
        assert!(difference_components(c.view(), 1, 0.0, qw.view(), Array3::zeros((2, 2, 1)).view(), 5).is_err());
        let mut nan = Array3::zeros((2, 2, 1));
        nan[[0, 1, 0]] = Complex64::new(f64::NAN, 0.0);
        assert!(difference_components(c.view(), 1, 0.1, qw.view(), nan.view(), 5).is_err());
    }
}
