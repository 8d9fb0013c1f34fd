//! Wake calibration of the `paper` preset (docs/farm-controller.md §5.2).
//!
//! The paper reports initial mean powers (5, 3, 3) MW for the aligned static 1x3 farm; stock
//! FOWFSim-Dyn gives far shallower wakes. The steady Gaussian deficit of a wake at distance
//! `dx` behind a turbine is, in FOWFSim-Dyn (docs/plant.md §3.6),
//!
//! ```text
//! a_x(dx) = D^2 / (8 b(dx)^2) * (U - |V_rel| sqrt(1 - Ct)),     b(dx) = D (s dx / D + c)
//! ```
//!
//! so the width law `b` (slope `s`, intercept `c`) is the only wake parameter that sets the
//! static farm's powers (`k_D` only sets the top-hat truncation and the dynamics). This module
//! fits `(s, c)` by least squares so that the steady powers of the aligned static farm match
//! target powers:
//!
//! * [`static_farm`]: the steady state of the farm in rotor mode with every turbine at its
//!   regulator's steady operating point ([`SteadyRegulator`]: rotor speed held at the speed
//!   reference, power `min(P_target, f * P_available(V_i))`, pitch on the stall branch, yaw 0,
//!   platform at its surge equilibrium). The wakes are the analytic steady state, solved
//!   turbine by turbine from upstream, so the inflows are exact after N passes.
//! * [`calibrate_wake`]: a coarse grid over `(s, c)` followed by a compass search to a
//!   tolerance, deterministic.
//!
//! A structural limit (documented in REPORT.md): a waked turbine's wake starts from its reduced
//! inflow and recovers toward the free stream (eq 1), so behind turbine 2 the deficit relative
//! to `U` is larger than behind turbine 1 at the same distance; with eq 4 the third turbine
//! therefore always sees less wind than the second, for every width law. (5, 3, 3) MW is not
//! reachable exactly, and the fit is the least-squares compromise.

use crate::LayoutError;
use plant_model::Layout;
use plant_model::aero::CpCtTable;
use plant_model::farm::{ActuationMode, Controls, FarmModel, FarmParams};
use plant_model::mooring::MooringSystem;
use plant_model::mooring::{CatenaryLine, TensionTable};
use plant_model::trim::{PitchBranch, available_power, rotor_trim_moored};
use plant_model::wake::WakeInit;
use plant_model::wind::WindField;
use std::sync::Arc;

/// The steady state of a turbine controller's power regulator (mirrors `turbine-control`'s
/// defaults; the end-to-end tests compare a real closed-loop run against it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyRegulator {
    /// Rotor speed held by the controller [rad/s] (generator 1130 rpm / gearbox 97).
    pub rotor_speed: f64,
    /// Power target of every turbine \[W].
    pub power_target: f64,
    /// Fraction of the available power the regulator demands at most.
    pub available_fraction: f64,
}

impl SteadyRegulator {
    /// The steady operating point at wind `v` [m/s]: power `min(P_target, f P_available(v))`
    /// and the stall-side trim delivering it.
    ///
    /// # Errors
    /// No stall-side pitch delivers the power (the wind is too low).
    pub fn operating_point(
        &self,
        params: &FarmParams,
        table: &CpCtTable,
        mooring: &MooringSystem,
        v: f64,
    ) -> Result<(f64, plant_model::trim::RotorTrim), plant_model::ModelError> {
        let avail = available_power(&params.rotor, table, v, self.rotor_speed);
        let power = self.power_target.min(self.available_fraction * avail);
        let trim = rotor_trim_moored(
            params,
            table,
            mooring,
            v,
            self.rotor_speed,
            power,
            PitchBranch::Stall,
        )?;
        Ok((power, trim))
    }
}

impl Default for SteadyRegulator {
    fn default() -> Self {
        let t = plant_model::TurbineType::nrel_5mw_oc4();
        Self {
            rotor_speed: t.operation.generator_speed_ref_rpm / t.drivetrain.gear_ratio
                * std::f64::consts::TAU
                / 60.0,
            power_target: t.operation.rated_power,
            available_fraction: t.operation.available_power_share,
        }
    }
}

