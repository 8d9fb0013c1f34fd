//! Variable access of an instance: the `fmi2Get*`/`fmi2Set*` pipelines with the value
//! reference, type, causality/variability, finiteness and range checks, and [`ValueError`].

use std::ffi::{CStr, c_char};

use fmi2::abi::{fmi2Boolean, fmi2False, fmi2True};
use fmi2::{Causality, Initial, ScalarType, VarSpec, Variability};

use super::Instance;
use crate::model::{CoSimModel, ModelError};
use crate::state::FmiState;

pub(super) fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn fmt_limit(x: Option<f64>, inf: &str) -> String {
    x.map_or_else(|| inf.to_string(), fmt_num)
}

fn unit_suffix(spec: &VarSpec) -> String {
    spec.unit.map(|u| format!(" {u}")).unwrap_or_default()
}

/// Why a `fmi2Get*`/`fmi2Set*` value was refused (the message goes to the FMI log).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(crate) enum ValueError {
    /// No variable has this value reference.
    #[error("unknown value reference {0}")]
    UnknownReference(u32),
    /// The variable has another base type than the function called.
    #[error("variable '{name}' (vr {vr}) is {actual}, not {called}")]
    WrongType {
        /// Variable name.
        name: String,
        /// Value reference.
        vr: u32,
        /// The variable's type.
        actual: &'static str,
        /// The type of the function called.
        called: &'static str,
    },
    /// The causality/variability rules forbid setting it now.
    #[error("{what} cannot be set{when}")]
    NotSettable {
        /// `variability causality 'name'`.
        what: String,
        /// ` after initialization`, ` in state ...` or empty.
        when: String,
    },
    /// Outside `[min, max]`.
    #[error("{name} = {shown}{unit} outside [{min}, {max}]")]
    OutOfRange {
        /// Variable name.
        name: String,
        /// The value as written.
        shown: String,
        /// ` unit` or empty.
        unit: String,
        /// Lower limit as written.
        min: String,
        /// Upper limit as written.
        max: String,
    },
    /// A NaN or infinite Real set by the importer.
    #[error("{name}: value {value} is not finite")]
    NotFinite {
        /// Variable name.
        name: String,
        /// The value.
        value: f64,
    },
    /// A NaN or infinite Real from the model, withheld from the importer.
    #[error("{name} = {value} is not finite (model output withheld)")]
    OutputNotFinite {
        /// Variable name.
        name: String,
        /// The value.
        value: f64,
    },
    /// A String value that is NULL or not UTF-8.
    #[error("{name}: value is {problem}")]
    BadString {
        /// Variable name.
        name: String,
        /// `NULL` or `not valid UTF-8`.
        problem: &'static str,
    },
}

fn range_check(spec: &VarSpec, x: f64, shown: &str) -> Result<(), ValueError> {
    let below = spec.min.is_some_and(|lo| x < lo);
    let above = spec.max.is_some_and(|hi| x > hi);
    if below || above {
        return Err(ValueError::OutOfRange {
            name: spec.name.clone(),
            shown: shown.to_string(),
            unit: unit_suffix(spec),
            min: fmt_limit(spec.min, "-inf"),
            max: fmt_limit(spec.max, "inf"),
        });
    }
    Ok(())
}

fn check_real(spec: &VarSpec, v: f64) -> Result<(), ValueError> {
    if !v.is_finite() {
        return Err(ValueError::NotFinite {
            name: spec.name.clone(),
            value: v,
        });
    }
    range_check(spec, v, &fmt_num(v))
}

fn check_integer(spec: &VarSpec, v: i32) -> Result<(), ValueError> {
    range_check(spec, f64::from(v), &v.to_string())
}

fn type_name(ty: ScalarType) -> &'static str {
    ty.xml_name()
}

impl<M: CoSimModel> Instance<M> {
    // ----- variable access ----------------------------------------------------------------

    fn lookup(&self, vr: u32, ty: ScalarType) -> Result<&VarSpec, ValueError> {
        let spec = self
            .index
            .get(&vr)
            .map(|&i| &self.table.variables[i])
            .ok_or(ValueError::UnknownReference(vr))?;
        if spec.ty != ty {
            return Err(ValueError::WrongType {
                name: spec.name.clone(),
                vr,
                actual: type_name(spec.ty),
                called: type_name(ty),
            });
        }
        Ok(spec)
    }

    /// Causality/variability rules of the FMI guide, section 2, footnotes (1)-(3).
    fn check_settable(&self, spec: &VarSpec) -> Result<(), ValueError> {
        let input = spec.causality == Causality::Input;
        let ok = spec.variability != Variability::Constant
            && match self.state {
                FmiState::Instantiated | FmiState::InitializationMode => {
                    input || matches!(spec.initial, Some(Initial::Exact | Initial::Approx))
                }
                FmiState::StepComplete => {
                    input
                        || (spec.causality == Causality::Parameter
                            && spec.variability == Variability::Tunable)
                }
                _ => false,
            };
        if ok {
            return Ok(());
        }
        let what = format!(
            "{} {} '{}'",
            spec.variability.xml_name(),
            spec.causality.xml_name(),
            spec.name
        );
        let when = match (self.state, spec.causality, spec.variability) {
            (_, _, Variability::Constant) => String::new(),
            (FmiState::StepComplete, Causality::Parameter, Variability::Fixed) => {
                " after initialization".to_string()
            }
            (state, _, _) => format!(" in state {state}"),
        };
        Err(ValueError::NotSettable { what, when })
    }

