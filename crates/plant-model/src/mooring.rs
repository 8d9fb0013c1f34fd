//! Quasi-static elastic catenary mooring (FOWFSim-Dyn equations) and the horizontal restoring
//! force of eq (8) of the paper.
//!
//! For one line with unstretched length `L`, wet weight `w` per metre, axial stiffness `EA`,
//! seabed friction `C_B` and vertical fairlead-anchor span `h`, the horizontal and vertical
//! fairlead tensions `(H, V)` at horizontal fairlead-anchor distance `X` follow one of three
//! regimes:
//!
//! 1. slack, `X <= L - h`: `H = 0`, `V = w h`;
//! 2. touch-down with friction, `L - h < X <= X_T`, with `L_B = L - V/w`, `eps = H/EA` and
//!    `m = min(L_B, H (1 + H/(2 EA)) / (w C_B))`:
//!    `X = L_B + [(1+eps)^3 - ((1+eps)^2 - 2 w C_B m / EA)^(3/2)] / (3 C_B w / EA) - m
//!         + (H/w)(V/EA + asinh(V/H))`,
//!    `h = (1/w)[V^2/(2 EA) - H (1 - sqrt(1 + (V/H)^2))]`;
//! 3. fully suspended, `X > X_T`:
//!    `X = (H/w)[w L/EA + asinh(V/H) - asinh((V - w L)/H)]`,
//!    `h = (L/EA)(V - w L/2) + (H/w)[sqrt(1 + (V/H)^2) - sqrt(1 + ((V - w L)/H)^2)]`.
//!
//! The lift-off point is `alpha = h/L - w L/(2 EA)`, `H_T = (1 - alpha^2) w L/(2 alpha)`,
//! `X_T = (H_T/w)(w L/EA + asinh(w L/H_T))`.
//!
//! For each `H` the `h`-equation is monotone in `V` and `X(H)` is monotone in `H`, so the solver
//! nests two safeguarded Newton iterations (bracketed, bisection fallback); this never fails
//! where the 2x2 Newton of the reference code can. For speed, [`MooringSystem`] tabulates
//! `H(X)` at 0.25 m and interpolates with a monotone cubic Hermite spline.
//!
//! The platform force sums `-H_k r_FA,k / |r_FA,k|` over the three lines (fairlead k at
//! `r + R_F (cos psi_k, sin psi_k)`, anchor k at `r_neutral + R_A (cos psi_k, sin psi_k)`).
//! Only the horizontal plane is modelled, as in FOWFSim-Dyn.
//!
//! # References
//! FOWFSim-Dyn MainScript (lookup-table generation); Jonkman (2007) NREL/TP-500-41958;
//! Robertson et al. (2014), OC4 semi-submersible definition, NREL/TP-5000-60601.

use crate::ModelError;
use serde::{Deserialize, Serialize};

/// Mooring-line and layout parameters (OC4 semi-submersible, paper's 920 m lines).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MooringParams {
    /// Unstretched line length \[m] (paper: 920; OC4: 835.5).
    pub line_length: f64,
    /// Wet weight per unit length [N/m] (9.81 * 108.63).
    pub weight_per_length: f64,
    /// Axial stiffness EA \[N].
    pub axial_stiffness: f64,
    /// Seabed friction coefficient [-].
    pub seabed_friction: f64,
    /// Vertical fairlead-to-anchor span \[m] (200 m depth - 14 m fairlead depth).
    pub vertical_span: f64,
    /// Fairlead radius from the platform centre \[m].
    pub fairlead_radius: f64,
    /// Anchor radius from the neutral platform centre \[m].
    pub anchor_radius: f64,
    /// Line headings \[rad] (60, 180, 300 deg; x downwind).
    pub headings: Vec<f64>,
}

impl Default for MooringParams {
    fn default() -> Self {
        Self::of(
            crate::TurbineType::nrel_5mw_oc4(),
            crate::reference::LINE_LENGTH,
        )
    }
}

