//! A mean wind that changes speed and turns over time, with the turbulence of a series on top.
//!
//! The mean is `S(t) (cos theta(t), sin theta(t))`. Speed `S` and direction `theta` are linear
//! between the points of a [`MeanWindSchedule`]. Two points at the same time make a step, and
//! the value is held before the first point and after the last. The direction is the angle of
//! the flow from the x axis, positive toward +y, as `atan2(V, U)`.
//!
//! Turbulence: a [`WindSeries`] with mean `S0 (cos theta0, sin theta0)` gives the fluctuations
//! `f = R(-theta0) (w - mean)` in its own mean-wind frame (along, across). They are carried
//! into the scheduled frame and scaled with the speed, so the turbulence intensity
//! `sigma / S` stays the series' own:
//!
//! ```text
//! V(t) = R(theta) [S + a f_along, a f_across],   a = S / S0
//! ```
//!
//! The time derivative adds the ramps' `dS/dt` and `dtheta/dt` terms to the series' own; a
//! step's jump has none.
//!
//! Assumption: the spectrum is not rescaled with `S`. Its frequencies scale with `S / L` in
//! Von Karman's model, so after a change of speed by a factor `k` the spectral peak is off by
//! `k`. Speed changes of 20-30 % move it by less than the spread of one seed to the next.
//!
//! Validity of the direction. The wake model transports each wake along x, on a 1-D grid in
//! the downwind coordinate, and its centre line follows the cross-wind. The travel time
//! to a downstream rotor is exact at any angle (distance `x` at speed `S cos theta`). The
//! Gaussian width `b(x)` and the cross-section of the wake on a line of constant x are both
//! taken at `x` instead of the along-flow distance `x / cos theta`, an error of
//! `1 / cos theta - 1`: 1.5 % at 10 deg, 3.5 % at 15 deg, 15 % at 30 deg. Directions beyond
//! [`DIRECTION_WARN`] (15 deg) get a warning; beyond [`DIRECTION_MAX`] (30 deg) they are
//! refused. For other sectors, turn the layout instead so the wind blows along x.

use crate::wind::{WindSample, WindSeries};
use crate::{Bounds, ModelError};
use std::sync::Arc;

/// Direction beyond which the 1-D wakes' geometry errs by more than 3.5 % \[rad] (15 deg).
pub const DIRECTION_WARN: f64 = 15f64.to_radians();
/// Largest direction the plant accepts \[deg] (15 % error in the wakes' geometry).
pub const DIRECTION_MAX_DEG: f64 = 30.0;
/// [`DIRECTION_MAX_DEG`] \[rad], as `to_radians` gives it for a value in degrees.
pub const DIRECTION_MAX: f64 = DIRECTION_MAX_DEG.to_radians();
/// Range of a scheduled mean speed.
pub const SPEED: Bounds = Bounds::new("mean wind speed", 1.0, 60.0, "m/s");

/// The mean wind at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanWindPoint {
    /// Time \[s].
    pub time: f64,
    /// Speed \[m/s].
    pub speed: f64,
    /// Direction of the flow from the x axis \[rad], positive toward +y.
    pub direction: f64,
}

impl MeanWindPoint {
    /// The point of mean components `(u, v)` at `time`.
    pub fn from_components(time: f64, u: f64, v: f64) -> Self {
        Self {
            time,
            speed: u.hypot(v),
            direction: v.atan2(u),
        }
    }
}