/// Steady state of the static farm.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticFarm {
    /// Incident wind speed |V_i| [m/s].
    pub wind_speed: Vec<f64>,
    /// Electrical power \[W].
    pub power: Vec<f64>,
    /// Thrust coefficient.
    pub ct: Vec<f64>,
    /// Pitch \[rad].
    pub pitch: Vec<f64>,
    /// Position \[m].
    pub position: Vec<[f64; 2]>,
}

/// The steady state of the farm with zero yaw under a constant free stream `wind` [m/s].
///
/// # Errors
/// An empty layout, invalid parameters, or a turbine whose inflow is too low to trim.
pub fn static_farm(
    layout: &Layout,
    params: &FarmParams,
    table: &Arc<CpCtTable>,
    tension: Option<Arc<TensionTable>>,
    wind: f64,
    regulator: &SteadyRegulator,
) -> Result<StaticFarm, LayoutError> {
    let n = layout.len();
    if n == 0 {
        return Err(LayoutError::Parameter(
            "layout has no turbine (N = 0, need N >= 1)".into(),
        ));
    }
    if !(wind.is_finite() && wind > 3.0) {
        return Err(LayoutError::Parameter(format!(
            "calibration wind {wind} m/s must be above cut-in (3 m/s)"
        )));
    }
    let mut p = params.clone();
    p.actuation = ActuationMode::Rotor;
    p.rotor.initial_rotor_speed = regulator.rotor_speed;
    p.wake.initial = WakeInit::Steady;
    let tension =
        tension.unwrap_or_else(|| Arc::new(TensionTable::new(&CatenaryLine::new(&p.mooring))));
    let moor = MooringSystem::with_table(&p.mooring, tension.clone());
    let mut model = FarmModel::with_tension_table(
        layout,
        p.clone(),
        WindField::Constant { u: wind, v: 0.0 },
        table.clone(),
        Some(tension),
    )?;
    let neutral = model.neutral_positions().to_vec();
    let mut speed = vec![wind; n];
    let mut out = StaticFarm {
        wind_speed: vec![0.0; n],
        power: vec![0.0; n],
        ct: vec![0.0; n],
        pitch: vec![0.0; n],
        position: vec![[0.0; 2]; n],
    };
    // Turbine k's inflow depends only on the turbines upstream of it: N passes are exact; one
    // more confirms convergence.
    for _pass in 0..=n {
        for i in 0..n {
            let (power, trim) = regulator
                .operating_point(&p, table, &moor, speed[i])
                .map_err(|e| LayoutError::Parameter(format!("turbine {}: {e}", i + 1)))?;
            model.set_controls(
                i,
                Controls {
                    pitch: trim.pitch,
                    generator_torque: trim.generator_torque,
                    yaw: 0.0,
                    ..Controls::default()
                },
            )?;
            let pos = [neutral[i][0] + trim.surge_offset, neutral[i][1]];
            model.set_position(i, pos);
            out.power[i] = power;
            out.ct[i] = trim.ct;
            out.pitch[i] = trim.pitch;
            out.position[i] = pos;
        }
        model.initialize(0.0)?;
        let mut change: f64 = 0.0;
        for (i, o) in model.all_outputs().iter().enumerate() {
            let v = o.inflow[0].hypot(o.inflow[1]);
            change = change.max((v - speed[i]).abs());
            speed[i] = v;
        }
        out.wind_speed.clone_from(&speed);
        if change < 1e-9 {
            break;
        }
    }
    Ok(out)
}

