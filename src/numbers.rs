//! Numbers as people write them, for messages and lists: no float noise, no trailing zeros.

/// `x` with six significant digits at most and no trailing zeros: a slider's 0.060000002
/// reads 0.06, Kq 9.28e-5 reads 0.0000928 (a fixed number of decimals would round it to
/// 0.0001), −1 reads -1.
#[must_use]
pub fn typed(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".to_owned();
    }
    let decimals = (5.0 - x.abs().log10().floor()).clamp(0.0, 15.0) as usize;
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    };
    if s == "-0" { "0".to_owned() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_carry_no_float_noise() {
        assert_eq!(typed(f64::from(0.1_f32 * 0.6)), "0.06");
        assert_eq!(typed(f64::from(0.060_000_002_f32)), "0.06");
        assert_eq!(typed(-1.0), "-1");
        assert_eq!(typed(-0.0), "0");
        assert_eq!(typed(1234.5678), "1234.57");
        assert_eq!(typed(9.28e-5), "0.0000928");
        assert_eq!(typed(-1e-9), "-0.000000001");
    }
}
