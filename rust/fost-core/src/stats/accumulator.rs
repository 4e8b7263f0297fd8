//! A one-pass, constant-memory accumulator of one channel's [`Summary`]: what both a stored
//! series ([`super::summary()`]) and a streaming run ([`crate::ensemble::StatisticsRecorder`]) feed, so a
//! run reduced while it integrates equals the same run reduced afterwards, bit for bit.

use super::summary::Summary;
use crate::error::{FostError, Result};

/// Running max, min, mean and variance (Welford 1962, Technometrics 4(3): the update
/// mean_k = mean_{k-1} + d / k, M2_k = M2_{k-1} + d (x_k - mean_k), d = x_k - mean_{k-1}, stable
/// for long records) and the zero up-crossings of x about its running mean.
///
/// An up-crossing is a step k with x_{k-1} - mean_{k-1} < 0 <= x_k - mean_k, the running mean
/// standing in for the final one that a single pass cannot know; it converges as O(1/k), so
/// after the first few cycles the crossings are those about the record's mean. The mean zero
/// up-crossing period is (k_last - k_first) dt / (count - 1) (DNV-RP-C205 sec. 3.3: the mean
/// period between successive up-crossings).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accumulator {
    count: usize,
    mean: f64,
    m2: f64,
    max: f64,
    min: f64,
    below: bool,
    first: Option<usize>,
    last: usize,
    crossings: usize,
    finite: bool,
}

impl Default for Accumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl Accumulator {
    pub fn new() -> Self {
        Accumulator {
            count: 0,
            mean: 0.0,
            m2: 0.0,
            max: f64::NEG_INFINITY,
            min: f64::INFINITY,
            below: false,
            first: None,
            last: 0,
            crossings: 0,
            finite: true,
        }
    }

    /// Add the next sample.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.finite &= x.is_finite();
        let k = self.count;
        let d = x - self.mean;
        self.mean += d / (k + 1) as f64;
        self.m2 += d * (x - self.mean);
        self.max = self.max.max(x);
        self.min = self.min.min(x);
        let below = x < self.mean;
        if k > 0 && self.below && !below {
            if self.first.is_none() {
                self.first = Some(k);
            }
            self.last = k;
            self.crossings += 1;
        }
        self.below = below;
        self.count = k + 1;
    }

    /// Number of samples pushed.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The summary of the samples pushed, spaced `dt` s (tz NaN with fewer than two crossings).
    pub fn finish(&self, field: &str, dt: f64) -> Result<Summary> {
        if self.count == 0 {
            return Err(FostError::input(field, "is empty"));
        }
        if !self.finite {
            return Err(FostError::input(field, "contains a non-finite value"));
        }
        let tz = match self.first {
            Some(f) if self.crossings >= 2 => (self.last - f) as f64 * dt / (self.crossings - 1) as f64,
            _ => f64::NAN,
        };
        Ok(Summary { max: self.max, min: self.min, mean: self.mean, std: (self.m2 / self.count as f64).sqrt(), tz })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::input_field;

    /// Exact for a short record worked by hand: x = [0, 2, -2, 2, -2, 2].
    #[test]
    fn hand_worked_record() {
        let mut a = Accumulator::new();
        for x in [0.0, 2.0, -2.0, 2.0, -2.0, 2.0] {
            a.push(x);
        }
        let s = a.finish("x", 0.5).unwrap();
        let mean: f64 = 2.0 / 6.0;
        let var = [0.0f64, 2.0, -2.0, 2.0, -2.0, 2.0].iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 6.0;
        assert!((s.mean - mean).abs() < 1e-15 && (s.std - var.sqrt()).abs() < 1e-15);
        assert_eq!((s.max, s.min), (2.0, -2.0));
        // Running means 0, 1, 0, 0.5, 0, 1/3: below at k = 2, 4, up-crossings at k = 3 and 5.
        assert_eq!(s.tz, (5 - 3) as f64 * 0.5);
        assert_eq!(input_field(Accumulator::new().finish("x", 1.0)), "x");
        let mut b = Accumulator::new();
        b.push(f64::NAN);
        assert_eq!(input_field(b.finish("x", 1.0)), "x");
    }
}
