//! FMI 2.0 Co-Simulation building blocks shared by the FMU runtime (`fmi2-export`), the
//! packager (`xtask`) and the master (`fmi2-host`).
//!
//! * [`abi`]: the C types and constants of `fmi2TypesPlatform.h` / `fmi2FunctionTypes.h`.
//! * [`table`]: the variable table, the one source of truth for an FMU's interface.
//! * [`md`]: the `modelDescription.xml` writer and the GUID derived from the table.
//!
//! No `unsafe` code lives here; the crate only declares the FFI types.
#![forbid(unsafe_code)]

pub mod abi;
pub mod md;
pub mod table;
pub mod xml;

pub use md::{ModelDescription, guid_of, write_model_description};
pub use table::{
    Causality, DefaultExperiment, Initial, LogCategory, ScalarType, Start, UnitDef, VarSpec,
    VarTable, Variability,
};
