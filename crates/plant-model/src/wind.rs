//! Free-stream wind: constant, a stored or synthesised time series, set from outside, or a
//! changing mean with turbulence on top ([`crate::mean_wind`]).
//!
//! Von Karman spectra (one-sided, f in Hz, `n = f L / U`, Burton et al., Wind Energy Handbook):
//! `S_u(f) = 4 sigma_u^2 (L/U) / (1 + 70.8 n^2)^(5/6)` and
//! `S_v(f) = 2 sigma_v^2 (L/U) (1 + 188.4 n^2) / (1 + 70.8 n^2)^(11/6)`, isotropic
//! (`sigma_v = sigma_u = TI U`; the paper is silent on the lateral component).
//!
//! Synthesis (random phases, deterministic amplitudes): `T` long, `dt` sampled, `f_k = k/T`,
//! `a_k = sqrt(2 S(f_k) / T)`, phases from ChaCha8 seeded with `seed` (N/2 for u, then N/2 for
//! v), summed by an inverse FFT; the fluctuations are rescaled so their sample standard deviation
//! is exactly `sigma`; the series is periodic with period `T`. The analytic time derivative is
//! kept for the optional `dV/dt` term of the wake equation.
//!
//! FOWFSim-Dyn assumes a spatially uniform free stream: every turbine sees `V(t)` at the same
//! instant.

use crate::{Bounds, ModelError};

/// Highest wind speed the models accept \[m/s] (far beyond any storm: a larger value is a unit
/// mistake).
pub const MAX_WIND_SPEED: f64 = 80.0;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// One sample of the free stream.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindSample {
    /// Downwind component U [m/s].
    pub u: f64,
    /// Lateral component V [m/s].
    pub v: f64,
    /// dU/dt [m/s^2].
    pub du: f64,
    /// dV/dt [m/s^2].
    pub dv: f64,
}

/// Von Karman turbulence parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VonKarmanParams {
    /// Mean downwind speed [m/s].
    pub mean_u: f64,
    /// Mean lateral speed [m/s].
    pub mean_v: f64,
    /// Turbulence intensity sigma/U [-].
    pub turbulence_intensity: f64,
    /// Longitudinal integral length scale \[m].
    pub length_scale: f64,
    /// RNG seed.
    pub seed: u64,
    /// Period of the synthesised series \[s].
    pub duration: f64,
    /// Sample interval \[s].
    pub dt: f64,
}

impl Default for VonKarmanParams {
    fn default() -> Self {
        Self {
            mean_u: crate::reference::PAPER_MEAN_WIND,
            mean_v: 0.0,
            turbulence_intensity: crate::reference::TURBULENCE_INTENSITY,
            length_scale: crate::reference::LENGTH_SCALE,
            seed: 1,
            duration: 3600.0,
            dt: 0.5,
        }
    }
}

impl VonKarmanParams {
    /// Checks physical ranges.
    ///
    /// # Errors
    /// The first parameter out of range, with its value and limits.
    pub fn validate(&self) -> Result<(), ModelError> {
        Self::MEAN_U.check(self.mean_u)?;
        Self::MEAN_V.check(self.mean_v)?;
        Self::TURBULENCE_INTENSITY.check(self.turbulence_intensity)?;
        Self::LENGTH_SCALE.check(self.length_scale)?;
        Self::SAMPLE_INTERVAL.check(self.dt)?;
        crate::check_range(
            Self::DURATION.name,
            self.duration,
            Self::DURATION.min.max(10.0 * self.dt),
            Self::DURATION.max,
            Self::DURATION.unit,
        )?;
        Ok(())
    }

