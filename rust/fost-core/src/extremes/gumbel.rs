//! The Gumbel (extreme value type I) distribution of maxima, fitted to one maximum per run.
//!
//! F(x) = exp(-exp(-(x - mu) / beta)), location mu (the mode: the most probable maximum) and
//! scale beta > 0; mean mu + gamma beta, variance pi^2 beta^2 / 6, skewness
//! 12 sqrt(6) zeta(3) / pi^3 = 1.1395..., kurtosis 27/5 (Gumbel 1958, *Statistics of Extremes*,
//! Columbia University Press, ch. 6). The p-quantile is x_p = mu + beta y_p, y_p = -ln(-ln p).
//!
//! Estimators and their asymptotic standard errors (normal, delta method; the intervals are
//! x_hat +- z_{(1+c)/2} se):
//! * method of moments (Gumbel 1958, sec. 6.2.2): beta = s sqrt(6) / pi, mu = xbar - gamma beta,
//!   with s the sample standard deviation (n - 1). Then x_p = xbar + K s with the frequency factor
//!   K = sqrt(6) (y_p - gamma) / pi, and, from Var(xbar) = sigma^2/n,
//!   Var(s) = sigma^2 (b2 - 1) / (4n), Cov(xbar, s) = sigma^2 g1 / (2n) (Kendall & Stuart 1977,
//!   *The Advanced Theory of Statistics* I, sec. 10.5),
//!   Var(x_p) = sigma^2 / n (1 + g1 K + (b2 - 1) K^2 / 4) = sigma^2/n (1 + 1.1396 K + 1.1 K^2)
//!   (the classical standard error of the Gumbel quantile: Kite 1977, *Frequency and Risk Analyses
//!   in Hydrology*, sec. 8.3);
//! * maximum likelihood (Coles 2001, *An Introduction to Statistical Modeling of Extreme Values*,
//!   Springer, sec. 3.3): beta solves beta = xbar - sum x e^{-x/beta} / sum e^{-x/beta}, then
//!   mu = -beta ln(mean e^{-x/beta}). The inverse Fisher information per observation is
//!   (6 beta^2 / pi^2) [[(1 - gamma)^2 + pi^2/6, 1 - gamma], [1 - gamma, 1]], so
//!   Var(x_p) = beta^2 / n (1 + 6 (y_p + 1 - gamma)^2 / pi^2).
//!
//! Maxima without spread (a DOF the sea does not excite, e.g. sway in head seas) have the
//! degenerate distribution, the limit beta -> 0: a step at their value, every quantile and its
//! interval equal to it, the scale zero.

use super::normal::normal_quantile;
use crate::error::{FostError, Result};
use std::f64::consts::PI;

/// Euler's constant gamma.
pub const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;
/// Skewness of the Gumbel distribution, 12 sqrt(6) zeta(3) / pi^3.
pub const SKEWNESS: f64 = 1.139_547_099_404_648_7;
/// Kurtosis (not excess) of the Gumbel distribution.
pub const KURTOSIS: f64 = 5.4;

/// How the parameters are estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GumbelMethod {
    /// Method of moments.
    Moments,
    /// Maximum likelihood.
    MaximumLikelihood,
}

/// A fitted Gumbel distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GumbelFit {
    /// Location mu: the mode, i.e. the most probable maximum.
    pub location: f64,
    /// Scale beta > 0 (0 for maxima without spread: the degenerate distribution).
    pub scale: f64,
    /// Number of maxima fitted.
    pub n: usize,
    pub method: GumbelMethod,
}

/// -ln(-ln p), the reduced variate of the p-quantile.
fn reduced(p: f64) -> Result<f64> {
    if !(p > 0.0 && p < 1.0) {
        return Err(FostError::input("probability", format!("must lie in (0, 1), got {p}")));
    }
    Ok(-(-p.ln()).ln())
}

impl GumbelFit {
    /// A fit given by its parameters (as fitted before: nothing is refitted).
    pub fn new(location: f64, scale: f64, n: usize, method: GumbelMethod) -> Result<Self> {
        if !(location.is_finite() && scale.is_finite() && scale >= 0.0) {
            return Err(FostError::input(
                "scale",
                format!("location {location} must be finite and scale {scale} finite and >= 0"),
            ));
        }
        if n < 3 {
            return Err(FostError::input("n", format!("a fit needs >= 3 maxima, got {n}")));
        }
        Ok(GumbelFit { location, scale, n, method })
    }

    /// Cumulative distribution F(x).
    pub fn cdf(&self, x: f64) -> f64 {
        if self.scale == 0.0 {
            return if x >= self.location { 1.0 } else { 0.0 };
        }
        (-(-(x - self.location) / self.scale).exp()).exp()
    }

    /// The p-quantile x_p = mu + beta y_p.
    pub fn quantile(&self, p: f64) -> Result<f64> {
        Ok(self.location + self.scale * reduced(p)?)
    }

