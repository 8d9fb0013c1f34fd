//! One optimiser episode: the farm model in axial-induction mode with fixed yaws under a constant
//! free stream, run long enough for the platforms to settle; the outputs are averaged over the
//! last part of the episode ([`Method::Episodes`], the paper's). [`Method::Steady`] evaluates the
//! same objective at the limit the episode tends to: every platform at its mooring equilibrium
//! under its steady thrust and every wake the analytic steady wake of its rotor, solved turbine
//! by turbine from upstream ([`FarmModel::solve_steady`]), in about a thousandth of the time.
//!
//! The induction is the paper's constant `a = 0.3` by default. With a [`RegulatedInduction`]
//! table each turbine's induction instead follows its low-passed rotor-normal wind (time constant
//! 30 s) through the induction of the turbine controller's steady operating point at that wind
//! (stall-side rated power above rated wind, the regulator's share of the available power
//! below): the episode then sheds the wakes the controlled rotors shed (Ct 0.65 at rated, about
//! 0.87 at best Cp, against 0.84 for a = 0.3 everywhere).

use crate::LayoutError;
use plant_model::Layout;
use plant_model::aero::CpCtTable;
use plant_model::farm::{ActuationMode, Controls, FarmModel, FarmParams};
use plant_model::mooring::{CatenaryLine, TensionTable};
use plant_model::reference;
use plant_model::wind::WindField;
use std::sync::Arc;

/// How the objective of a set of yaws is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// The paper's: a 2000-s simulated episode, averaged over its last 200 s.
    #[default]
    Episodes,
    /// The steady state the episode tends to (platforms at rest, analytic steady wakes).
    Steady,
}

impl Method {
    /// The method's name (`episodes`, `steady`).
    pub fn name(self) -> &'static str {
        match self {
            Method::Episodes => "episodes",
            Method::Steady => "steady",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "episodes" => Ok(Method::Episodes),
            "steady" => Ok(Method::Steady),
            other => Err(format!(
                "'{other}' is not a method (known: steady, episodes)"
            )),
        }
    }
}

/// Episode settings (defaults: docs/farm-controller.md §2.3).
#[derive(Debug, Clone)]
pub struct Episode {
    /// The farm.
    pub layout: Layout,
    /// Plant parameters (the actuation mode is forced to axial induction).
    pub params: FarmParams,
    /// Free-stream speed [m/s] (constant: a deterministic objective).
    pub wind: f64,
    /// Free-stream direction from the x axis \[rad] (0: along the rows).
    pub direction: f64,
    /// How an episode is evaluated.
    pub method: Method,
    /// Axial induction of every turbine (0.3).
    pub axial_induction: f64,
    /// Episode length \[s] (2000).
    pub duration: f64,
    /// Averaging window at the end \[s] (200).
    pub average: f64,
    /// Communication step of the episode \[s].
    pub step: f64,
    /// Cp/Ct table (unused in axial-induction mode, required by the model).
    pub table: Arc<CpCtTable>,
    /// Mooring tension table for `params.mooring`, built once for all episodes.
    pub tension: Arc<TensionTable>,
    /// Induction per rotor-normal wind (overrides `axial_induction` when set).
    pub regulated: Option<Arc<RegulatedInduction>>,
}

/// Induction `a(V)` of a regulated rotor at rotor-normal wind `V`, tabulated at 0.1 m/s.
#[derive(Debug, Clone, PartialEq)]
pub struct RegulatedInduction {
    v0: f64,
    dv: f64,
    a: Vec<f64>,
}

impl RegulatedInduction {
    /// From samples `a[k]` at `v0 + k dv` [m/s].
    ///
    /// # Errors
    /// Fewer than two samples, a non-positive spacing, or an induction outside [0, 0.5].
    pub fn new(v0: f64, dv: f64, a: Vec<f64>) -> Result<Self, LayoutError> {
        let spacing_ok = dv.is_finite() && dv > 0.0;
        if a.len() < 2 || !spacing_ok || a.iter().any(|x| !(0.0..=0.5).contains(x)) {
            return Err(LayoutError::Parameter(format!(
                "regulated induction table: {} samples at {dv} m/s spacing, need >= 2 samples in [0, 0.5]",
                a.len()
            )));
        }
        Ok(Self { v0, dv, a })
    }