impl MooringParams {
    /// The mooring system of a turbine type, with lines of `line_length` (a farm's choice; the
    /// type's own is `t.mooring.line_length`).
    pub fn of(t: &crate::TurbineType, line_length: f64) -> Self {
        let m = &t.mooring;
        Self {
            line_length,
            weight_per_length: m.weight_per_length,
            axial_stiffness: m.axial_stiffness,
            seabed_friction: m.seabed_friction,
            vertical_span: t.mooring_vertical_span(),
            fairlead_radius: m.fairlead_radius,
            anchor_radius: m.anchor_radius,
            headings: m.headings.clone(),
        }
    }
}

impl MooringParams {
    /// Range of the line length for this geometry: longer than the vertical span (the line
    /// must reach the seabed), at most three fairlead-anchor chords.
    pub fn line_length_bounds(&self) -> crate::Bounds {
        let span = self.anchor_radius - self.fairlead_radius;
        let chord = (span * span + self.vertical_span * self.vertical_span).sqrt();
        crate::Bounds::new(
            "mooring.line_length",
            self.vertical_span + 1.0,
            3.0 * chord,
            "m",
        )
    }

    /// Checks physical ranges; the message names the parameter, its value and the limit.
    ///
    /// # Errors
    /// [`ModelError::Parameter`] for the first parameter out of range.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.line_length_bounds().check(self.line_length)?;
        crate::check_range(
            "mooring.weight_per_length",
            self.weight_per_length,
            1.0,
            1e5,
            "N/m",
        )?;
        crate::check_range(
            "mooring.axial_stiffness",
            self.axial_stiffness,
            1e5,
            1e12,
            "N",
        )?;
        crate::check_range(
            "mooring.seabed_friction",
            self.seabed_friction,
            0.0,
            10.0,
            "-",
        )?;
        crate::check_range(
            "mooring.vertical_span",
            self.vertical_span,
            1.0,
            5000.0,
            "m",
        )?;
        crate::check_range(
            "mooring.fairlead_radius",
            self.fairlead_radius,
            0.0,
            500.0,
            "m",
        )?;
        crate::check_range(
            "mooring.anchor_radius",
            self.anchor_radius,
            self.fairlead_radius + 1.0,
            1e4,
            "m",
        )?;
        if self.headings.is_empty() || self.headings.len() > 16 {
            return Err(ModelError::Parameter(format!(
                "mooring.headings: {} lines outside [1, 16]",
                self.headings.len()
            )));
        }
        Ok(())
    }
}

/// One quasi-static elastic catenary line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CatenaryLine {
    /// Unstretched length L \[m].
    pub length: f64,
    /// Wet weight w [N/m].
    pub w: f64,
    /// EA \[N].
    pub ea: f64,
    /// Seabed friction C_B.
    pub cb: f64,
    /// Vertical span h \[m].
    pub h: f64,
}

impl CatenaryLine {
    /// The line of the given parameters.
    pub fn new(p: &MooringParams) -> Self {
        Self {
            length: p.line_length,
            w: p.weight_per_length,
            ea: p.axial_stiffness,
            cb: p.seabed_friction,
            h: p.vertical_span,
        }
    }

    /// `(H_T, V_T, X_T)` at which the anchor end just lifts off.
    pub fn lift_off(&self) -> (f64, f64, f64) {
        let (l, w, ea) = (self.length, self.w, self.ea);
        let alpha = self.h / l - w * l / (2.0 * ea);
        let ht = (1.0 - alpha * alpha) * w * l / (2.0 * alpha);
        let xt = (ht / w) * (w * l / ea + (w * l / ht).asinh());
        (ht, w * l, xt)
    }

    /// Vertical span of regime 2 for given (H, V), and d/dV.
    fn span_touchdown(&self, hh: f64, v: f64) -> (f64, f64) {
        let r = v / hh;
        let s = (1.0 + r * r).sqrt();
        let z = (v * v / (2.0 * self.ea) - hh * (1.0 - s)) / self.w;
        let dz = (v / self.ea + r / s) / self.w;
        (z, dz)
    }