    /// Asymptotic standard error of the p-quantile estimate (module docs).
    pub fn quantile_se(&self, p: f64) -> Result<f64> {
        let y = reduced(p)?;
        let n = self.n as f64;
        let var = match self.method {
            GumbelMethod::Moments => {
                let k = 6f64.sqrt() * (y - EULER_GAMMA) / PI;
                let sigma2 = PI * PI * self.scale * self.scale / 6.0;
                sigma2 / n * (1.0 + SKEWNESS * k + 0.25 * (KURTOSIS - 1.0) * k * k)
            }
            GumbelMethod::MaximumLikelihood => {
                let u = y + 1.0 - EULER_GAMMA;
                self.scale * self.scale / n * (1.0 + 6.0 * u * u / (PI * PI))
            }
        };
        Ok(var.sqrt())
    }

    /// Two-sided confidence interval (lower, upper) of the p-quantile at level `confidence`.
    pub fn quantile_interval(&self, p: f64, confidence: f64) -> Result<(f64, f64)> {
        if !(confidence > 0.0 && confidence < 1.0) {
            return Err(FostError::input("confidence", format!("must lie in (0, 1), got {confidence}")));
        }
        let z = normal_quantile(0.5 * (1.0 + confidence))?;
        let (x, se) = (self.quantile(p)?, self.quantile_se(p)?);
        Ok((x - z * se, x + z * se))
    }

    /// The most probable maximum (the mode, mu).
    pub fn most_probable(&self) -> f64 {
        self.location
    }
}