/// Checks a direction against the wake model's validity range.
///
/// # Errors
/// A non-finite direction or one beyond [`DIRECTION_MAX`], naming `what`, the value and the limit.
///
/// Returns a warning for directions beyond [`DIRECTION_WARN`].
pub fn check_direction(what: &str, direction: f64) -> Result<Option<String>, ModelError> {
    // Degrees to 1e-6, so that 30 deg prints as 30.
    let deg = (direction.to_degrees() * 1e6).round() / 1e6;
    // A relative 1e-12 lets 30 deg through after a round trip through components.
    if !direction.is_finite() || direction.abs() > DIRECTION_MAX * (1.0 + 1e-12) {
        return Err(ModelError::Parameter(format!(
            "{what}: wind direction {deg} deg outside [-{max}, {max}] deg, the range of the 1-D wakes along x; turn the layout so the wind blows along x",
            max = DIRECTION_MAX_DEG
        )));
    }
    if direction.abs() > DIRECTION_WARN {
        return Ok(Some(format!(
            "{what}: wind direction {deg:.1} deg beyond {} deg: the 1-D wakes along x err by {:.1} % in width and cross-section",
            DIRECTION_WARN.to_degrees().round(),
            (1.0 / direction.cos() - 1.0) * 100.0
        )));
    }
    Ok(None)
}

/// The mean wind over time: speed and direction linear between points.
#[derive(Debug, Clone, PartialEq)]
pub struct MeanWindSchedule {
    points: Vec<MeanWindPoint>,
}

/// The mean wind at one time, with its rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanWindState {
    /// Speed \[m/s].
    pub speed: f64,
    /// Direction \[rad].
    pub direction: f64,
    /// dS/dt \[m/s^2] (0 outside ramps).
    pub speed_rate: f64,
    /// dtheta/dt \[rad/s].
    pub direction_rate: f64,
}

impl MeanWindSchedule {
    /// A schedule from points in time order. Two points at the same time make a step; a third
    /// at that time is refused, because it would be ambiguous.
    ///
    /// # Errors
    /// No points, times that decrease or are not finite, three points at one time, speeds
    /// outside [`SPEED`], directions beyond [`DIRECTION_MAX`]; each names the point.
    pub fn new(points: Vec<MeanWindPoint>) -> Result<Self, ModelError> {
        if points.is_empty() {
            return Err(ModelError::Parameter(
                "mean wind schedule: no points".to_string(),
            ));
        }
        for (k, p) in points.iter().enumerate() {
            let what = format!("mean wind schedule point {} (t = {} s)", k + 1, p.time);
            if !p.time.is_finite() {
                return Err(ModelError::Parameter(format!("{what}: time not finite")));
            }
            crate::check_range(&what, p.speed, SPEED.min, SPEED.max, SPEED.unit)?;
            check_direction(&what, p.direction)?;
            if k > 0 && p.time < points[k - 1].time {
                return Err(ModelError::Parameter(format!(
                    "{what}: before the previous point's t = {} s",
                    points[k - 1].time
                )));
            }
            if k > 1 && p.time == points[k - 2].time {
                return Err(ModelError::Parameter(format!(
                    "{what}: a third point at the same time (a step takes two)"
                )));
            }
        }
        Ok(Self { points })
    }

    /// A constant mean.
    ///
    /// # Errors
    /// As [`MeanWindSchedule::new`].
    pub fn constant(speed: f64, direction: f64) -> Result<Self, ModelError> {
        Self::new(vec![MeanWindPoint {
            time: 0.0,
            speed,
            direction,
        }])
    }

    /// The points.
    pub fn points(&self) -> &[MeanWindPoint] {
        &self.points
    }

    /// Warnings for the points beyond [`DIRECTION_WARN`].
    pub fn warnings(&self) -> Vec<String> {
        self.points
            .iter()
            .enumerate()
            .filter_map(|(k, p)| {
                let what = format!("mean wind schedule point {} (t = {} s)", k + 1, p.time);
                check_direction(&what, p.direction).ok().flatten()
            })
            .collect()
    }

    /// The mean at time `t`. At a step the later value holds (right-continuous).
    pub fn at(&self, t: f64) -> MeanWindState {
        let p = &self.points;
        let hold = |q: &MeanWindPoint| MeanWindState {
            speed: q.speed,
            direction: q.direction,
            speed_rate: 0.0,
            direction_rate: 0.0,
        };
        // The first point after t; the segment is [k-1, k].
        let k = p.partition_point(|q| q.time <= t);
        if k == 0 {
            return hold(&p[0]);
        }
        if k == p.len() {
            return hold(&p[k - 1]);
        }
        let (a, b) = (&p[k - 1], &p[k]);
        let span = b.time - a.time;
        // partition_point puts t in [a.time, b.time) with a.time < b.time, so span > 0.
        let f = (t - a.time) / span;
        MeanWindState {
            speed: a.speed + f * (b.speed - a.speed),
            direction: a.direction + f * (b.direction - a.direction),
            speed_rate: (b.speed - a.speed) / span,
            direction_rate: (b.direction - a.direction) / span,
        }
    }
}

