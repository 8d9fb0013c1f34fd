//! The Gaussian velocity profile averaged over a rotor disc: the arc-overlap angle, the circles
//! wholly inside the rotor in closed form, and FOWFSim-Dyn's radial trapezoid rule over the
//! partly overlapping annulus.

/// Angle of the circle of radius `r` about the wake centre that lies inside a rotor of radius
/// `rr` whose centre is `d` away (FOWFSim-Dyn's rule, with its 1 mm tolerance).
#[inline]
pub fn overlap_angle(d: f64, r: f64, rr: f64) -> f64 {
    if d <= (r - rr).abs() + 0.001 {
        if r <= rr { std::f64::consts::TAU } else { 0.0 }
    } else if d < r + rr && r > 0.0 {
        let c = ((r * r - rr * rr + d * d) / (2.0 * r * d)).clamp(-1.0, 1.0);
        2.0 * c.acos()
    } else {
        0.0
    }
}

/// Rotor-averaged Gaussian deficit: `(1/A) int r theta(r) exp(-r^2/(2 b^2)) dr` (the wake
/// "shape factor"; multiply by the amplitude to get the averaged deficit).
///
/// When the wake centre lies inside the rotor (`d < R`), the circles of radius
/// `r <= R - d` lie wholly inside it and their part is integrated in closed form,
/// `2 pi b^2 (1 - exp(-(R - d)^2 / (2 b^2)))`; the trapezoid rule with `points` nodes covers
/// the partly overlapping annulus `[|d - R|, d + R]` only. FOWFSim-Dyn's rule takes the trapezoid
/// over all of `[max(d - R, 0), d + R]`: its end node switches from `2 pi` at `d = 0` to `0`
/// at `d > 0`, so its average jumps by about a tenth of the deficit between a centred rotor
/// and one 1e-14 m off centre (docs/deviations.md D17). The split rule is continuous in `d`
/// and exact at `d = 0`.
///
/// The Gaussian at the equally spaced radii `r_k = lo + k s` is evaluated by the exact identity
/// `g_{k+1} = g_k rho_k`, `rho_{k+1} = rho_k q` with `rho_0 = exp(-(2 lo s + s^2) a)` and
/// `q = exp(-2 s^2 a)` (`a = 1/(2 b^2)`): three `exp` instead of one per point. The recurrence
/// restarts from a direct `exp` every `GAUSS_RESTART` points so the rounding it accumulates
/// stays at a few ulp for any number of points. The products are non-increasing from `g_0`, so
/// an underflow only ever happens where the exact value is itself below the smallest double.
#[inline]
pub fn rotor_shape_factor(d: f64, rr: f64, b: f64, points: usize) -> f64 {
    let inv2b2 = 1.0 / (2.0 * b * b);
    let inside = (rr - d).max(0.0);
    let full = std::f64::consts::TAU * b * b * -(-inside * inside * inv2b2).exp_m1();
    let lo = (d - rr).abs();
    let hi = d + rr;
    let n = points.max(2);
    let step = (hi - lo) / (n - 1) as f64;
    let q = (-2.0 * step * step * inv2b2).exp();
    let mut sum = 0.0;
    let (mut g, mut rho) = (0.0, 0.0);
    for k in 0..n {
        let r = lo + step * k as f64;
        if k % GAUSS_RESTART == 0 {
            g = (-r * r * inv2b2).exp();
            rho = (-(2.0 * r * step + step * step) * inv2b2).exp();
        } else {
            g *= rho;
            rho *= q;
        }
        let w = if k == 0 || k == n - 1 { 0.5 } else { 1.0 };
        sum += w * r * overlap_angle(d, r, rr) * g;
    }
    (full + sum * step) / (std::f64::consts::PI * rr * rr)
}

/// Points between direct `exp` evaluations in [`rotor_shape_factor`]'s Gaussian recurrence (the
/// FOWFSim-Dyn rule has 10 points, so it uses three `exp` per rotor).
const GAUSS_RESTART: usize = 16;

/// Same quadrature applied to a constant (the free-stream part): equals 1 up to the quadrature
/// error of the overlapping annulus (exactly 1 for a centred rotor).
#[inline]
pub fn rotor_unit_factor(d: f64, rr: f64, points: usize) -> f64 {
    let inside = (rr - d).max(0.0);
    let full = std::f64::consts::PI * inside * inside;
    let lo = (d - rr).abs();
    let hi = d + rr;
    let n = points.max(2);
    let step = (hi - lo) / (n - 1) as f64;
    let mut sum = 0.0;
    for k in 0..n {
        let r = lo + step * k as f64;
        let w = if k == 0 || k == n - 1 { 0.5 } else { 1.0 };
        sum += w * r * overlap_angle(d, r, rr);
    }
    (full + sum * step) / (std::f64::consts::PI * rr * rr)
}
