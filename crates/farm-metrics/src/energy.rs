//! Energy from a sampled power series: the one integration rule of every summary and study.
//!
//! The trapezoid rule over the recorded samples: between two samples at `t0 < t1` with powers
//! `p0`, `p1` the energy is `0.5 (p0 + p1) (t1 - t0)`. A window `a < t <= b` holds the segments
//! that end in it, so that consecutive windows add up to the whole run without overlap.

/// Energy of one segment between two samples \[J]: `0.5 (p0 + p1) dt`.
pub fn segment(p0: f64, p1: f64, dt: f64) -> f64 {
    0.5 * (p0 + p1) * dt
}

/// Energy of the power series `p` \[W] at times `t` \[s] over the segments that end in
/// `a < t <= b` \[J] (`f64::NEG_INFINITY`, `f64::INFINITY` for the whole series).
pub fn between(t: &[f64], p: &[f64], a: f64, b: f64) -> f64 {
    t.windows(2)
        .zip(p.windows(2))
        .filter(|(t, _)| t[1] > a && t[1] <= b)
        .map(|(t, p)| segment(p[0], p[1], t[1] - t[0]))
        .sum()
}

/// Energy of the whole series \[J].
pub fn total(t: &[f64], p: &[f64]) -> f64 {
    between(t, p, f64::NEG_INFINITY, f64::INFINITY)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_is_integrated_exactly_and_windows_add_up() {
        let t: Vec<f64> = (0..=10).map(f64::from).collect();
        let p: Vec<f64> = t.iter().map(|t| 2.0 * t).collect();
        assert_eq!(total(&t, &p), 100.0);
        assert_eq!(
            between(&t, &p, 0.0, 5.0) + between(&t, &p, 5.0, 10.0),
            100.0
        );
        assert_eq!(between(&t, &p, 0.0, 5.0), 25.0);
        assert_eq!(between(&t, &p, 20.0, 30.0), 0.0);
        assert_eq!(total(&t[..1], &p[..1]), 0.0);
    }
}