fn moments(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// g(beta) = beta - xbar + sum x w / sum w, w = exp(-(x - c) / beta) with c = min x (no overflow),
/// and its derivative g' = 1 + Var_w(x) / beta^2 > 0 (so the root is unique); also ln mean w.
fn score(x: &[f64], mean: f64, c: f64, beta: f64) -> (f64, f64, f64) {
    let (mut sw, mut sxw, mut sx2w) = (0.0, 0.0, 0.0);
    for &v in x {
        let d = v - c;
        let w = (-d / beta).exp();
        sw += w;
        sxw += d * w;
        sx2w += d * d * w;
    }
    let r = sxw / sw;
    let var_w = (sx2w / sw - r * r).max(0.0);
    (beta - (mean - c) + r, 1.0 + var_w / (beta * beta), (sw / x.len() as f64).ln())
}

/// Fit a Gumbel distribution to the maxima `x` (at least 3, finite); maxima without spread (all
/// equal, or a sample standard deviation below 1e-14 of their mean) give the degenerate fit.
pub fn fit_gumbel(x: &[f64], method: GumbelMethod) -> Result<GumbelFit> {
    if x.len() < 3 {
        return Err(FostError::input("maxima", format!("need at least 3 values, got {}", x.len())));
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(FostError::input("maxima", "non-finite value"));
    }
    let (mean, s) = moments(x);
    let n = x.len();
    if s <= 1e-14 * mean.abs().max(f64::MIN_POSITIVE) {
        let all_equal = x.iter().all(|&v| v == x[0]);
        return Ok(GumbelFit { location: if all_equal { x[0] } else { mean }, scale: 0.0, n, method });
    }
    let beta_m = s * 6f64.sqrt() / PI;
    if method == GumbelMethod::Moments {
        return Ok(GumbelFit { location: mean - EULER_GAMMA * beta_m, scale: beta_m, n, method });
    }
    // Safeguarded Newton on the monotone g(beta): g(0+) = min x - xbar < 0, g(inf) = +inf.
    let c = x.iter().copied().fold(f64::INFINITY, f64::min);
    let (mut lo, mut hi) = (0.0, beta_m);
    while score(x, mean, c, hi).0 < 0.0 {
        lo = hi;
        hi *= 2.0;
    }
    let mut beta = beta_m;
    for _ in 0..200 {
        let (g, dg, _) = score(x, mean, c, beta);
        if g < 0.0 {
            lo = beta
        } else {
            hi = beta
        }
        let mut next = beta - g / dg;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - beta).abs() <= 1e-15 * beta || hi - lo <= 1e-15 * hi {
            beta = next;
            break;
        }
        beta = next;
    }
    let (g, _, lnw) = score(x, mean, c, beta);
    if g.is_nan() || g.abs() > 1e-9 * s {
        return Err(FostError::numerical("Gumbel maximum likelihood", format!("no convergence (score {g:.3e})")));
    }
    Ok(GumbelFit { location: c - beta * lnw, scale: beta, n, method })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::input_field;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha20Rng;

    fn draw(mu: f64, beta: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let u: f64 = rng.random::<f64>().max(1e-300);
                mu - beta * (-u.ln()).ln()
            })
            .collect()
    }

    /// The moments estimator reproduces the sample's mean and variance exactly:
    /// mu + gamma beta = xbar, pi^2 beta^2 / 6 = s^2.
    #[test]
    fn moments_reproduce_sample_moments() {
        let x = [3.1, 2.4, 5.0, 2.9, 3.7, 4.4, 2.2];
        let f = fit_gumbel(&x, GumbelMethod::Moments).unwrap();
        let (m, s) = moments(&x);
        assert!((f.location + EULER_GAMMA * f.scale - m).abs() < 1e-14);
        assert!((PI * PI * f.scale * f.scale / 6.0 - s * s).abs() < 1e-13);
        assert_eq!(f.most_probable(), f.location);
    }

    /// On the exact plotting-position quantiles of a known Gumbel (a sample whose moments tend
    /// to the closed-form ones), both estimators recover mu and beta.
    #[test]
    fn recovers_parameters_from_exact_quantiles() {
        let (mu, beta, n) = (7.0, 0.8, 200_000);
        let x: Vec<f64> = (0..n).map(|i| mu - beta * (-((i as f64 + 0.5) / n as f64).ln()).ln()).collect();
        for m in [GumbelMethod::Moments, GumbelMethod::MaximumLikelihood] {
            let f = fit_gumbel(&x, m).unwrap();
            assert!((f.location - mu).abs() < 1e-3 && (f.scale - beta).abs() < 2e-3, "{m:?}: {f:?}");
        }
    }

    /// Seeded samples from a known Gumbel: the estimates lie within 4 standard errors, and the
    /// MLE solves the likelihood equations.
    #[test]
    fn seeded_samples() {
        let (mu, beta) = (2.5, 0.4);
        let x = draw(mu, beta, 50_000, 11);
        for m in [GumbelMethod::Moments, GumbelMethod::MaximumLikelihood] {
            let f = fit_gumbel(&x, m).unwrap();
            let truth = GumbelFit { location: mu, scale: beta, n: x.len(), method: m };
            for p in [(-1f64).exp(), 0.9, 0.99] {
                let se = truth.quantile_se(p).unwrap();
                let err = f.quantile(p).unwrap() - truth.quantile(p).unwrap();
                assert!(err.abs() < 4.0 * se, "{m:?} p={p}: error {err} vs se {se}");
            }
        }
        let f = fit_gumbel(&x, GumbelMethod::MaximumLikelihood).unwrap();
        // d lnL / d mu = (n - sum e^{-z}) / beta = 0 at the MLE.
        let s: f64 = x.iter().map(|v| (-(v - f.location) / f.scale).exp()).sum();
        assert!((s / x.len() as f64 - 1.0).abs() < 1e-10, "{s}");
    }

    /// Coverage: over many seeded samples of 40 maxima, the 90 % interval of the 90 % quantile
    /// contains the true value in 90 % of them (binomial tolerance: 4 standard deviations).
    #[test]
    fn interval_coverage() {
        let (mu, beta, n, reps) = (10.0, 1.5, 40, 2000);
        let truth = mu + beta * reduced(0.9).unwrap();
        for m in [GumbelMethod::Moments, GumbelMethod::MaximumLikelihood] {
            let hits = (0..reps)
                .filter(|&r| {
                    let f = fit_gumbel(&draw(mu, beta, n, 1000 + r as u64), m).unwrap();
                    let (lo, hi) = f.quantile_interval(0.9, 0.9).unwrap();
                    lo <= truth && truth <= hi
                })
                .count();
            let rate = hits as f64 / reps as f64;
            let tol = 4.0 * (0.9f64 * 0.1 / reps as f64).sqrt();
            assert!((rate - 0.9).abs() < tol, "{m:?}: coverage {rate}");
        }
    }

    #[test]
    fn maxima_without_spread_give_the_degenerate_fit() {
        for m in [GumbelMethod::Moments, GumbelMethod::MaximumLikelihood] {
            let f = fit_gumbel(&[0.3, 0.3, 0.3, 0.3], m).unwrap();
            assert_eq!((f.location, f.scale, f.n), (0.3, 0.0, 4));
            assert_eq!(f.quantile(0.9).unwrap(), 0.3);
            assert_eq!(f.quantile_interval(0.9, 0.95).unwrap(), (0.3, 0.3));
            assert_eq!((f.cdf(0.3), f.cdf(0.2999)), (1.0, 0.0));
        }
    }

    #[test]
    fn bad_input() {
        assert_eq!(input_field(fit_gumbel(&[1.0, 2.0], GumbelMethod::Moments)), "maxima");
        assert_eq!(input_field(fit_gumbel(&[1.0, f64::NAN, 2.0], GumbelMethod::Moments)), "maxima");
        let f = fit_gumbel(&[1.0, 2.0, 4.0], GumbelMethod::Moments).unwrap();
        assert_eq!(input_field(GumbelFit::new(1.0, -1.0, 3, GumbelMethod::Moments)), "scale");
        assert_eq!(input_field(GumbelFit::new(1.0, 1.0, 2, GumbelMethod::Moments)), "n");
        assert_eq!(input_field(f.quantile(1.0)), "probability");
        assert_eq!(input_field(f.quantile_interval(0.5, 1.0)), "confidence");
    }
}
