//! Peaks for bifurcation diagrams and peak-to-peak amplitudes.
//!
//! The source paper builds its bifurcation diagrams (Figs. 7, 12) by picking the local maxima
//! of x and of y in the steady-state window and plotting them against the parameter; this
//! module is that method, made plateau-safe.

use serde::{Deserialize, Serialize};

/// Indices of the strict local maxima of `values`.
///
/// A sample is a maximum when it is larger than its left and right neighbours. A run of equal
/// values (a plateau) counts once, at its middle index, when the values just before and just
/// after the run are both lower; a run touching either end of the slice is not a maximum (its
/// continuation is unknown). NaN breaks runs and is never a maximum.
pub fn local_maxima(values: &[f64]) -> Vec<usize> {
    let mut out = Vec::new();
    let n = values.len();
    let mut i = 1;
    while i + 1 < n {
        let v = values[i];
        if v.partial_cmp(&values[i - 1]) != Some(std::cmp::Ordering::Greater) {
            i += 1;
            continue;
        }
        // v rises from the left; find the end of its plateau
        let mut j = i;
        while j + 1 < n && values[j + 1] == v {
            j += 1;
        }
        if j + 1 < n && values[j + 1] < v {
            out.push((i + j) / 2);
        }
        i = j + 1;
    }
    out
}

/// Local maxima of x and of y in a window: the points of a peak-picked bifurcation diagram.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Peaks {
    /// Values of the maxima of x (m).
    pub x: Vec<f64>,
    /// Times of the maxima of x (s).
    pub x_times: Vec<f64>,
    /// Values of the maxima of y (m).
    pub y: Vec<f64>,
    /// Times of the maxima of y (s).
    pub y_times: Vec<f64>,
}

impl Peaks {
    /// Peaks of the series `x(t_i)`, `y(t_i)`.
    pub fn of(t: &[f64], x: &[f64], y: &[f64]) -> Self {
        let pick = |v: &[f64]| -> (Vec<f64>, Vec<f64>) {
            local_maxima(v).into_iter().map(|i| (v[i], t[i])).unzip()
        };
        let (xv, xt) = pick(x);
        let (yv, yt) = pick(y);
        Peaks {
            x: xv,
            x_times: xt,
            y: yv,
            y_times: yt,
        }
    }
}

/// Peak-to-peak amplitude max − min of a series (NaN when empty).
pub fn peak_to_peak(values: &[f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    hi - lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strict_maxima_and_plateaus() {
        assert_eq!(
            local_maxima(&[0.0, 1.0, 0.0, 2.0, 2.0, 2.0, 1.0]),
            vec![1, 4]
        );
        // a plateau that then rises is a shoulder, not a peak
        assert_eq!(local_maxima(&[0.0, 1.0, 1.0, 2.0, 0.0]), vec![3]);
        // ends are not peaks
        assert_eq!(local_maxima(&[3.0, 1.0, 2.0, 2.0]), Vec::<usize>::new());
        assert_eq!(local_maxima(&[1.0; 5]), Vec::<usize>::new());
    }

    #[test]
    fn sine_peaks_count_and_height() {
        let n = 10_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|t| 2.0 * (2.0 * std::f64::consts::PI * 3.0 * t).sin())
            .collect();
        let p = Peaks::of(&t, &x, &x);
        assert_eq!(p.x.len(), 30);
        assert!(p.x.iter().all(|v| (v - 2.0).abs() < 1e-3));
        assert!((peak_to_peak(&x) - 4.0).abs() < 1e-3);
    }
}