    /// The shared Set* pipeline: every (vr, value) pair is checked first (unknown vr, type,
    /// causality/variability, value check); if any fails nothing is stored. Then the values
    /// are handed to the model in order.
    fn set_values<T: Copy>(
        &mut self,
        ty: ScalarType,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&VarSpec, T) -> Result<(), ValueError>,
        mut apply: impl FnMut(&mut M, u32, T) -> Result<(), ModelError>,
    ) {
        let mut ok = true;
        for (&vr, &v) in vrs.iter().zip(values) {
            let r = self.lookup(vr, ty).and_then(|spec| {
                self.check_settable(spec)?;
                check(spec, v)
            });
            if let Err(m) = r {
                self.error(m.to_string());
                ok = false;
            }
        }
        if !ok {
            return;
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            if let Err(e) = apply(&mut self.model, vr, v) {
                self.model_failed(e, true);
                return;
            }
        }
    }

    /// The shared Get* pipeline; stops at the first failure.
    fn get_values<T: Copy>(
        &mut self,
        ty: ScalarType,
        vrs: &[u32],
        out: &mut [T],
        get: impl Fn(&M, u32) -> Result<T, ModelError>,
        check: impl Fn(&VarSpec, T) -> Result<(), ValueError>,
    ) {
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let spec = match self.lookup(vr, ty) {
                Ok(spec) => spec,
                Err(m) => return self.error(m.to_string()),
            };
            match get(&self.model, vr) {
                Ok(v) => match check(spec, v) {
                    Ok(()) => *slot = v,
                    Err(m) => return self.error(m.to_string()),
                },
                Err(e) => return self.model_failed(e, false),
            }
        }
    }

    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[f64]) {
        self.set_values(
            ScalarType::Real,
            vrs,
            values,
            |spec, v| {
                if !v.is_finite() && M::accepts_non_finite(spec.vr) {
                    // The model handles this input's invalid values itself (e.g. a controller
                    // that holds its plan through a measurement dropout).
                    return Ok(());
                }
                check_real(spec, v)
            },
            |m, vr, v| m.set_real(vr, v),
        );
    }

    pub(crate) fn set_integer(&mut self, vrs: &[u32], values: &[i32]) {
        self.set_values(
            ScalarType::Integer,
            vrs,
            values,
            check_integer,
            |m, vr, v| m.set_integer(vr, v),
        );
    }

    pub(crate) fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) {
        self.set_values(
            ScalarType::Boolean,
            vrs,
            values,
            |_, _| Ok(()),
            |m, vr, v| m.set_boolean(vr, v != fmi2False),
        );
    }

    pub(crate) fn set_string(&mut self, vrs: &[u32], values: &[Option<&CStr>]) {
        let check = |spec: &VarSpec, v: Option<&CStr>| match v {
            None => Err(ValueError::BadString {
                name: spec.name.clone(),
                problem: "NULL",
            }),
            Some(s) if s.to_str().is_err() => Err(ValueError::BadString {
                name: spec.name.clone(),
                problem: "not valid UTF-8",
            }),
            Some(_) => Ok(()),
        };
        self.set_values(ScalarType::String, vrs, values, check, |m, vr, v| {
            m.set_string(vr, v.and_then(|s| s.to_str().ok()).unwrap_or_default())
        });
    }

    pub(crate) fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) {
        let check = |spec: &VarSpec, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ValueError::OutputNotFinite {
                    name: spec.name.clone(),
                    value: v,
                })
            }
        };
        self.get_values(ScalarType::Real, vrs, out, |m, vr| m.get_real(vr), check);
    }

    pub(crate) fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) {
        self.get_values(
            ScalarType::Integer,
            vrs,
            out,
            |m, vr| m.get_integer(vr),
            |_, _| Ok(()),
        );
    }

    pub(crate) fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) {
        let get = |m: &M, vr| {
            m.get_boolean(vr)
                .map(|b| if b { fmi2True } else { fmi2False })
        };
        self.get_values(ScalarType::Boolean, vrs, out, get, |_, _| Ok(()));
    }

    pub(crate) fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) {
        self.strings.clear();
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            if let Err(m) = self.lookup(vr, ScalarType::String) {
                return self.error(m.to_string());
            }
            match self.model.get_string(vr) {
                Ok(s) => {
                    let c = crate::log::c_string_lossy(&s);
                    *slot = c.as_ptr();
                    // Moving the CString into the Vec does not move its heap buffer.
                    self.strings.push(c);
                }
                Err(e) => return self.model_failed(e, false),
            }
        }
    }
}