/// The induction table of a regulated rotor ([`crate::episode::RegulatedInduction`]): at each
/// wind `V` from 3 to 30 m/s, the regulator's steady operating point (power
/// `min(P_target, f P_available(V))` at the speed reference, stall-side pitch) gives Ct, and
/// `a = (1 - sqrt(1 - Ct)) / 2` is the momentum-theory induction with that thrust.
///
/// # Errors
/// Invalid mooring parameters.
pub fn regulated_induction(
    params: &FarmParams,
    table: &CpCtTable,
    regulator: &SteadyRegulator,
) -> Result<crate::episode::RegulatedInduction, LayoutError> {
    let moor = MooringSystem::new(&params.mooring)?;
    let (v0, dv) = (3.0, 0.1);
    let mut a = Vec::new();
    for k in 0..=270 {
        let v = v0 + dv * k as f64;
        let ct = regulator
            .operating_point(params, table, &moor, v)
            .map_or(0.0, |(_, t)| t.ct)
            .clamp(0.0, 1.0);
        a.push(0.5 * (1.0 - (1.0 - ct).sqrt()));
    }
    crate::episode::RegulatedInduction::new(v0, dv, a)
}

/// Calibration settings.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationSpec {
    /// Target powers per turbine \[W] (the paper: 5, 3, 3 MW).
    pub target_power: Vec<f64>,
    /// Free stream [m/s] (14).
    pub wind: f64,
    /// Search box for the initial wake diameter factor `e`.
    pub diameter_range: (f64, f64),
    /// Search box for the wake-added mixing `k_m`.
    pub mixing_range: (f64, f64),
    /// Compass-search tolerance on `e` and `k_m` (relative to the box).
    pub tolerance: f64,
}

impl CalibrationSpec {
    /// The paper's (5, 3, 3) MW at 14 m/s.
    pub fn paper() -> Self {
        Self {
            target_power: vec![5.0e6, 3.0e6, 3.0e6],
            wind: 14.0,
            diameter_range: (1.0, 2.0),
            mixing_range: (0.0, 10.0),
            tolerance: 1e-6,
        }
    }
}

/// A calibrated width law and the steady farm it gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Initial wake diameter factor `e`.
    pub initial_diameter_factor: f64,
    /// Wake-added mixing `k_m`.
    pub added_mixing: f64,
    /// Steady static farm with the calibrated law.
    pub farm: StaticFarm,
    /// Steady static farm with the parameters passed in (before calibration).
    pub stock: StaticFarm,
    /// Root-mean-square power error \[W].
    pub rms_error: f64,
    /// Static-farm evaluations used.
    pub evaluations: usize,
}

