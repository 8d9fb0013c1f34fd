//! The wind farm controller in the loop as an FMI 2.0 Co-Simulation FMU (`farm_controller.so`):
//! the C exports of [`farm_controller_fmi::FarmController`], which holds the model adapter, its
//! variable table and its documentation.
#![forbid(unsafe_code)]

pub use farm_controller_fmi::*;

fmi2_export::export_fmu!(FarmController);