    /// Range of the mean downwind speed.
    pub const MEAN_U: Bounds = Bounds::new("wind.mean_u", 1.0, 60.0, "m/s");
    /// Range of the mean lateral speed.
    pub const MEAN_V: Bounds = Bounds::new("wind.mean_v", -20.0, 20.0, "m/s");
    /// Range of the turbulence intensity.
    pub const TURBULENCE_INTENSITY: Bounds =
        Bounds::new("wind.turbulence_intensity", 0.0, 0.5, "-");
    /// Range of the length scale.
    pub const LENGTH_SCALE: Bounds = Bounds::new("wind.length_scale", 1.0, 1e4, "m");
    /// Range of the sample interval `dt`.
    pub const SAMPLE_INTERVAL: Bounds = Bounds::new("wind.sample_interval", 0.01, 10.0, "s");
    /// Range of the period (at least 10 samples as well).
    pub const DURATION: Bounds = Bounds::new("wind.duration", 10.0, 86_400.0, "s");

    /// `S_u(f)` [m^2 s^-2 Hz^-1].
    pub fn spectrum_u(&self, f: f64) -> f64 {
        let sig = self.turbulence_intensity * self.mean_u;
        let n = f * self.length_scale / self.mean_u;
        4.0 * sig * sig * (self.length_scale / self.mean_u) / (1.0 + 70.8 * n * n).powf(5.0 / 6.0)
    }

    /// `S_v(f)` [m^2 s^-2 Hz^-1].
    pub fn spectrum_v(&self, f: f64) -> f64 {
        let sig = self.turbulence_intensity * self.mean_u;
        let n = f * self.length_scale / self.mean_u;
        2.0 * sig * sig * (self.length_scale / self.mean_u) * (1.0 + 188.4 * n * n)
            / (1.0 + 70.8 * n * n).powf(11.0 / 6.0)
    }

    /// Synthesises the periodic series.
    ///
    /// # Errors
    /// Invalid parameters.
    pub fn synthesise(&self, rescale: bool) -> Result<WindSeries, ModelError> {
        self.validate()?;
        let n = (self.duration / self.dt).round() as usize;
        let n = n + n % 2;
        let period = n as f64 * self.dt;
        let df = 1.0 / period;
        let sigma = self.turbulence_intensity * self.mean_u;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        let mut planner = rustfft::FftPlanner::<f64>::new();
        let fft = planner.plan_fft_inverse(n);
        let mut component = |spectrum: &dyn Fn(f64) -> f64| -> (Vec<f64>, Vec<f64>) {
            let mut x = vec![rustfft::num_complex::Complex::new(0.0, 0.0); n];
            let mut dx = x.clone();
            for k in 1..=n / 2 {
                let f = k as f64 * df;
                let a = (2.0 * spectrum(f) * df).sqrt();
                let phase: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let c = rustfft::num_complex::Complex::from_polar(a, phase);
                x[k] = c;
                // d/dt of Re(c e^{i w t}) = Re(i w c e^{i w t}).
                dx[k] = c * rustfft::num_complex::Complex::new(0.0, std::f64::consts::TAU * f);
            }
            fft.process(&mut x);
            fft.process(&mut dx);
            let mut xs: Vec<f64> = x.iter().map(|c| c.re).collect();
            let mut dxs: Vec<f64> = dx.iter().map(|c| c.re).collect();
            if rescale && sigma > 0.0 {
                let mean = xs.iter().sum::<f64>() / n as f64;
                let var = xs.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64;
                if var > 0.0 {
                    let k = sigma / var.sqrt();
                    xs.iter_mut().for_each(|v| *v *= k);
                    dxs.iter_mut().for_each(|v| *v *= k);
                }
            }
            (xs, dxs)
        };
        let (u, du) = component(&|f| self.spectrum_u(f));
        let (v, dv) = component(&|f| self.spectrum_v(f));
        Ok(WindSeries {
            dt: self.dt,
            u: u.iter().map(|x| x + self.mean_u).collect(),
            v: v.iter().map(|x| x + self.mean_v).collect(),
            du,
            dv,
        })
    }
}