/// Fits the initial wake diameter factor `e` and the wake-added mixing `k_m` to the target
/// powers (least squares over the turbines); FOWFSim-Dyn's width law is kept.
///
/// # Errors
/// A target list whose length is not the layout's, an empty layout, a bad box.
pub fn calibrate_wake(
    layout: &Layout,
    params: &FarmParams,
    table: &Arc<CpCtTable>,
    regulator: &SteadyRegulator,
    spec: &CalibrationSpec,
) -> Result<Calibration, LayoutError> {
    if spec.target_power.len() != layout.len() {
        return Err(LayoutError::Parameter(format!(
            "calibration: {} target powers for {} turbines",
            spec.target_power.len(),
            layout.len()
        )));
    }
    let ok = |(lo, hi): (f64, f64)| lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi;
    let ok0 = |(lo, hi): (f64, f64)| lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo < hi;
    if !ok(spec.diameter_range) || !ok0(spec.mixing_range) {
        return Err(LayoutError::Parameter(format!(
            "calibration box diameter factor {:?} (need 0 < lo < hi), mixing {:?} (need 0 <= lo < hi)",
            spec.diameter_range, spec.mixing_range
        )));
    }
    let tension = Arc::new(TensionTable::new(&CatenaryLine::new(&params.mooring)));
    let mut evaluations = 0usize;
    let mut eval = |c: f64, k: f64| -> Result<(f64, StaticFarm), LayoutError> {
        let mut p = params.clone();
        p.wake.initial_diameter_factor = c;
        p.wake.added_mixing = k;
        evaluations += 1;
        let f = static_farm(
            layout,
            &p,
            table,
            Some(tension.clone()),
            spec.wind,
            regulator,
        )?;
        let sse: f64 = f
            .power
            .iter()
            .zip(&spec.target_power)
            .map(|(a, b)| (a - b).powi(2))
            .sum();
        Ok((sse, f))
    };
    let stock = eval(
        params.wake.initial_diameter_factor,
        params.wake.added_mixing,
    )?
    .1;
    // Coarse grid: the cost is not convex (min(rated, available) makes flat regions).
    let grid = 24;
    let at = |(lo, hi): (f64, f64), k: usize| lo + (hi - lo) * k as f64 / grid as f64;
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 0..=grid {
        for j in 0..=grid {
            let (c, k) = (at(spec.diameter_range, i), at(spec.mixing_range, j));
            // A width law so narrow that a rotor stops is simply a bad point.
            let cost = eval(c, k).map_or(f64::INFINITY, |r| r.0);
            if cost < best.0 {
                best = (cost, c, k);
            }
        }
    }
    // Compass search from the best node, step halved on an unsuccessful poll.
    let span = [
        spec.diameter_range.1 - spec.diameter_range.0,
        spec.mixing_range.1 - spec.mixing_range.0,
    ];
    let mut step = 1.0 / grid as f64;
    while step > spec.tolerance {
        let mut improved = false;
        for (dc, dk) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
            let c =
                (best.1 + dc * step * span[0]).clamp(spec.diameter_range.0, spec.diameter_range.1);
            let k = (best.2 + dk * step * span[1]).clamp(spec.mixing_range.0, spec.mixing_range.1);
            let cost = eval(c, k).map_or(f64::INFINITY, |r| r.0);
            if cost < best.0 {
                best = (cost, c, k);
                improved = true;
                break;
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    let (cost, farm) = eval(best.1, best.2)?;
    Ok(Calibration {
        initial_diameter_factor: best.1,
        added_mixing: best.2,
        farm,
        stock,
        rms_error: (cost / layout.len() as f64).sqrt(),
        evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_farm() -> (Layout, FarmParams, Arc<CpCtTable>) {
        let layout = Layout::paper_1x3();
        let mut p = FarmParams::default();
        p.mooring.line_length = 920.0;
        (layout, p, Arc::new(CpCtTable::fowfsim()))
    }

    #[test]
    fn stock_static_farm_is_rated_upstream_and_waked_downstream() {
        let (layout, p, table) = paper_farm();
        let f = static_farm(&layout, &p, &table, None, 14.0, &SteadyRegulator::default()).unwrap();
        assert!((f.wind_speed[0] - 14.0).abs() < 1e-9);
        assert!((f.power[0] - 5.0e6).abs() < 1.0);
        assert!(f.wind_speed[1] < 13.0 && f.wind_speed[2] < f.wind_speed[1]);
    }

    fn calibrate(layout: &Layout, p: &FarmParams, table: &Arc<CpCtTable>) -> Calibration {
        let reg = SteadyRegulator::default();
        calibrate_wake(layout, p, table, &reg, &CalibrationSpec::paper()).unwrap()
    }

    #[test]
    fn paper_calibration_reaches_the_papers_powers() {
        let (layout, p, table) = paper_farm();
        let c = calibrate(&layout, &p, &table);
        for (got, want) in c.farm.power.iter().zip([5.0e6, 3.0e6, 3.0e6]) {
            assert!((got - want).abs() < 1.0e3, "{:?}", c.farm.power);
        }
        // Stock FOWFSim-Dyn: the second turbine still makes rated power.
        assert!(c.stock.power[1] > 4.99e6, "{:?}", c.stock.power);
        assert!(
            c.initial_diameter_factor > 1.0 && c.added_mixing > 0.0,
            "{c:?}"
        );
        // Deterministic: the same numbers twice.
        assert_eq!(c, calibrate(&layout, &p, &table));
    }

    /// The structural limit of the module docs: with one width law for every wake, the third
    /// turbine of an aligned row sees less wind than the second, whatever the law.
    #[test]
    fn no_width_law_alone_gives_turbine_3_the_wind_of_turbine_2() {
        let (layout, p0, table) = paper_farm();
        let tension = Arc::new(TensionTable::new(&CatenaryLine::new(&p0.mooring)));
        let (mut evaluated, mut starved) = (0, 0);
        for k in 0..6 {
            for j in 0..5 {
                let mut p = p0.clone();
                p.wake.sigma_slope = 0.005 + 0.011 * k as f64;
                p.wake.sigma_intercept = 0.15 + 0.1 * j as f64;
                let f = static_farm(
                    &layout,
                    &p,
                    &table,
                    Some(tension.clone()),
                    14.0,
                    &SteadyRegulator::default(),
                );
                let f = match f {
                    Ok(f) => f,
                    // The narrowest laws leave turbine 3 in so deep a wake (1-2 m/s) that it
                    // has no trim at all: the claim holds a fortiori. Any other refusal fails.
                    Err(e) if e.to_string().starts_with("turbine 3: rotor trim") => {
                        starved += 1;
                        continue;
                    }
                    Err(e) => panic!("s {k} c {j}: {e}"),
                };
                evaluated += 1;
                assert!(
                    f.wind_speed[2] < f.wind_speed[1],
                    "s {} c {}: {:?}",
                    p.wake.sigma_slope,
                    p.wake.sigma_intercept,
                    f.wind_speed
                );
            }
        }
        // A sweep that only errors proves nothing: most laws must give a steady farm.
        assert!(
            evaluated >= 25 && evaluated + starved == 30,
            "{evaluated} steady farms, {starved} starved"
        );
    }

    #[test]
    fn the_two_knobs_act_as_documented() {
        let (layout, p0, table) = paper_farm();
        let reg = SteadyRegulator::default();
        let base = static_farm(&layout, &p0, &table, None, 14.0, &reg).unwrap();
        // Wake-added mixing spreads only the wakes of waked rotors: turbine 2 is unchanged,
        // turbine 3 gets more wind.
        let mut p = p0.clone();
        p.wake.added_mixing = 3.0;
        let mixed = static_farm(&layout, &p, &table, None, 14.0, &reg).unwrap();
        assert!((mixed.wind_speed[1] - base.wind_speed[1]).abs() < 1e-9);
        assert!(mixed.wind_speed[2] > base.wind_speed[2] + 0.05);
        // The initial diameter factor scales the steady deficit behind turbine 1 with its square
        // (up to the small shift of turbine 2's surge equilibrium).
        let mut p = p0.clone();
        p.wake.initial_diameter_factor = 1.2;
        let wide = static_farm(&layout, &p, &table, None, 14.0, &reg).unwrap();
        let ratio = (14.0 - wide.wind_speed[1]) / (14.0 - base.wind_speed[1]);
        assert!((ratio - 1.44).abs() < 0.02, "{ratio}");
    }

    #[test]
    fn regulated_induction_follows_the_regulator() {
        let (_, p, table) = paper_farm();
        let t = regulated_induction(&p, &table, &SteadyRegulator::default()).unwrap();
        // Rated on the stall side at 14 m/s: Ct about 0.65, a = (1 - sqrt(1 - Ct)) / 2 = 0.204.
        let a14 = t.at(14.0);
        assert!((a14 - 0.2043).abs() < 0.005, "{a14}");
        // Below rated the rotor runs at its best Cp with a higher thrust coefficient.
        assert!(t.at(9.5) > 0.28, "{}", t.at(9.5));
        // Above rated the induction falls as the rotor sheds the excess power.
        assert!(t.at(18.0) < t.at(14.0) && t.at(14.0) < t.at(12.0));
        // Clamped outside the table.
        assert_eq!(t.at(100.0), t.at(30.0));
    }

    #[test]
    fn bad_calibration_input_is_refused() {
        let (layout, p, table) = paper_farm();
        let reg = SteadyRegulator::default();
        let mut spec = CalibrationSpec::paper();
        spec.target_power.pop();
        let e = calibrate_wake(&layout, &p, &table, &reg, &spec).unwrap_err();
        assert!(
            e.to_string().contains("2 target powers for 3 turbines"),
            "{e}"
        );
        let e = static_farm(&layout, &p, &table, None, 2.0, &reg).unwrap_err();
        assert!(e.to_string().contains("above cut-in"), "{e}");
        let empty = Layout { sites: Vec::new() };
        let e = static_farm(&empty, &p, &table, None, 14.0, &reg).unwrap_err();
        assert!(e.to_string().contains("no turbine"), "{e}");
    }
}