/// A scheduled mean with the fluctuations of a series on top (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct TurningWind {
    schedule: MeanWindSchedule,
    turbulence: Option<Turbulence>,
}

#[derive(Debug, Clone, PartialEq)]
struct Turbulence {
    series: Arc<WindSeries>,
    mean: [f64; 2],
    speed: f64,
    cos: f64,
    sin: f64,
}

impl TurningWind {
    /// The schedule with the fluctuations of `series` about its own mean, or none.
    ///
    /// # Errors
    /// A series whose mean speed is below 1 m/s (its fluctuations have no frame to scale in).
    pub fn new(
        schedule: MeanWindSchedule,
        series: Option<Arc<WindSeries>>,
    ) -> Result<Self, ModelError> {
        let turbulence = match series {
            None => None,
            Some(series) => {
                let [(mu, _), (mv, _)] = series.statistics();
                let speed = mu.hypot(mv);
                if speed < SPEED.min {
                    return Err(ModelError::Data(format!(
                        "wind series mean speed {speed} m/s below {} m/s: no mean to scale its turbulence with",
                        SPEED.min
                    )));
                }
                let theta = mv.atan2(mu);
                Some(Turbulence {
                    series,
                    mean: [mu, mv],
                    speed,
                    cos: theta.cos(),
                    sin: theta.sin(),
                })
            }
        };
        Ok(Self {
            schedule,
            turbulence,
        })
    }

    /// The schedule.
    pub fn schedule(&self) -> &MeanWindSchedule {
        &self.schedule
    }