    /// Induction at `v` [m/s] (linear, clamped to the table's range).
    pub fn at(&self, v: f64) -> f64 {
        let x = ((v - self.v0) / self.dv).clamp(0.0, (self.a.len() - 1) as f64);
        let k = (x.floor() as usize).min(self.a.len() - 2);
        let f = x - k as f64;
        self.a[k] * (1.0 - f) + self.a[k + 1] * f
    }
}

/// What an episode reports (averages over the window).
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeResult {
    /// Yaws \[rad].
    pub yaw: Vec<f64>,
    /// Mean positions \[m].
    pub position: Vec<[f64; 2]>,
    /// Mean rotor-normal wind V_perp [m/s].
    pub wind_normal: Vec<f64>,
    /// Mean incident wind speed |V_i| [m/s].
    pub wind_speed: Vec<f64>,
}

impl Episode {
    /// The paper's optimiser episode for a layout with the stock parameters.
    ///
    /// # Panics
    /// Never for valid mooring parameters (they are validated when an episode runs).
    pub fn paper(layout: Layout, params: FarmParams) -> Self {
        let tension = Arc::new(TensionTable::new(&CatenaryLine::new(&params.mooring)));
        Self {
            layout,
            params,
            wind: reference::PAPER_MEAN_WIND,
            direction: 0.0,
            method: Method::Episodes,
            axial_induction: reference::EPISODE_INDUCTION,
            duration: reference::EPISODE_DURATION,
            average: reference::EPISODE_AVERAGE,
            step: reference::EPISODE_STEP,
            table: Arc::new(CpCtTable::fowfsim()),
            tension,
            regulated: None,
        }
    }

