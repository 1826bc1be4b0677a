//! Attenuation math: F_att, the Ogre3D table, coefficients for a range, and the rated range.
//!
//! F_att(d) = 1 / (Kc + Kl·d + Kq·d²) is how a point light or spotlight fades with distance
//! d. The Ogre3D table lists well-tried triplets for twelve ranges; [`coefficients_for_range`]
//! extends it to any range (exact at the rows, smooth and monotone between them), and
//! [`rated_range`] answers the inverse question: how far do given coefficients reach before
//! F_att falls to a threshold? Everything here is f64 and pure; the shader's `attenuation`
//! mirrors [`f_att`] including its guard.

/// The smallest denominator F_att divides by (so F_att <= 1e6). Validation forbids all-zero
/// terms; this guard also covers tiny ones. Keep in sync with `ATT_MIN_DENOMINATOR` in
/// `shaders/lighting.wgsl` (which receives this value).
pub const ATT_MIN_DENOMINATOR: f64 = 1.0e-6;

/// The threshold at which the Ogre3D table rates its ranges: with Kl = 4.5/d and Kq = 75/d²
/// the denominator at d is 1 + 4.5 + 75 = 80.5, so F_att ≈ 1/80 (about 1.2 %).
pub const DEFAULT_THRESHOLD: f64 = 1.0 / 80.5;

/// One row of the Ogre3D table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OgreRow {
    /// The rated range in world units.
    pub distance: f64,
    /// Kc.
    pub constant: f64,
    /// Kl.
    pub linear: f64,
    /// Kq.
    pub quadratic: f64,
}

const fn row(distance: f64, linear: f64, quadratic: f64) -> OgreRow {
    OgreRow {
        distance,
        constant: 1.0,
        linear,
        quadratic,
    }
}

/// The Ogre3D attenuation table, by distance: the triplets Ogre3D's wiki lists for lights
/// of a given range ("Point Light Attenuation"), exact as published.
pub const OGRE_TABLE: [OgreRow; 12] = [
    row(7.0, 0.7, 1.8),
    row(13.0, 0.35, 0.44),
    row(20.0, 0.22, 0.20),
    row(32.0, 0.14, 0.07),
    row(50.0, 0.09, 0.032),
    row(65.0, 0.07, 0.017),
    row(100.0, 0.045, 0.0075),
    row(160.0, 0.027, 0.0028),
    row(200.0, 0.022, 0.0019),
    row(325.0, 0.014, 0.0007),
    row(600.0, 0.007, 0.0002),
    row(3250.0, 0.0014, 0.000_007),
];

/// F_att = 1 / max(Kc + Kl·d + Kq·d², [`ATT_MIN_DENOMINATOR`]).
#[must_use]
pub fn f_att(constant: f64, linear: f64, quadratic: f64, distance: f64) -> f64 {
    let denominator = constant + linear * distance + quadratic * (distance * distance);
    1.0 / denominator.max(ATT_MIN_DENOMINATOR)
}

/// The distance at which F_att falls to `threshold` (0 < threshold): the positive root of
/// Kq·d² + Kl·d + Kc = 1/threshold.
///
/// Written as d = 2c / (Kl + sqrt(Kl² + 4·Kq·c)) with c = 1/threshold − Kc, which never
/// subtracts nearly equal numbers (the textbook (−Kl + sqrt(…)) / 2Kq loses every digit when
/// Kq is tiny). Returns 0 when F_att is already below the threshold at d = 0, and infinity
/// when it never falls (Kl = Kq = 0 with Kc < 1/threshold).
#[must_use]
pub fn rated_range(constant: f64, linear: f64, quadratic: f64, threshold: f64) -> f64 {
    let c = 1.0 / threshold - constant.max(ATT_MIN_DENOMINATOR);
    if c <= 0.0 {
        return 0.0;
    }
    // Scale Kl out of the square root so that huge terms do not overflow.
    let scale = linear.max((quadratic * c).sqrt());
    if scale <= 0.0 {
        return f64::INFINITY;
    }
    let kl = linear / scale;
    let root = (kl * kl + 4.0 * (quadratic / scale) * (c / scale)).sqrt();
    2.0 * (c / scale) / (kl + root)
}