    /// The free stream at `t`.
    #[inline]
    pub fn at(&self, t: f64) -> WindSample {
        let m = self.schedule.at(t);
        // Along and across the scheduled mean, and their rates.
        let (mut along, mut across) = (m.speed, 0.0);
        let (mut d_along, mut d_across) = (m.speed_rate, 0.0);
        if let Some(tb) = &self.turbulence {
            let w = tb.series.at(t);
            let (fu, fv) = (w.u - tb.mean[0], w.v - tb.mean[1]);
            // R(-theta0): into the series' own mean-wind frame.
            let (f_along, f_across) = (tb.cos * fu + tb.sin * fv, -tb.sin * fu + tb.cos * fv);
            let (df_along, df_across) = (
                tb.cos * w.du + tb.sin * w.dv,
                -tb.sin * w.du + tb.cos * w.dv,
            );
            let a = m.speed / tb.speed;
            let da = m.speed_rate / tb.speed;
            along += a * f_along;
            across += a * f_across;
            d_along += da * f_along + a * df_along;
            d_across += da * f_across + a * df_across;
        }
        let (s, c) = m.direction.sin_cos();
        let w = m.direction_rate;
        WindSample {
            u: c * along - s * across,
            v: s * along + c * across,
            du: c * d_along - s * d_across - w * (s * along + c * across),
            dv: s * d_along + c * d_across + w * (c * along - s * across),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::VonKarmanParams;
    use proptest::prelude::*;

    fn deg(x: f64) -> f64 {
        x.to_radians()
    }

    fn point(time: f64, speed: f64, direction_deg: f64) -> MeanWindPoint {
        MeanWindPoint {
            time,
            speed,
            direction: deg(direction_deg),
        }
    }

    fn series(seed: u64, mean_u: f64, mean_v: f64) -> Arc<WindSeries> {
        let p = VonKarmanParams {
            mean_u,
            mean_v,
            seed,
            duration: 600.0,
            ..VonKarmanParams::default()
        };
        Arc::new(p.synthesise(true).unwrap())
    }

    #[test]
    fn ramps_steps_and_holds() {
        let s = MeanWindSchedule::new(vec![
            point(100.0, 14.0, 0.0),
            point(700.0, 14.0, 8.0),
            point(1000.0, 14.0, 8.0),
            point(1000.0, 11.0, 8.0),
        ])
        .unwrap();
        let at = |t| s.at(t);
        assert_eq!(at(-5.0).speed, 14.0);
        assert_eq!(at(50.0).direction, 0.0);
        assert!((at(400.0).direction - deg(4.0)).abs() < 1e-15);
        assert!((at(400.0).direction_rate - deg(8.0) / 600.0).abs() < 1e-18);
        assert_eq!(at(999.0).speed, 14.0);
        // Right-continuous at the step, and no rate from the jump.
        assert_eq!(at(1000.0).speed, 11.0);
        assert_eq!(at(1000.0).speed_rate, 0.0);
        assert_eq!(at(5000.0).speed, 11.0);
    }

    #[test]
    fn bad_schedules_name_the_point() {
        let err = |p: Vec<MeanWindPoint>| MeanWindSchedule::new(p).unwrap_err().to_string();
        assert!(err(vec![]).contains("no points"));
        let e = err(vec![point(0.0, 14.0, 0.0), point(-1.0, 14.0, 0.0)]);
        assert!(e.contains("point 2") && e.contains("before"), "{e}");
        let e = err(vec![point(0.0, 14.0, 31.0)]);
        assert!(e.contains("31") && e.contains("30"), "{e}");
        let e = err(vec![point(0.0, 0.5, 0.0)]);
        assert!(e.contains("point 1") && e.contains("0.5"), "{e}");
        let e = err(vec![
            point(5.0, 14.0, 0.0),
            point(5.0, 12.0, 0.0),
            point(5.0, 11.0, 0.0),
        ]);
        assert!(e.contains("third point"), "{e}");
        let e = err(vec![point(f64::NAN, 14.0, 0.0)]);
        assert!(e.contains("not finite"), "{e}");
        // 30 deg is accepted, also from components.
        assert!(MeanWindSchedule::new(vec![point(0.0, 14.0, -30.0)]).is_ok());
        let v = 14.0 * 30f64.to_radians().tan();
        assert!(check_direction("p", v.atan2(14.0)).is_ok());
        // 20 deg is accepted with a warning naming the error.
        let s = MeanWindSchedule::new(vec![point(0.0, 14.0, -20.0)]).unwrap();
        let w = s.warnings();
        assert!(w.len() == 1 && w[0].contains("6.4 %"), "{w:?}");
    }

    #[test]
    fn the_series_own_mean_gives_the_series_back() {
        for (seed, u, v) in [
            (1, 14.0, 0.0),
            (7, 11.0 * deg(8.0).cos(), 11.0 * deg(8.0).sin()),
        ] {
            let s = series(seed, u, v);
            let [(mu, _), (mv, _)] = s.statistics();
            let sched =
                MeanWindSchedule::new(vec![MeanWindPoint::from_components(0.0, mu, mv)]).unwrap();
            let w = TurningWind::new(sched, Some(s.clone())).unwrap();
            for k in 0..1200 {
                let t = k as f64 * 0.37;
                let (a, b) = (w.at(t), s.at(t));
                for (x, y) in [(a.u, b.u), (a.v, b.v), (a.du, b.du), (a.dv, b.dv)] {
                    assert!(
                        (x - y).abs() < 1e-12 * (1.0 + y.abs()),
                        "t = {t}: {x} vs {y}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_turn_keeps_speed_and_turbulence_intensity() {
        // 14 m/s along x, turned to 8 deg and slowed to 11 m/s: the mean and sigma over the
        // held part follow, within the sampling of one 600-s period.
        let s = series(3, 14.0, 0.0);
        let [(_, su), (_, sv)] = s.statistics();
        let sched =
            MeanWindSchedule::new(vec![point(0.0, 14.0, 0.0), point(600.0, 11.0, 8.0)]).unwrap();
        let w = TurningWind::new(sched, Some(s)).unwrap();
        let n = 1200;
        let samples: Vec<WindSample> = (0..n).map(|k| w.at(600.0 + k as f64 * 0.5)).collect();
        let mean = |f: &dyn Fn(&WindSample) -> f64| samples.iter().map(f).sum::<f64>() / n as f64;
        let (mu, mv) = (mean(&|s| s.u), mean(&|s| s.v));
        assert!((mu.hypot(mv) - 11.0).abs() < 1e-9, "{}", mu.hypot(mv));
        assert!((mv.atan2(mu) - deg(8.0)).abs() < 1e-9);
        // Along-wind sigma scaled by 11/14.
        let (c, sn) = (deg(8.0).cos(), deg(8.0).sin());
        let along: Vec<f64> = samples.iter().map(|s| c * s.u + sn * s.v - 11.0).collect();
        let sig = (along.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
        assert!(
            (sig - su * 11.0 / 14.0).abs() < 1e-9,
            "{sig} vs {}",
            su * 11.0 / 14.0
        );
        let _ = sv;
    }

    proptest! {
        /// The derivative is the time derivative of the wind, inside ramps.
        #[test]
        fn the_derivative_is_the_rate_of_the_wind(
            phase in 0.0f64..6.3, t in 10.0f64..590.0, s1 in 8.0f64..20.0, d1 in -25.0f64..25.0,
        ) {
            let sched = MeanWindSchedule::new(vec![point(0.0, 12.0, 3.0), point(600.0, s1, d1)])
                .unwrap();
            // Slow sinusoids with exact derivatives, so that the series' linear interpolation
            // and a central difference over one sample both err by less than 1e-6.
            let (dt, omega) = (0.5, std::f64::consts::TAU / 600.0);
            let n = 1200;
            let ts: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
            let series = WindSeries {
                dt,
                u: ts.iter().map(|t| 13.0 + 1.5 * (omega * t + phase).sin()).collect(),
                v: ts.iter().map(|t| 1.0 + 0.8 * (2.0 * omega * t).cos()).collect(),
                du: ts.iter().map(|t| 1.5 * omega * (omega * t + phase).cos()).collect(),
                dv: ts.iter().map(|t| -1.6 * omega * (2.0 * omega * t).sin()).collect(),
            };
            let w = TurningWind::new(sched, Some(Arc::new(series))).unwrap();
            let t0 = (t / dt).floor() * dt;
            let (a, b, mid) = (w.at(t0), w.at(t0 + dt), w.at(t0 + 0.5 * dt));
            let tol = 1e-4 * (1.0 + mid.du.abs().max(mid.dv.abs()));
            prop_assert!(((b.u - a.u) / dt - mid.du).abs() < tol, "du {} vs {}", (b.u - a.u) / dt, mid.du);
            prop_assert!(((b.v - a.v) / dt - mid.dv).abs() < tol, "dv {} vs {}", (b.v - a.v) / dt, mid.dv);
        }

        /// Without turbulence the wind is the schedule exactly: speed and direction.
        #[test]
        fn without_turbulence_the_wind_is_the_schedule(
            t in -100.0f64..1000.0, s0 in 2.0f64..30.0, s1 in 2.0f64..30.0,
            d0 in -30.0f64..30.0, d1 in -30.0f64..30.0,
        ) {
            let sched = MeanWindSchedule::new(vec![point(0.0, s0, d0), point(900.0, s1, d1)]).unwrap();
            let m = sched.at(t);
            let w = TurningWind::new(sched, None).unwrap().at(t);
            prop_assert!((w.u.hypot(w.v) - m.speed).abs() < 1e-12 * m.speed);
            prop_assert!((w.v.atan2(w.u) - m.direction).abs() < 1e-12);
            let lo = s0.min(s1) - 1e-12;
            let hi = s0.max(s1) + 1e-12;
            prop_assert!((lo..=hi).contains(&m.speed));
        }
    }
}