    /// Checks the settings.
    ///
    /// # Errors
    /// Out-of-range values, an empty layout.
    pub fn validate(&self) -> Result<(), LayoutError> {
        if self.layout.is_empty() {
            return Err(LayoutError::Parameter(
                "layout has no turbine (N = 0, need N >= 1)".into(),
            ));
        }
        let chk = |n: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(LayoutError::Parameter(format!(
                    "episode {n} = {v} outside [{lo}, {hi}]"
                )))
            }
        };
        chk("wind", self.wind, 3.0, 40.0)?;
        chk("direction", self.direction, -0.5, 0.5)?;
        chk("axial_induction", self.axial_induction, 0.0, 0.5)?;
        chk("step", self.step, 0.1, 60.0)?;
        chk("duration", self.duration, 10.0 * self.step, 1e5)?;
        chk("average", self.average, self.step, self.duration)?;
        Ok(())
    }

    /// Runs the episode with the given yaws \[rad].
    ///
    /// # Errors
    /// Invalid settings or a model failure.
    pub fn run(&self, yaw: &[f64]) -> Result<EpisodeResult, LayoutError> {
        self.check(yaw)?;
        let n = self.layout.len();
        if self.method == Method::Steady {
            return self.run_steady(yaw);
        }
        let (params, wind) = self.farm();
        let mut m = FarmModel::with_tension_table(
            &self.layout,
            params,
            wind,
            self.table.clone(),
            Some(self.tension.clone()),
        )?;
        let induction = |v: f64| match &self.regulated {
            Some(t) => t.at(v),
            None => self.axial_induction,
        };
        for (i, g) in yaw.iter().enumerate() {
            m.set_controls(
                i,
                Controls {
                    axial_induction: induction(self.wind),
                    yaw: *g,
                    ..Controls::default()
                },
            )?;
        }
        m.initialize(0.0)?;
        let mut filtered: Vec<f64> = m.all_outputs().iter().map(|o| o.wind_normal).collect();
        let blend = (self.step / 30.0).min(1.0);
        let steps = (self.duration / self.step).round() as usize;
        let window = (self.average / self.step).round().max(1.0) as usize;
        let mut pos = vec![[0.0; 2]; n];
        let mut vn = vec![0.0; n];
        let mut vs = vec![0.0; n];
        for k in 0..steps {
            if self.regulated.is_some() {
                for (i, g) in yaw.iter().enumerate() {
                    m.set_controls(
                        i,
                        Controls {
                            axial_induction: induction(filtered[i]),
                            yaw: *g,
                            ..Controls::default()
                        },
                    )?;
                }
            }
            m.step(k as f64 * self.step, self.step)?;
            for (f, o) in filtered.iter_mut().zip(m.all_outputs()) {
                *f += blend * (o.wind_normal - *f);
            }
            if k + window >= steps {
                for (i, o) in m.all_outputs().iter().enumerate() {
                    pos[i][0] += o.position[0] / window as f64;
                    pos[i][1] += o.position[1] / window as f64;
                    vn[i] += o.wind_normal / window as f64;
                    vs[i] += o.inflow[0].hypot(o.inflow[1]) / window as f64;
                }
            }
        }
        Ok(EpisodeResult {
            yaw: yaw.to_vec(),
            position: pos,
            wind_normal: vn,
            wind_speed: vs,
        })
    }

    /// The settings checked, and one yaw per turbine.
    fn check(&self, yaw: &[f64]) -> Result<(), LayoutError> {
        self.validate()?;
        let n = self.layout.len();
        if yaw.len() != n {
            return Err(LayoutError::Parameter(format!(
                "{} yaw angles for {n} turbines",
                yaw.len()
            )));
        }
        Ok(())
    }

    /// The plant parameters (axial-induction mode) and the constant free stream of an episode.
    fn farm(&self) -> (FarmParams, WindField) {
        let params = FarmParams {
            actuation: ActuationMode::AxialInduction,
            ..self.params.clone()
        };
        let wind = WindField::Constant {
            u: self.wind * self.direction.cos(),
            v: self.wind * self.direction.sin(),
        };
        (params, wind)
    }

    /// The farm model in the steady state of these yaws \[rad] (axial-induction mode, the
    /// episode's free stream), for maps of its wakes ([`FarmModel::velocity_at`]).
    ///
    /// # Errors
    /// Invalid settings or a model failure.
    pub fn steady_model(&self, yaw: &[f64]) -> Result<FarmModel, LayoutError> {
        self.check(yaw)?;
        self.solved(yaw)
    }

    /// The steady model of checked yaws.
    fn solved(&self, yaw: &[f64]) -> Result<FarmModel, LayoutError> {
        let (params, wind) = self.farm();
        let mut m = FarmModel::with_tension_table(
            &self.layout,
            params,
            wind,
            self.table.clone(),
            Some(self.tension.clone()),
        )?;
        m.solve_steady(0.0, 1e-6, |i, v| Controls {
            axial_induction: match &self.regulated {
                Some(t) => t.at(v),
                None => self.axial_induction,
            },
            yaw: yaw[i],
            ..Controls::default()
        })?;
        Ok(m)
    }

    /// [`Method::Steady`]: the farm's steady state with these (checked) yaws.
    fn run_steady(&self, yaw: &[f64]) -> Result<EpisodeResult, LayoutError> {
        let m = self.solved(yaw)?;
        let o = m.all_outputs();
        Ok(EpisodeResult {
            yaw: yaw.to_vec(),
            position: o.iter().map(|o| o.position).collect(),
            wind_normal: o.iter().map(|o| o.wind_normal).collect(),
            wind_speed: o.iter().map(|o| o.inflow[0].hypot(o.inflow[1])).collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The steady method is the limit of the paper's episodes: the same yaws give the same
    /// positions and rotor-normal winds to within what 2000 s of settling leaves.
    #[test]
    fn the_steady_state_is_where_the_episode_settles() {
        let base = Episode::paper(Layout::paper_1x3(), FarmParams::default());
        for yaw_deg in [[0.0, 0.0, 0.0], [25.0, -20.0, 15.0], [-30.0, 10.0, 0.0]] {
            let yaw: Vec<f64> = yaw_deg.iter().map(|g: &f64| g.to_radians()).collect();
            let t0 = std::time::Instant::now();
            let dynamic = base.run(&yaw).unwrap();
            let t1 = std::time::Instant::now();
            let steady = Episode {
                method: Method::Steady,
                ..base.clone()
            }
            .run(&yaw)
            .unwrap();
            let t2 = std::time::Instant::now();
            println!(
                "yaw {yaw_deg:?}: episode {:?} {:?} ({:.3} s), steady {:?} {:?} ({:.5} s)",
                dynamic.position,
                dynamic.wind_normal,
                (t1 - t0).as_secs_f64(),
                steady.position,
                steady.wind_normal,
                (t2 - t1).as_secs_f64()
            );
            for i in 0..3 {
                let d = (dynamic.position[i][0] - steady.position[i][0])
                    .hypot(dynamic.position[i][1] - steady.position[i][1]);
                assert!(d < 1.0, "turbine {}: positions {d} m apart", i + 1);
                let dv = (dynamic.wind_normal[i] - steady.wind_normal[i]).abs();
                assert!(dv < 0.05, "turbine {}: V_perp {dv} m/s apart", i + 1);
            }
        }
    }
}
