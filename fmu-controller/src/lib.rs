//! The floating wind turbine controller as an FMI 2.0 Co-Simulation FMU (`controller.so`): the
//! C exports of [`controller_fmi::Controller`], which holds the model adapter, its variable
//! table and its documentation.
#![forbid(unsafe_code)]

pub use controller_fmi::*;

fmi2_export::export_fmu!(Controller);
