//! The centralized wind farm controller of Jard & Snaiki (section 3.1), with no FMI in it: it
//! chooses yaw angles by generalised pattern search over simulated episodes of the farm model,
//! and the resulting equilibrium positions become the turbines' targets.
//!
//! * [`episode`]: one episode — the farm in axial-induction mode (a = 0.3) under a constant
//!   free stream for 2000 s with fixed yaws; the last 200 s are averaged
//!   (docs/farm-controller.md §2);
//! * [`objective`]: scenario 1 (maximise the sum of rotor-normal winds, the paper's
//!   "alternative" formulation, because a-mode power is uncapped) and scenario 2 (minimise the
//!   sum of squared yaws subject to the available power meeting the demand,
//!   docs/farm-controller.md §3);
//! * [`search`]: MATLAB-style GPS with 2N poll directions, mesh expansion 2 and contraction 0.5,
//!   a mesh tolerance and an episode budget; the polls are evaluated in parallel (rayon) and the
//!   result does not depend on the thread count (complete polls, ties broken by direction order);
//! * [`realtime`]: the controller in the loop: free-stream estimate from the turbines'
//!   measurements, a re-optimisation trigger, warm re-optimisation and staged transitions that
//!   keep the platforms apart.
#![forbid(unsafe_code)]

pub mod calibrate;
pub mod episode;
pub mod objective;
pub mod realtime;
pub mod search;

pub use episode::{Episode, EpisodeResult, Method};
pub use objective::Objective;
pub use search::{PatternSearch, SearchResult, alternating_starts, identical_rows};

/// Errors of the farm controller.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LayoutError {
    /// Bad settings or an impossible demand; the message names the value and the limit.
    #[error("{0}")]
    Parameter(String),
    /// The farm model refused the episode.
    #[error("farm model: {0}")]
    Model(#[from] plant_model::ModelError),
}
