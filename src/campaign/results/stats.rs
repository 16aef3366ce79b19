//! Order statistics of a column of run values: what the summary, its
//! tables and the plots read (percentiles by Hyndman and Fan's type 7, the
//! counts of infinite and undefined values kept apart).

use serde::Serialize;

/// Order statistics of one column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// Finite values.
    pub n: usize,
    /// Infinite values (+ or -).
    pub n_inf: usize,
    /// Of which `-inf`.
    pub n_neg_inf: usize,
    /// NaN values (undefined or failed).
    pub n_nan: usize,
    /// Mean of the finite values.
    pub mean: f64,
    /// Minimum.
    pub min: f64,
    /// 5th percentile.
    pub p05: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

/// Percentile `p` in [0, 100] of sorted finite values (Hyndman-Fan type 7).
pub fn percentile_sorted(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * p / 100.0;
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        }
    }
}

impl Stats {
    /// Statistics of `values`.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let mut finite = Vec::new();
        let (mut n_inf, mut n_neg_inf, mut n_nan) = (0, 0, 0);
        for v in values {
            if v.is_finite() {
                finite.push(v);
            } else if v.is_nan() {
                n_nan += 1;
            } else {
                n_inf += 1;
                n_neg_inf += usize::from(v < 0.0);
            }
        }
        finite.sort_by(f64::total_cmp);
        let n = finite.len();
        let mean = if n == 0 {
            f64::NAN
        } else {
            finite.iter().sum::<f64>() / n as f64
        };
        Stats {
            n,
            n_inf,
            n_neg_inf,
            n_nan,
            mean,
            min: finite.first().copied().unwrap_or(f64::NAN),
            p05: percentile_sorted(&finite, 5.0),
            p50: percentile_sorted(&finite, 50.0),
            p95: percentile_sorted(&finite, 95.0),
            max: finite.last().copied().unwrap_or(f64::NAN),
        }
    }
}