    fn x_touchdown(&self, hh: f64, v: f64) -> f64 {
        let (w, ea, cb) = (self.w, self.ea, self.cb);
        let lb = self.length - v / w;
        let eps = hh / ea;
        let e = 1.0 + eps;
        let friction = if cb > 0.0 {
            let m = lb.min(hh * (1.0 + hh / (2.0 * ea)) / (w * cb));
            let inner = (e * e - 2.0 * w * cb * m / ea).max(0.0);
            (e * e * e - inner.powf(1.5)) / (3.0 * cb * w / ea) - m
        } else {
            // Frictionless seabed: the grounded part stretches uniformly under H.
            lb * eps
        };
        lb + friction + (hh / w) * (v / ea + (v / hh).asinh())
    }

    fn span_suspended(&self, hh: f64, v: f64) -> (f64, f64) {
        let (l, w, ea) = (self.length, self.w, self.ea);
        let r1 = v / hh;
        let r2 = (v - w * l) / hh;
        let s1 = (1.0 + r1 * r1).sqrt();
        let s2 = (1.0 + r2 * r2).sqrt();
        let z = (l / ea) * (v - w * l / 2.0) + (hh / w) * (s1 - s2);
        let dz = l / ea + (r1 / s1 - r2 / s2) / w;
        (z, dz)
    }

    fn x_suspended(&self, hh: f64, v: f64) -> f64 {
        let (l, w, ea) = (self.length, self.w, self.ea);
        (hh / w) * (w * l / ea + (v / hh).asinh() - ((v - w * l) / hh).asinh())
    }

    /// V solving the span equation for a given H (monotone in V), by bracketed Newton.
    fn vertical_for(&self, hh: f64, suspended: bool, guess: f64) -> f64 {
        let f = |v: f64| {
            if suspended {
                self.span_suspended(hh, v)
            } else {
                self.span_touchdown(hh, v)
            }
        };
        let (mut lo, mut hi) = if suspended {
            (self.w * self.length * 0.0 - 1e3 * self.w * self.length, 0.0)
        } else {
            (0.0, self.w * self.length)
        };
        if suspended {
            // Upper bracket: grow until the span exceeds h.
            hi = self.w * self.length;
            while f(hi).0 < self.h {
                hi = 2.0 * hi + hh;
            }
            lo = lo.min(-hi);
        }
        solve_bracketed(
            |v| {
                let (z, dz) = f(v);
                (z - self.h, dz)
            },
            lo,
            hi,
            guess,
        )
    }

    /// Horizontal distance X for a given H, with its V.
    fn x_of_h(&self, hh: f64, suspended: bool, vguess: f64) -> (f64, f64) {
        let v = self.vertical_for(hh, suspended, vguess);
        let x = if suspended {
            self.x_suspended(hh, v)
        } else {
            self.x_touchdown(hh, v)
        };
        (x, v)
    }

    /// Fairlead tensions `(H, V)` \[N] at horizontal fairlead-anchor distance `x` \[m].
    pub fn tensions(&self, x: f64) -> (f64, f64) {
        if !x.is_finite() || x <= self.length - self.h {
            return (0.0, self.w * self.h);
        }
        let (ht, vt, xt) = self.lift_off();
        let suspended = x > xt;
        let (mut lo, mut hi) = if suspended { (ht, 2.0 * ht) } else { (0.0, ht) };
        if suspended {
            while self.x_of_h(hi, true, vt).0 < x {
                lo = hi;
                hi *= 2.0;
            }
        }
        // Outer: X(H) is monotone increasing; bracketed secant/bisection on H.
        let mut v = if suspended { vt } else { self.w * self.h };
        let mut flo = if suspended {
            self.x_of_h(lo, true, v).0 - x
        } else {
            (self.length - self.h) - x
        };
        let mut fhi = self.x_of_h(hi, suspended, v).0 - x;
        let mut hh = 0.5 * (lo + hi);
        for _ in 0..200 {
            // Illinois-style regula falsi keeps superlinear speed with a guaranteed bracket.
            let cand = hi - fhi * (hi - lo) / (fhi - flo);
            hh = if cand.is_finite() && cand > lo && cand < hi {
                cand
            } else {
                0.5 * (lo + hi)
            };
            let (xv, vv) = self.x_of_h(hh, suspended, v);
            v = vv;
            let fm = xv - x;
            if fm.abs() < 1e-10 * x.max(1.0) || (hi - lo) < 1e-12 * hi.max(1.0) {
                break;
            }
            if (fm < 0.0) == (flo < 0.0) {
                lo = hh;
                flo = fm;
                fhi *= 0.5;
            } else {
                hi = hh;
                fhi = fm;
                flo *= 0.5;
            }
        }
        (hh, v)
    }
}

