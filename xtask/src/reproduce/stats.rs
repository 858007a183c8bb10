//! Statistics over results that reports need (not paper algorithms).

/// Least-squares slope of `ln y` against `ln x`: the order `p` of a power law
/// `y ≈ C xᵖ` (a convergence order when `x` is a step size). Points with a
/// non-positive or non-finite coordinate are skipped; `None` if fewer than two
/// remain or all `x` are equal.
pub fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let count = logs.len() as f64;
    let mean_x = logs.iter().map(|point| point.0).sum::<f64>() / count;
    let mean_y = logs.iter().map(|point| point.1).sum::<f64>() / count;
    let sxx: f64 = logs.iter().map(|point| (point.0 - mean_x).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|point| (point.0 - mean_x) * (point.1 - mean_y)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law_is_its_exponent() {
        for exponent in [-1.0, 0.5, 1.0, 2.0] {
            let points: Vec<(f64, f64)> =
                [0.3, 0.1, 0.01, 1e-4].iter().map(|&x: &f64| (x, 3.0 * x.powf(exponent))).collect();
            let slope = loglog_slope(&points).expect("four distinct points");
            assert!((slope - exponent).abs() < 1e-12, "{slope} vs {exponent}");
        }
    }

    #[test]
    fn unusable_points_are_skipped_and_too_few_give_none() {
        assert_eq!(loglog_slope(&[(0.1, 0.2), (0.0, 1.0), (0.2, -1.0)]), None);
        assert_eq!(loglog_slope(&[(0.1, 0.2), (0.1, 0.3)]), None);
        let slope = loglog_slope(&[(0.1, 0.1), (f64::NAN, 1.0), (1.0, 1.0)]);
        assert!(slope.is_some_and(|slope| (slope - 1.0).abs() < 1e-12));
    }
}
