//! Plant parameter presets shared by `optimize` and `reproduce`.
//!
//! * `fowfsim`: the stock FOWFSim-Dyn parameters (docs/plant.md §3.9), 920 m mooring lines.
//! * `paper`: the wake calibrated so that the aligned static 1x3 farm's steady powers are the
//!   paper's (5, 3, 3) MW ([`layout_control::calibrate`]). The calibration runs every time the
//!   preset is resolved (about 0.2 s): its numbers are never typed in anywhere. Its optimiser
//!   episodes use the regulated induction ([`layout_control::episode::RegulatedInduction`]):
//!   with a wake calibrated on the controlled rotors' thrust, the paper's constant a = 0.3
//!   (Ct 0.84 against 0.65 at rated) would make the episodes' wakes far deeper than the
//!   co-simulated farm's.
//!
//! `fowfsim` keeps the paper's constant a = 0.3.
//!
//! The parameters that the plant shares with the controllers ([`SHARED_PARAMETERS`]) are set
//! on both from one value.

use layout_control::calibrate::{
    Calibration, CalibrationSpec, SteadyRegulator, calibrate_wake, regulated_induction,
};
use layout_control::{Episode, LayoutError};
use plant_model::Layout;
use plant_model::aero::CpCtTable;
use plant_model::farm::FarmParams;
use std::sync::Arc;

/// Known preset names.
pub const PRESETS: [&str; 2] = ["fowfsim", "paper"];

/// The plant parameters that the controllers share (their prediction model must match the
/// plant): every scenario the orchestrator writes sets each of them on the plant and on every
/// controller from one value ([`Preset::shared_parameters`]); both FMUs name them alike.
pub const SHARED_PARAMETERS: [&str; 2] = ["mooring.line_length", "platform.linear_damping"];

/// Why a preset cannot be resolved.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// A name that is not in [`PRESETS`].
    #[error("unknown preset '{0}' (known: {known})", known = PRESETS.join(", "))]
    Unknown(String),
    /// Plant parameters out of range (e.g. the mooring line length).
    #[error("preset '{name}': {source}")]
    Parameters {
        /// The preset.
        name: String,
        /// Why.
        #[source]
        source: plant_model::ModelError,
    },
    /// The wake calibration of the `paper` preset failed.
    #[error("preset 'paper': calibration failed: {0}")]
    Calibration(#[source] LayoutError),
    /// The regulated-induction table of the optimiser episodes failed.
    #[error("preset '{name}': {source}")]
    Induction {
        /// The preset.
        name: String,
        /// Why.
        #[source]
        source: LayoutError,
    },
}

/// A resolved preset.
#[derive(Debug, Clone)]
pub struct Preset {
    /// Its name.
    pub name: String,
    /// Plant parameters (mooring line length included).
    pub params: FarmParams,
    /// The calibration behind it (`paper`).
    pub calibration: Option<Calibration>,
    /// Whether the optimiser's episodes use the regulated induction instead of a = 0.3.
    pub regulated_episodes: bool,
}

impl Preset {
    /// Resolves a preset by name for the given mooring line length \[m]. The `paper` preset is
    /// calibrated on the paper's aligned 1x3 farm whatever layout it is later used with.
    ///
    /// # Errors
    /// An unknown name (the message lists the known ones) or a failed calibration.
    pub fn resolve(name: &str, line_length: f64) -> Result<Self, PresetError> {
        if !PRESETS.contains(&name) {
            return Err(PresetError::Unknown(name.to_string()));
        }
        let mut params = FarmParams::default();
        params.mooring.line_length = line_length;
        params
            .validate()
            .map_err(|source| PresetError::Parameters {
                name: name.to_string(),
                source,
            })?;
        match name {
            "fowfsim" => Ok(Self {
                name: name.into(),
                params,
                calibration: None,
                regulated_episodes: false,
            }),
            "paper" => {
                let table = Arc::new(CpCtTable::fowfsim());
                let c = calibrate_wake(
                    &Layout::paper_1x3(),
                    &params,
                    &table,
                    &SteadyRegulator::default(),
                    &CalibrationSpec::paper(),
                )
                .map_err(PresetError::Calibration)?;
                params.wake.initial_diameter_factor = c.initial_diameter_factor;
                params.wake.added_mixing = c.added_mixing;
                Ok(Self {
                    name: name.into(),
                    params,
                    calibration: Some(c),
                    regulated_episodes: true,
                })
            }
            other => Err(PresetError::Unknown(other.to_string())),
        }
    }

    /// The optimiser episode of this preset for a layout.
    ///
    /// # Errors
    /// A failed induction table (invalid mooring parameters).
    pub fn episode(&self, layout: Layout) -> Result<Episode, PresetError> {
        let mut e = Episode::paper(layout, self.params.clone());
        if self.regulated_episodes {
            let t = regulated_induction(&self.params, &e.table, &SteadyRegulator::default())
                .map_err(|source| PresetError::Induction {
                    name: self.name.clone(),
                    source,
                })?;
            e.regulated = Some(Arc::new(t));
        }
        Ok(e)
    }

    /// The values of the [`SHARED_PARAMETERS`] (name, value): to be set on the plant and on
    /// every controller.
    pub fn shared_parameters(&self) -> Vec<(&'static str, f64)> {
        SHARED_PARAMETERS
            .iter()
            .map(|name| (*name, self.shared_value(name)))
            .collect()
    }

    /// The preset's value of a shared parameter.
    fn shared_value(&self, name: &str) -> f64 {
        match name {
            "mooring.line_length" => self.params.mooring.line_length,
            "platform.linear_damping" => self.params.platform.linear_damping,
            other => unreachable!("'{other}' is not in SHARED_PARAMETERS"),
        }
    }

    /// The plant FMU parameters that make the plant use this preset (name, value): the shared
    /// ones, then the wake's.
    pub fn plant_parameters(&self) -> Vec<(&'static str, f64)> {
        let w = &self.params.wake;
        let mut p = self.shared_parameters();
        p.extend([
            ("wake.sigma_slope", w.sigma_slope),
            ("wake.sigma_intercept", w.sigma_intercept),
            ("wake.added_mixing", w.added_mixing),
            ("wake.initial_diameter_factor", w.initial_diameter_factor),
        ]);
        p
    }

    /// The controller FMU parameters that make a controller's prediction model match this
    /// preset's plant (controller name, value).
    pub fn controller_parameters(&self) -> Vec<(&'static str, f64)> {
        self.shared_parameters()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_parameters_go_to_the_plant_and_the_controllers_from_one_value() {
        let p = Preset::resolve("fowfsim", plant_model::reference::LINE_LENGTH).unwrap();
        let plant = p.plant_parameters();
        for (name, v) in p.shared_parameters() {
            assert!(plant.contains(&(name, v)), "{name}");
            assert!(p.controller_parameters().contains(&(name, v)));
        }
        assert_eq!(
            p.shared_parameters()[0],
            ("mooring.line_length", plant_model::reference::LINE_LENGTH)
        );
    }
}