/// Safeguarded Newton for an increasing function on [lo, hi] with f(lo) <= 0 <= f(hi).
fn solve_bracketed(f: impl Fn(f64) -> (f64, f64), mut lo: f64, mut hi: f64, guess: f64) -> f64 {
    let mut x = if guess > lo && guess < hi {
        guess
    } else {
        0.5 * (lo + hi)
    };
    for _ in 0..200 {
        let (fx, dfx) = f(x);
        if fx.abs() < 1e-11 * (1.0 + x.abs()) {
            return x;
        }
        if fx < 0.0 {
            lo = x
        } else {
            hi = x
        }
        let newton = x - fx / dfx;
        x = if newton.is_finite() && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if hi - lo < 1e-13 * (1.0 + hi.abs()) {
            return x;
        }
    }
    x
}

/// The horizontal tension H(X) of one line, tabulated and interpolated (monotone cubic
/// Hermite, Fritsch-Carlson slopes).
#[derive(Debug, Clone)]
pub struct TensionTable {
    x0: f64,
    dx: f64,
    h: Vec<f64>,
    slope: Vec<f64>,
    /// Beyond the table: linear extrapolation with the last slope (taut elastic line).
    x_end: f64,
}

impl TensionTable {
    /// Table spacing \[m].
    pub const SPACING: f64 = 0.25;

    /// Tabulates `line` from its slack limit to `1.5 sqrt(L^2 - h^2)`.
    pub fn new(line: &CatenaryLine) -> Self {
        let x0 = line.length - line.h;
        let x_end = (1.5 * (line.length * line.length - line.h * line.h).sqrt()).max(x0 + 10.0);
        let dx = Self::SPACING;
        let n = ((x_end - x0) / dx).ceil() as usize + 1;
        let h: Vec<f64> = (0..n)
            .map(|i| line.tensions(x0 + i as f64 * dx).0)
            .collect();
        let slope = monotone_slopes(&h, dx);
        Self {
            x0,
            dx,
            h,
            slope,
            x_end: x0 + (n - 1) as f64 * dx,
        }
    }

    /// H \[N] at horizontal distance `x` \[m].
    #[inline]
    pub fn horizontal_tension(&self, x: f64) -> f64 {
        if x <= self.x0 {
            return 0.0;
        }
        if x >= self.x_end {
            let n = self.h.len() - 1;
            return self.h[n] + self.slope[n] * (x - self.x_end);
        }
        let s = (x - self.x0) / self.dx;
        let i = (s as usize).min(self.h.len() - 2);
        let t = s - i as f64;
        let (h0, h1) = (self.h[i], self.h[i + 1]);
        let (m0, m1) = (self.slope[i] * self.dx, self.slope[i + 1] * self.dx);
        let t2 = t * t;
        let t3 = t2 * t;
        (2.0 * t3 - 3.0 * t2 + 1.0) * h0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * h1
            + (t3 - t2) * m1
    }
}

fn monotone_slopes(y: &[f64], dx: f64) -> Vec<f64> {
    let n = y.len();
    let d: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / dx).collect();
    let mut m = vec![0.0; n];
    m[0] = d[0];
    m[n - 1] = d[n - 2];
    for i in 1..n - 1 {
        m[i] = if d[i - 1] * d[i] <= 0.0 {
            0.0
        } else {
            0.5 * (d[i - 1] + d[i])
        };
    }
    for i in 0..n - 1 {
        if d[i] == 0.0 {
            m[i] = 0.0;
            m[i + 1] = 0.0;
            continue;
        }
        let a = m[i] / d[i];
        let b = m[i + 1] / d[i];
        let s = a * a + b * b;
        if s > 9.0 {
            let tau = 3.0 / s.sqrt();
            m[i] = tau * a * d[i];
            m[i + 1] = tau * b * d[i];
        }
    }
    m
}