/// A periodic, uniformly sampled wind series (linear interpolation in time).
#[derive(Debug, Clone, PartialEq)]
pub struct WindSeries {
    /// Sample interval \[s].
    pub dt: f64,
    /// U samples [m/s] at `k dt`, one period (the sample at `T` equals the one at 0).
    pub u: Vec<f64>,
    /// V samples [m/s].
    pub v: Vec<f64>,
    /// dU/dt samples [m/s^2].
    pub du: Vec<f64>,
    /// dV/dt samples [m/s^2].
    pub dv: Vec<f64>,
}

impl WindSeries {
    /// Parses a CSV with columns `t,u,v[,du_dt,dv_dt]` (`#` comments, header line) sampled
    /// uniformly from t = 0. A duplicate end sample at `T` (equal to the first) is dropped so the
    /// series is periodic. Missing derivative columns are filled by central differences.
    ///
    /// # Errors
    /// Malformed lines, non-uniform sampling, non-finite or non-physical values.
    pub fn from_csv(text: &str) -> Result<Self, ModelError> {
        let mut t = Vec::new();
        let (mut u, mut v, mut du, mut dv) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut has_derivatives = true;
        for record in crate::aero::csv_records(text) {
            let (line, record) =
                record.map_err(|e| ModelError::Data(format!("wind series: {e}")))?;
            if record.get(0).is_some_and(|h| h.starts_with('t')) {
                continue;
            }
            let f: Vec<f64> = record
                .iter()
                .map(str::parse::<f64>)
                .collect::<Result<_, _>>()
                .map_err(|e| ModelError::Data(format!("wind series line {line}: {e}")))?;
            if f.len() < 3 || f.iter().any(|x| !x.is_finite()) {
                return Err(ModelError::Data(format!(
                    "wind series line {line}: need finite t,u,v"
                )));
            }
            if f[1] < 0.0 || f[1] > MAX_WIND_SPEED {
                return Err(ModelError::Data(format!(
                    "wind series line {line}: u = {} m/s outside [0, {MAX_WIND_SPEED}]",
                    f[1]
                )));
            }
            t.push(f[0]);
            u.push(f[1]);
            v.push(f[2]);
            if f.len() >= 5 {
                du.push(f[3]);
                dv.push(f[4]);
            } else {
                has_derivatives = false;
            }
        }
        if t.len() < 3 {
            return Err(ModelError::Data("wind series: fewer than 3 samples".into()));
        }
        let dt = t[1] - t[0];
        if dt <= 0.0 || t[0].abs() > 1e-9 {
            return Err(ModelError::Data(
                "wind series must start at t = 0 with increasing time".into(),
            ));
        }
        for k in 1..t.len() {
            if ((t[k] - t[k - 1]) - dt).abs() > 1e-6 * dt.max(1.0) {
                return Err(ModelError::Data(format!(
                    "wind series: non-uniform sampling at t = {}",
                    t[k]
                )));
            }
        }
        // Drop the duplicate end point of a periodic series.
        let n = t.len();
        if (u[n - 1] - u[0]).abs() < 1e-9 && (v[n - 1] - v[0]).abs() < 1e-9 {
            for vec in [&mut u, &mut v] {
                vec.pop();
            }
            if has_derivatives {
                du.pop();
                dv.pop();
            }
        }
        if !has_derivatives {
            let m = u.len();
            let diff = |x: &[f64]| {
                (0..m)
                    .map(|k| (x[(k + 1) % m] - x[(k + m - 1) % m]) / (2.0 * dt))
                    .collect::<Vec<_>>()
            };
            du = diff(&u);
            dv = diff(&v);
        }
        Ok(Self { dt, u, v, du, dv })
    }

    /// The period \[s].
    pub fn period(&self) -> f64 {
        self.u.len() as f64 * self.dt
    }

    /// The sample at time `t` \[s] (periodic, linear interpolation).
    #[inline]
    pub fn at(&self, t: f64) -> WindSample {
        let n = self.u.len();
        let s = (t / self.dt).rem_euclid(n as f64);
        let i = (s.floor() as usize).min(n - 1);
        let j = (i + 1) % n;
        let f = s - i as f64;
        let lerp = |x: &[f64]| x[i] + f * (x[j] - x[i]);
        WindSample {
            u: lerp(&self.u),
            v: lerp(&self.v),
            du: lerp(&self.du),
            dv: lerp(&self.dv),
        }
    }

