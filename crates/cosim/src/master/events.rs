//! Manipulators: what changes slave variables between steps: the scenario's `[[event]]`s
//! ([`ScenarioEvents`]) and its `[[input]]` files ([`FileInputs`]).

use super::inputs::InputSeries;
use super::plan::Events;
use super::slave::set_value;
use super::{Live, RunError};

/// Acts on the slaves before the step of each tick.
pub trait Manipulator {
    /// Called before the step of tick `k` (time `t`).
    ///
    /// # Errors
    /// A slave that refuses a call.
    fn before_step(&mut self, k: u64, t: f64, live: &mut [Live]) -> Result<(), RunError>;
}

/// The scenario's events, each applied before the step of its tick.
pub struct ScenarioEvents<'a> {
    events: &'a Events,
    next: usize,
}

impl<'a> ScenarioEvents<'a> {
    /// For a plan's events (sorted by tick).
    pub fn new(events: &'a Events) -> Self {
        Self { events, next: 0 }
    }

    /// As [`Self::new`], the first `applied` events already applied (at initialisation).
    pub fn after(events: &'a Events, applied: usize) -> Self {
        Self {
            events,
            next: applied,
        }
    }
}

impl Manipulator for ScenarioEvents<'_> {
    fn before_step(&mut self, k: u64, t: f64, live: &mut [Live]) -> Result<(), RunError> {
        while let Some((tick, sets)) = self.events.get(self.next) {
            if *tick != k {
                break;
            }
            for (v, val) in sets {
                set_value(live[v.instance].slave.as_mut(), v, val)
                    .map_err(|stop| RunError::Fmu { t, stop })?;
            }
            self.next += 1;
        }
        Ok(())
    }
}

/// The `[[input]]` files' series, each set before every step at the step's start time.
pub struct FileInputs<'a> {
    series: &'a [InputSeries],
}

impl<'a> FileInputs<'a> {
    /// For a plan's input series.
    pub fn new(series: &'a [InputSeries]) -> Self {
        Self { series }
    }
}

impl Manipulator for FileInputs<'_> {
    fn before_step(&mut self, _k: u64, t: f64, live: &mut [Live]) -> Result<(), RunError> {
        for s in self.series {
            set_value(live[s.var.instance].slave.as_mut(), &s.var, &s.at(t))
                .map_err(|stop| RunError::Fmu { t, stop })?;
        }
        Ok(())
    }
}