/// Coefficients (Kc = 1, Kl, Kq) for a light that should reach `range` world units.
///
/// At the table's distances they are the table's values exactly. Between rows, log Kl and
/// log Kq are interpolated against log d with a monotone cubic (Fritsch–Carlson), so the
/// curve is smooth (C¹) and never overshoots: a longer range always gives smaller terms.
/// Beyond the table the 4.5/d and 75/d² law takes over, scaled to meet the end rows (so the
/// curve stays continuous: the scale factors are 4.9 and 88.2 below 7, 4.55 and 73.9 above
/// 3250); the interpolant's end slopes are the law's −1 and −2, which keeps it C¹ there too.
/// A non-positive or non-finite range gives the 7-unit row.
#[must_use]
pub fn coefficients_for_range(range: f64) -> (f64, f64, f64) {
    let first = OGRE_TABLE[0];
    let last = OGRE_TABLE[OGRE_TABLE.len() - 1];
    if !(range.is_finite() && range > 0.0) {
        return (1.0, first.linear, first.quadratic);
    }
    if range <= first.distance {
        let s = first.distance / range;
        return (1.0, first.linear * s, first.quadratic * s * s);
    }
    if range >= last.distance {
        let s = last.distance / range;
        return (1.0, last.linear * s, last.quadratic * s * s);
    }
    let x = range.ln();
    let linear = monotone_cubic(x, |r| r.linear.ln(), -1.0).exp();
    let quadratic = monotone_cubic(x, |r| r.quadratic.ln(), -2.0).exp();
    (1.0, linear, quadratic)
}

/// The monotone piecewise-cubic Hermite interpolant of (ln d, value(row)) at `x`, with both
/// end slopes `end_slope`.
fn monotone_cubic(x: f64, value: impl Fn(&OgreRow) -> f64, end_slope: f64) -> f64 {
    let xs: Vec<f64> = OGRE_TABLE.iter().map(|r| r.distance.ln()).collect();
    let ys: Vec<f64> = OGRE_TABLE.iter().map(value).collect();
    let n = xs.len();
    let secants: Vec<f64> = (0..n - 1)
        .map(|i| (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]))
        .collect();
    // Fritsch–Carlson slopes: the harmonic mean of neighbouring secants (0 at a turn).
    let mut slopes = vec![end_slope; n];
    for i in 1..n - 1 {
        let (a, b) = (secants[i - 1], secants[i]);
        slopes[i] = if a * b <= 0.0 {
            0.0
        } else {
            let (h0, h1) = (xs[i] - xs[i - 1], xs[i + 1] - xs[i]);
            let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
            (w1 + w2) / (w1 / a + w2 / b)
        };
    }
    let i = xs.partition_point(|&xi| xi <= x).clamp(1, n - 1) - 1;
    let h = xs[i + 1] - xs[i];
    let t = (x - xs[i]) / h;
    let (t2, t3) = (t * t, t * t * t);
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    h00 * ys[i] + h10 * h * slopes[i] + h01 * ys[i + 1] + h11 * h * slopes[i + 1]
}