/// The mooring system of one platform: lines at the given headings sharing one tension table.
#[derive(Debug, Clone)]
pub struct MooringSystem {
    table: std::sync::Arc<TensionTable>,
    fairleads: Vec<[f64; 2]>,
    anchors: Vec<[f64; 2]>,
}

impl MooringSystem {
    /// Builds the system (and its tension table) for the given parameters.
    ///
    /// # Errors
    /// Out-of-range parameters.
    pub fn new(p: &MooringParams) -> Result<Self, ModelError> {
        p.validate()?;
        let table = std::sync::Arc::new(TensionTable::new(&CatenaryLine::new(p)));
        Ok(Self::with_table(p, table))
    }

    /// Builds the system around an existing table (shared by identical platforms).
    pub fn with_table(p: &MooringParams, table: std::sync::Arc<TensionTable>) -> Self {
        let fairleads = p
            .headings
            .iter()
            .map(|a| [p.fairlead_radius * a.cos(), p.fairlead_radius * a.sin()])
            .collect();
        let anchors = p
            .headings
            .iter()
            .map(|a| [p.anchor_radius * a.cos(), p.anchor_radius * a.sin()])
            .collect();
        Self {
            table,
            fairleads,
            anchors,
        }
    }

    /// The shared tension table.
    pub fn table(&self) -> &std::sync::Arc<TensionTable> {
        &self.table
    }

    /// Horizontal mooring force \[N] for a platform displaced by `(dx, dy)` from its neutral
    /// position, eq (8).
    #[inline]
    pub fn force(&self, dx: f64, dy: f64) -> [f64; 2] {
        let mut f = [0.0, 0.0];
        for (fl, an) in self.fairleads.iter().zip(&self.anchors) {
            let rx = dx + fl[0] - an[0];
            let ry = dy + fl[1] - an[1];
            let x = (rx * rx + ry * ry).sqrt();
            let hh = self.table.horizontal_tension(x);
            f[0] -= hh * rx / x;
            f[1] -= hh * ry / x;
        }
        f
    }

