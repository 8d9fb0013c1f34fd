//! The FOWFSim-Dyn farm plant as an FMI 2.0 Co-Simulation FMU (`plant.so`): the C exports of
//! [`plant_fmi::Plant`], which holds the model adapter, its variable table and its
//! documentation.
#![forbid(unsafe_code)]

pub use plant_fmi::*;

fmi2_export::export_fmu!(Plant);