    /// Sample mean and standard deviation of U and V over one period.
    pub fn statistics(&self) -> [(f64, f64); 2] {
        let st = |x: &[f64]| {
            let m = x.iter().sum::<f64>() / x.len() as f64;
            let var = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64;
            (m, var.sqrt())
        };
        [st(&self.u), st(&self.v)]
    }

    /// Integral length scale \[m] of the U (`lateral = false`) or V component: the
    /// autocorrelation integrated to its first zero crossing, times the mean speed.
    pub fn integral_length(&self, lateral: bool) -> f64 {
        let x = if lateral { &self.v } else { &self.u };
        let n = x.len();
        let m = x.iter().sum::<f64>() / n as f64;
        let d: Vec<f64> = x.iter().map(|v| v - m).collect();
        let var = d.iter().map(|v| v * v).sum::<f64>() / n as f64;
        let mean_u = self.u.iter().sum::<f64>() / n as f64;
        let mut integral = 0.0;
        let mut prev = 1.0;
        for lag in 1..n {
            let ac = d[..n - lag]
                .iter()
                .zip(&d[lag..])
                .map(|(a, b)| a * b)
                .sum::<f64>()
                / (n - lag) as f64
                / var;
            if ac <= 0.0 {
                break;
            }
            integral += 0.5 * (prev + ac) * self.dt;
            prev = ac;
        }
        integral * mean_u
    }
}

/// Where the free stream comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum WindField {
    /// Constant wind.
    Constant {
        /// U [m/s].
        u: f64,
        /// V [m/s].
        v: f64,
    },
    /// A periodic series (synthesised or read from a file).
    Series(std::sync::Arc<WindSeries>),
    /// Set from outside before each step (e.g. FMU inputs), held over the step.
    External(WindSample),
    /// A mean that changes speed and turns, with a series' turbulence on top.
    Turning(std::sync::Arc<crate::mean_wind::TurningWind>),
}