    /// Static equilibrium offset under a constant horizontal load `load` \[N] (Newton on the
    /// 2-D force balance, finite-difference Jacobian).
    pub fn equilibrium(&self, load: [f64; 2]) -> [f64; 2] {
        let mut p = [0.0, 0.0];
        for _ in 0..100 {
            let f = self.force(p[0], p[1]);
            let r = [f[0] + load[0], f[1] + load[1]];
            if r[0].abs().max(r[1].abs()) < 1e-6 {
                break;
            }
            let e = 1e-4;
            let fx = self.force(p[0] + e, p[1]);
            let fy = self.force(p[0], p[1] + e);
            let j = [
                [(fx[0] - f[0]) / e, (fy[0] - f[0]) / e],
                [(fx[1] - f[1]) / e, (fy[1] - f[1]) / e],
            ];
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det.abs() < 1e-300 {
                break;
            }
            let mut step = [
                (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                (-j[1][0] * r[0] + j[0][0] * r[1]) / det,
            ];
            let n = step[0].hypot(step[1]);
            if n > 20.0 {
                step = [step[0] * 20.0 / n, step[1] * 20.0 / n];
            }
            p = [p[0] - step[0], p[1] - step[1]];
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(l: f64) -> CatenaryLine {
        CatenaryLine::new(&MooringParams {
            line_length: l,
            ..Default::default()
        })
    }

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn v1_v2_single_line_tensions() {
        let (h, v) = line(920.0).tensions(796.73);
        assert!(
            rel(h, 46_237.7) < 1e-4 && rel(v, 239_998.8) < 1e-4,
            "{h} {v}"
        );
        let (h, v) = line(835.5).tensions(796.73);
        assert!(
            rel(h, 902_771.0) < 1e-4 && rel(v, 629_754.0) < 1e-4,
            "{h} {v}"
        );
    }

    #[test]
    fn v3_lift_off_point() {
        let (ht, _, xt) = line(920.0).lift_off();
        assert!(rel(xt, 897.735) < 1e-6, "{xt}");
        assert!(rel(ht, 2_333_702.5) < 1e-6, "{ht}");
    }

    #[test]
    fn tensions_are_continuous_across_lift_off() {
        let l = line(920.0);
        let (_, _, xt) = l.lift_off();
        let (a, _) = l.tensions(xt - 1e-6);
        let (b, _) = l.tensions(xt + 1e-6);
        assert!(rel(a, b) < 1e-5, "{a} {b}");
    }

    fn sys(l: f64) -> MooringSystem {
        MooringSystem::new(&MooringParams {
            line_length: l,
            ..Default::default()
        })
        .unwrap()
    }

    #[test]
    fn v4_v5_v6_platform_forces() {
        let s = sys(920.0);
        for (y, fy) in [
            (50.0, -157.91e3),
            (100.0, -970.14e3),
            (150.0, -20_446.15e3),
            (10.0, -24.02e3),
        ] {
            let f = s.force(0.0, y);
            assert!(rel(f[1], fy) < 1e-3, "sway {y}: {} vs {fy}", f[1]);
        }
        for (x, fx) in [
            (50.0, -207.60e3),
            (100.0, -2_180.98e3),
            (10.0, -25.35e3),
            (150.0, -36_052.49e3),
        ] {
            let f = s.force(x, 0.0);
            assert!(rel(f[0], fx) < 1e-3, "surge {x}: {} vs {fx}", f[0]);
            assert!(f[1].abs() < 1e-6 * fx.abs());
        }
        let s = sys(835.5);
        for (y, fy) in [(10.0, -751.98e3), (50.0, -19_527.62e3)] {
            let f = s.force(0.0, y);
            assert!(rel(f[1], fy) < 1e-3, "sway {y}: {} vs {fy}", f[1]);
        }
    }

    #[test]
    fn v7_surge_equilibrium() {
        let s = sys(920.0);
        let p = s.equilibrium([1.0e6, 0.0]);
        assert!((p[0] - 86.71).abs() < 0.05, "{p:?}");
        let p = s.equilibrium([1.2574e6, 0.0]);
        assert!((p[0] - 90.92).abs() < 0.05, "{p:?}");
        assert!(p[1].abs() < 1e-6);
    }

    #[test]
    fn v8_force_at_the_paper_initial_offset() {
        let f = sys(920.0).force(84.0, 0.0);
        assert!(rel(f[0], -870.08e3) < 5e-3, "{f:?}");
    }

    #[test]
    fn table_matches_the_direct_solve() {
        let l = line(920.0);
        let t = TensionTable::new(&l);
        for x in [734.5, 760.3, 796.73, 850.1, 897.0, 898.5, 950.0, 1100.0] {
            let direct = l.tensions(x).0;
            let tab = t.horizontal_tension(x);
            assert!(
                (tab - direct).abs() <= 1e-4 * direct.max(1e3),
                "x {x}: {tab} vs {direct}"
            );
        }
    }

    #[test]
    fn invalid_parameters_name_the_limit() {
        let e = MooringSystem::new(&MooringParams {
            line_length: -5.0,
            ..Default::default()
        })
        .unwrap_err();
        let m = e.to_string();
        assert!(m.contains("mooring.line_length") && m.contains("-5"), "{m}");
    }

    proptest::proptest! {
        #[test]
        fn restoring_force_opposes_the_offset(dx in -120.0f64..120.0, dy in -150.0f64..150.0) {
            let s = sys(920.0);
            let f = s.force(dx, dy);
            proptest::prop_assert!(f[0] * dx + f[1] * dy <= 1e-6);
        }

        #[test]
        fn tension_is_monotone_in_distance(x in 700.0f64..1300.0) {
            let l = line(920.0);
            proptest::prop_assert!(l.tensions(x + 0.5).0 >= l.tensions(x).0);
        }
    }
}