/// Coefficients (Kc = 1, Kl, Kq) whose rated range at [`DEFAULT_THRESHOLD`] is `range`: the
/// curve of [`coefficients_for_range`], moved along itself so that "range" means one thing
/// everywhere (the editor's slider sets what its rated-range line reads). The table's rows
/// are named by Ogre3D's distance, which their terms reach only roughly (the 50 row reaches
/// 48.5 units), so a row is on this curve at its rated range, not at its name.
#[must_use]
pub fn coefficients_reaching(range: f64) -> (f64, f64, f64) {
    if !(range.is_finite() && range > 0.0) {
        return coefficients_for_range(range);
    }
    let reach = |r: f64| {
        let (c, l, q) = coefficients_for_range(r);
        rated_range(c, l, q, DEFAULT_THRESHOLD)
    };
    // `reach` grows with r and stays within a few percent of it: bisect ln r.
    let (mut lo, mut hi) = ((range / 4.0).ln(), (range * 4.0).ln());
    for _ in 0..200 {
        let mid = f64::midpoint(lo, hi);
        if reach(mid.exp()) < range {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    coefficients_for_range(f64::midpoint(lo, hi).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSV: &str = include_str!("../tests/data/ogre_attenuation.csv");

    #[test]
    fn table_matches_the_reference_csv() {
        let rows: Vec<Vec<f64>> = CSV
            .lines()
            .skip(1)
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                l.split(',')
                    .map(|x| x.trim().parse().expect("number"))
                    .collect()
            })
            .collect();
        assert_eq!(rows.len(), OGRE_TABLE.len());
        for (r, t) in rows.iter().zip(&OGRE_TABLE) {
            assert_eq!(r, &[t.distance, t.constant, t.linear, t.quadratic]);
        }
    }

    #[test]
    fn exact_at_the_table_rows() {
        for r in &OGRE_TABLE {
            let (c, l, q) = coefficients_for_range(r.distance);
            assert_eq!(c, 1.0);
            assert!((l / r.linear - 1.0).abs() < 1e-12, "{} {l}", r.distance);
            assert!((q / r.quadratic - 1.0).abs() < 1e-12, "{} {q}", r.distance);
        }
    }

    #[test]
    fn monotone_and_continuous_in_range() {
        let mut prev = coefficients_for_range(1.0);
        let mut d = 1.0_f64;
        while d < 10_000.0 {
            let next_d = d * 1.001;
            let next = coefficients_for_range(next_d);
            assert!(next.1 < prev.1 && next.2 < prev.2, "not monotone at {d}");
            // Continuity: a 0.1 % step in range never moves a term by more than 0.5 %.
            assert!((next.1 / prev.1 - 1.0).abs() < 5e-3, "jump in Kl at {d}");
            assert!((next.2 / prev.2 - 1.0).abs() < 5e-3, "jump in Kq at {d}");
            prev = next;
            d = next_d;
        }
    }

    #[test]
    fn follows_the_rule_of_thumb_beyond_the_table() {
        let (_, l, q) = coefficients_for_range(10_000.0);
        assert!((l * 10_000.0 / 4.5 - 1.0).abs() < 0.05);
        assert!((q * 1.0e8 / 75.0 - 1.0).abs() < 0.05);
    }

    #[test]
    fn monotone_in_distance() {
        let mut prev = f64::INFINITY;
        for i in 0..1000 {
            let d = f64::from(i) * 0.37;
            let f = f_att(1.0, 0.09, 0.032, d);
            assert!(f <= prev);
            prev = f;
        }
    }

    #[test]
    fn guard_caps_tiny_terms() {
        assert_eq!(f_att(0.0, 0.0, 1e-30, 0.0), 1.0 / ATT_MIN_DENOMINATOR);
        assert_eq!(f_att(1.0, 0.0, 0.0, 5.0), 1.0);
    }

    fn assert_range_consistent(c: f64, l: f64, q: f64, threshold: f64) {
        let d = rated_range(c, l, q, threshold);
        assert!(d.is_finite() && d > 0.0, "({c}, {l}, {q}) -> {d}");
        let f = f_att(c, l, q, d);
        assert!(
            (f / threshold - 1.0).abs() < 1e-9,
            "({c}, {l}, {q}): F_att({d}) = {f}, want {threshold}"
        );
    }

    #[test]
    fn rated_range_is_consistent_with_f_att_on_stiff_cases() {
        let t = DEFAULT_THRESHOLD;
        for r in &OGRE_TABLE {
            assert_range_consistent(r.constant, r.linear, r.quadratic, t);
        }
        assert_range_consistent(1.0, 0.1, 0.0, t); // Kq = 0
        assert_range_consistent(1.0, 0.1, 1e-12, t); // Kq tiny beside Kl
        assert_range_consistent(1.0, 0.0, 0.032, t); // Kl = 0
        assert_range_consistent(1.0, 1e9, 1e9, t); // huge terms
        assert_range_consistent(1e-3, 1e-12, 1e-12, t); // everything tiny
        assert_range_consistent(1.0, 1e-300, 1e300, 1e-3);
        assert_range_consistent(1.0, 1e150, 1e-300, 1e-3);
    }

    #[test]
    fn rated_range_edge_cases() {
        assert_eq!(rated_range(100.0, 1.0, 1.0, DEFAULT_THRESHOLD), 0.0);
        assert_eq!(rated_range(1.0, 0.0, 0.0, DEFAULT_THRESHOLD), f64::INFINITY);
        // The table's rows are rated close to their distance.
        for r in &OGRE_TABLE {
            let d = rated_range(r.constant, r.linear, r.quadratic, DEFAULT_THRESHOLD);
            assert!(
                (d / r.distance - 1.0).abs() < 0.2,
                "{} rated {d}",
                r.distance
            );
        }
    }

    #[test]
    fn coefficients_reaching_a_range_are_rated_at_that_range() {
        for range in [0.5, 3.0, 7.0, 13.0, 48.46, 80.0, 1000.0, 3250.0, 5000.0] {
            let (c, l, q) = coefficients_reaching(range);
            let rated = rated_range(c, l, q, DEFAULT_THRESHOLD);
            assert!(
                (rated - range).abs() <= 1e-9 * range,
                "{range}: rated {rated}"
            );
        }
        // The 50 row's terms sit on the curve at their own rated range.
        let row = OGRE_TABLE[4];
        let rated = rated_range(row.constant, row.linear, row.quadratic, DEFAULT_THRESHOLD);
        let (_, l, q) = coefficients_reaching(rated);
        assert!((l - row.linear).abs() < 1e-9 && (q - row.quadratic).abs() < 1e-9);
    }
}