impl WindField {
    /// The free stream at time `t`.
    #[inline]
    pub fn at(&self, t: f64) -> WindSample {
        match self {
            WindField::Constant { u, v } => WindSample {
                u: *u,
                v: *v,
                du: 0.0,
                dv: 0.0,
            },
            WindField::Series(s) => s.at(t),
            WindField::External(s) => *s,
            WindField::Turning(w) => w.at(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k1_spectra_and_their_integral() {
        let p = VonKarmanParams::default();
        for (f, su, sv) in [
            (0.001, 12.232, 6.2208),
            (0.01, 6.8002, 6.2846),
            (0.1, 0.25443, 0.33651),
        ] {
            assert!(
                ((p.spectrum_u(f) - su) / su).abs() < 1e-3,
                "S_u({f}) = {}",
                p.spectrum_u(f)
            );
            assert!(
                ((p.spectrum_v(f) - sv) / sv).abs() < 1e-3,
                "S_v({f}) = {}",
                p.spectrum_v(f)
            );
        }
        // Integral over [0, inf) by substitution f = tan(theta), midpoint rule.
        let n = 200_000;
        let mut total = 0.0;
        let mut captured = 0.0;
        for k in 0..n {
            let th = (k as f64 + 0.5) / n as f64 * std::f64::consts::FRAC_PI_2;
            let f = th.tan();
            let w = (1.0 + f * f) * std::f64::consts::FRAC_PI_2 / n as f64;
            let s = p.spectrum_u(f) * w;
            total += s;
            if (1.0 / 3600.0..=1.0).contains(&f) {
                captured += s;
            }
        }
        assert!((total - 0.25398).abs() / 0.25398 < 1e-3, "{total}");
        assert!(
            (captured / total - 0.9539).abs() < 1e-3,
            "{}",
            captured / total
        );
    }

    #[test]
    fn k2_series_statistics() {
        let p = VonKarmanParams::default();
        let s = p.synthesise(true).unwrap();
        assert_eq!(s.u.len(), 7200);
        let [(mu, su), (mv, sv)] = s.statistics();
        assert!(
            (mu - 14.0).abs() < 1e-9 && (su - 0.504).abs() < 1e-9,
            "{mu} {su}"
        );
        assert!(mv.abs() < 1e-9 && (sv - 0.504).abs() < 1e-9);
        // The unrescaled standard deviation is fixed by the deterministic amplitudes.
        let raw = p.synthesise(false).unwrap();
        let [(_, su_raw), _] = raw.statistics();
        assert!((su_raw - 0.4939).abs() < 0.002, "{su_raw}");
        // Integral length over several seeds: target 170 m (reference estimator spread 165-185 m).
        let mut lu = 0.0;
        let mut lv = 0.0;
        for seed in 0..8 {
            let s = VonKarmanParams { seed, ..p.clone() }
                .synthesise(true)
                .unwrap();
            lu += s.integral_length(false) / 8.0;
            lv += s.integral_length(true) / 8.0;
        }
        assert!((150.0..=190.0).contains(&lu), "u integral length {lu}");
        assert!((85.0..=115.0).contains(&lv), "v integral length {lv}");
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let s = VonKarmanParams::default().synthesise(true).unwrap();
        // Compare the analytic derivative with a centred difference of a low-passed signal:
        // correlation, since the top frequencies dominate the derivative.
        let n = s.u.len();
        let fd: Vec<f64> = (0..n)
            .map(|k| (s.u[(k + 1) % n] - s.u[(k + n - 1) % n]) / (2.0 * s.dt))
            .collect();
        let dot: f64 = fd.iter().zip(&s.du).map(|(a, b)| a * b).sum();
        let na: f64 = fd.iter().map(|a| a * a).sum::<f64>().sqrt();
        let nb: f64 = s.du.iter().map(|a| a * a).sum::<f64>().sqrt();
        assert!(dot / (na * nb) > 0.8, "correlation {}", dot / (na * nb));
    }

    #[test]
    fn same_seed_same_series_other_seed_other_series() {
        let p = VonKarmanParams::default();
        assert_eq!(p.synthesise(true).unwrap(), p.synthesise(true).unwrap());
        let q = VonKarmanParams {
            seed: 2,
            ..p.clone()
        };
        assert_ne!(p.synthesise(true).unwrap().u, q.synthesise(true).unwrap().u);
    }

    #[test]
    fn reference_file_round_trip_and_interpolation() {
        let s = WindSeries::from_csv(include_str!("../data/vonkarman_u14_ti036_L170_seed1.csv"))
            .unwrap();
        assert_eq!(s.u.len(), 7200);
        let [(mu, su), (_, sv)] = s.statistics();
        assert!((mu - 14.0).abs() < 1e-3 && (su - 0.504).abs() < 1e-3 && (sv - 0.504).abs() < 1e-3);
        let w = s.at(0.25);
        assert!((w.u - 0.5 * (13.876086 + 13.635083)).abs() < 1e-9);
        assert!((s.at(3600.0).u - s.at(0.0).u).abs() < 1e-12, "periodic");
        assert!(WindSeries::from_csv("t,u,v\n0,1,0\n0.5,x,0\n").is_err());
        assert!(
            WindSeries::from_csv("t,u,v\n0,-3,0\n0.5,1,0\n1,1,0\n")
                .unwrap_err()
                .to_string()
                .contains("-3")
        );
    }

    #[test]
    fn negative_ti_is_rejected() {
        let e = VonKarmanParams {
            turbulence_intensity: -0.1,
            ..Default::default()
        }
        .synthesise(true)
        .unwrap_err();
        assert!(e.to_string().contains("wind.turbulence_intensity"), "{e}");
    }
}
