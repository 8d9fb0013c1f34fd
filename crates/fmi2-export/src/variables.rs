//! [`variables!`](macro@crate::variables): an FMU's variables declared once.
//!
//! One entry per variable carries its name, value reference, type, causality, variability, the
//! [`VarSpec`](fmi2::VarSpec) attributes (unit, range, description, dependencies) and the model
//! field (or getter/setter) it maps to. From the entries come the value-reference constants, the
//! [`VarSpec`](fmi2::VarSpec)s of the table and the `get_*`/`set_*` dispatch, so a variable
//! cannot be declared without its mapping, nor mapped without being declared.
//!
//! Start values of parameters and inputs are read from the model's default state through the
//! very mapping the FMU uses (never retyped): `variable_specs(&default_model)`.
//!
//! # Entry syntax
//!
//! ```text
//! IDENT = vr, "name", Type, Causality, Variability, [builder(args), ...], access;
//! ```
//!
//! * `Type`: `Real`, `Integer`, `Boolean` or `String`; `Causality` and `Variability` are the
//!   variant names of [`fmi2::Causality`] and [`fmi2::Variability`].
//! * builders: any chain of [`VarSpec`](fmi2::VarSpec) methods, e.g. `unit("m", None)`,
//!   `limits(0.0, 1.0)`, `describe("...")`, `depends_on(vec![])`.
//! * access, for global variables: `field(|m| m.place)`, `get(|m| expr)` (read-only) or
//!   `access(|m| expr, |m, v| result_expr)` (custom get and set; the setter returns
//!   `Result<(), ModelError>`). Indexed groups take `|m, i|` (getters) and `|m, i, v|`
//!   (setters), with `i` the 0-based index.
//!
//! A `field` holds a value of any type with a [`FieldValue`] conversion (f64, i32, usize, u64,
//! bool, String).

use crate::ModelError;
use fmi2::Start;

/// Conversion between a model field and its FMI value type `T`.
pub trait FieldValue<T>: Sized {
    /// The field as an FMI value.
    fn to_fmi(&self) -> T;
    /// The FMI value as a field value.
    ///
    /// # Errors
    /// A value the field type cannot hold (e.g. a negative Integer for a count).
    fn from_fmi(value: T) -> Result<Self, ModelError>;
}

impl FieldValue<f64> for f64 {
    fn to_fmi(&self) -> f64 {
        *self
    }
    fn from_fmi(value: f64) -> Result<Self, ModelError> {
        Ok(value)
    }
}

impl FieldValue<i32> for i32 {
    fn to_fmi(&self) -> i32 {
        *self
    }
    fn from_fmi(value: i32) -> Result<Self, ModelError> {
        Ok(value)
    }
}

macro_rules! unsigned_field {
    ($($t:ty),*) => {$(
        impl FieldValue<i32> for $t {
            fn to_fmi(&self) -> i32 {
                i32::try_from(*self).unwrap_or(i32::MAX)
            }
            fn from_fmi(value: i32) -> Result<Self, ModelError> {
                <$t>::try_from(value).map_err(|_| {
                    ModelError::error(format!("{value} is not a valid {}", stringify!($t)))
                })
            }
        }
    )*};
}
unsigned_field!(usize, u64, u32);

impl FieldValue<bool> for bool {
    fn to_fmi(&self) -> bool {
        *self
    }
    fn from_fmi(value: bool) -> Result<Self, ModelError> {
        Ok(value)
    }
}

impl FieldValue<String> for String {
    fn to_fmi(&self) -> String {
        self.clone()
    }
    fn from_fmi(value: String) -> Result<Self, ModelError> {
        Ok(value)
    }
}

/// An FMI value as a start value.
pub trait IntoStart {
    /// The start value.
    fn into_start(self) -> Start;
}

impl IntoStart for f64 {
    fn into_start(self) -> Start {
        Start::Real(self)
    }
}
impl IntoStart for i32 {
    fn into_start(self) -> Start {
        Start::Integer(self)
    }
}
impl IntoStart for bool {
    fn into_start(self) -> Start {
        Start::Boolean(self)
    }
}
impl IntoStart for String {
    fn into_start(self) -> Start {
        Start::String(self)
    }
}

/// Whether a causality takes its start value from the model (parameters and inputs).
pub fn has_start(causality: fmi2::Causality) -> bool {
    matches!(
        causality,
        fmi2::Causality::Parameter | fmi2::Causality::Input
    )
}

/// Declares an FMU's variables once; see the [module documentation](mod@crate::variables).
///
/// ```ignore
/// fmi2_export::variables! {
///     model: Lag;
///     globals {
///         /// Time constant.
///         TAU = 1, "tau", Real, Parameter, Fixed, [unit("s", None), limits(1e-6, 1e6)],
///             field(|m| m.tau);
///         Y = 2, "y", Real, Output, Continuous, [depends_on(vec![])], get(|m| m.y);
///     }
/// }
/// ```
///
/// Generates `pub mod vr` (one `u32` constant per entry; indexed groups add `STRIDE` and
/// `pub fn of(i, offset)`) and, on the model type, `variable_specs(&self)` and
/// `var_get_real`/`var_set_real`/... (`var_get_integer`, `var_get_boolean`, `var_get_string` and
/// the setters), which the model's [`CoSimModel`](crate::CoSimModel) methods forward to.
#[macro_export]
macro_rules! variables {
    (
        model: $model:ty;
        globals {
            $( $(#[$gdoc:meta])* $gid:ident = $gvr:literal, $gname:literal, $gty:ident, $gcaus:ident,
               $gvar:ident, [ $($gm:ident ( $($ga:expr),* $(,)? )),* $(,)? ], $gkind:ident ( $($gacc:tt)* ); )*
        }
        $(
        indexed(stride = $stride:literal, count = |$cm:ident| $count:expr, prefix = $prefix:literal) {
            $( $(#[$idoc:meta])* $iid:ident = $ivr:literal, $iname:literal, $ity:ident, $icaus:ident,
               $ivar:ident, [ $($im:ident ( $($ia:expr),* $(,)? )),* $(,)? ], $ikind:ident ( $($iacc:tt)* ); )*
        }
        )?
    ) => {
        /// Value references (generated by `fmi2_export::variables!`).
        pub mod vr {
            $( $(#[$gdoc])* #[doc = concat!("`", $gname, "`")] pub const $gid: u32 = $gvr; )*
            $(
            /// Stride between the indexed groups: entry `k` (0-based) of offset `o` is
            /// `STRIDE (k + 1) + o`.
            pub const STRIDE: u32 = $stride;
            /// The value reference of `offset` for index `k` (0-based).
            pub const fn of(k: usize, offset: u32) -> u32 {
                STRIDE * (k as u32 + 1) + offset
            }
            $( $(#[$idoc])* #[doc = concat!("Offset of `", $prefix, $iname, "`")] pub const $iid: u32 = $ivr; )*
            )?
        }

        impl $model {
            /// The variables, with the start values of parameters and inputs read from `self`.
            pub fn variable_specs(&self) -> Vec<$crate::fmi2::VarSpec> {
                #[allow(unused_mut)]
                let mut specs = Vec::new();
                $(
                    let mut s = $crate::fmi2::VarSpec::real(
                        $gname,
                        $gvr,
                        $crate::fmi2::Causality::$gcaus,
                        $crate::fmi2::Variability::$gvar,
                    )
                    .of_type($crate::fmi2::ScalarType::$gty)
                    $( .$gm($($ga),*) )*;
                    if $crate::variables::has_start($crate::fmi2::Causality::$gcaus) {
                        s.start = $crate::__var_access!(@get_any self, (), $gkind ( $($gacc)* ))
                            .map($crate::variables::IntoStart::into_start);
                    }
                    specs.push(s);
                )*
                $(
                    let $cm = self;
                    let n: usize = $count;
                    for k in 0..n {
                        $(
                            let mut s = $crate::fmi2::VarSpec::real(
                                format!(concat!($prefix, "{}"), k + 1, $iname),
                                $stride * (k as u32 + 1) + $ivr,
                                $crate::fmi2::Causality::$icaus,
                                $crate::fmi2::Variability::$ivar,
                            )
                            .of_type($crate::fmi2::ScalarType::$ity)
                            $( .$im($($ia),*) )*;
                            if $crate::variables::has_start($crate::fmi2::Causality::$icaus) {
                                s.start =
                                    $crate::__var_access!(@get_any self, (k), $ikind ( $($iacc)* ))
                                        .map($crate::variables::IntoStart::into_start);
                            }
                            specs.push(s);
                        )*
                    }
                )?
                specs
            }

            $crate::__var_dispatch! {
                [$($gid $gty $gkind ( $($gacc)* ))*]
                [$($( $stride, $iid, $ity, $ikind ( $($iacc)* ) ; )*)?]
                (var_get_real, var_set_real, Real, f64)
            }
            $crate::__var_dispatch! {
                [$($gid $gty $gkind ( $($gacc)* ))*]
                [$($( $stride, $iid, $ity, $ikind ( $($iacc)* ) ; )*)?]
                (var_get_integer, var_set_integer, Integer, i32)
            }
            $crate::__var_dispatch! {
                [$($gid $gty $gkind ( $($gacc)* ))*]
                [$($( $stride, $iid, $ity, $ikind ( $($iacc)* ) ; )*)?]
                (var_get_boolean, var_set_boolean, Boolean, bool)
            }
            $crate::__var_dispatch! {
                [$($gid $gty $gkind ( $($gacc)* ))*]
                [$($( $stride, $iid, $ity, $ikind ( $($iacc)* ) ; )*)?]
                (var_get_string, var_set_string, String, String)
            }
        }
    };
}

/// The eight `get_*`/`set_*` methods of a [`CoSimModel`](crate::CoSimModel) impl, forwarded
/// to the dispatch [`variables!`] generated, so that no base type can be left unforwarded.
/// Invoke it inside the `impl CoSimModel for ...` block:
///
/// ```ignore
/// impl fmi2_export::CoSimModel for Lag {
///     fmi2_export::table_access!();
///     // variables, instantiate, exit_initialization, do_step ...
/// }
/// ```
#[macro_export]
macro_rules! table_access {
    () => {
        fn set_real(&mut self, vr: u32, value: f64) -> Result<(), $crate::ModelError> {
            self.var_set_real(vr, value)
        }
        fn get_real(&self, vr: u32) -> Result<f64, $crate::ModelError> {
            self.var_get_real(vr)
        }
        fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), $crate::ModelError> {
            self.var_set_integer(vr, value)
        }
        fn get_integer(&self, vr: u32) -> Result<i32, $crate::ModelError> {
            self.var_get_integer(vr)
        }
        fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), $crate::ModelError> {
            self.var_set_boolean(vr, value)
        }
        fn get_boolean(&self, vr: u32) -> Result<bool, $crate::ModelError> {
            self.var_get_boolean(vr)
        }
        fn set_string(&mut self, vr: u32, value: &str) -> Result<(), $crate::ModelError> {
            self.var_set_string(vr, value.to_string())
        }
        fn get_string(&self, vr: u32) -> Result<String, $crate::ModelError> {
            self.var_get_string(vr)
        }
    };
}

/// Internal: the typed getters and setters of [`variables!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __var_dispatch {
    (
        [$($gid:ident $gty:ident $gkind:ident ( $($gacc:tt)* ))*]
        [$( $stride:literal, $iid:ident, $ity:ident, $ikind:ident ( $($iacc:tt)* ) ; )*]
        ($get:ident, $set:ident, $want:ident, $t:ty)
    ) => {
        /// Reads a variable of this type (generated).
        ///
        /// # Errors
        /// A value reference of no variable of this type.
        #[allow(unused_variables, unreachable_code)]
        pub fn $get(&self, vr: u32) -> Result<$t, $crate::ModelError> {
            $(
                if vr == vr::$gid {
                    if let Some(v) = $crate::__var_access!(@get $want $gty self, (), $gkind ( $($gacc)* )) {
                        return Ok(v);
                    }
                }
            )*
            $(
                if vr >= $stride && vr % $stride == vr::$iid {
                    let k = (vr / $stride - 1) as usize;
                    if let Some(v) = $crate::__var_access!(@get $want $ity self, (k), $ikind ( $($iacc)* )) {
                        return Ok(v);
                    }
                }
            )*
            Err($crate::ModelError::error(format!(
                concat!("value reference {} is no ", stringify!($want), " variable of this model"),
                vr
            )))
        }

        /// Sets a variable of this type (generated).
        ///
        /// # Errors
        /// A value reference of no settable variable of this type, or the setter's error.
        #[allow(unused_variables, unreachable_code)]
        pub fn $set(&mut self, vr: u32, value: $t) -> Result<(), $crate::ModelError> {
            // Moved into the one entry of the right type and value reference, which returns
            // (the entries of other types never evaluate it).
            let mut value = Some(value);
            $(
                if vr == vr::$gid {
                    if let Some(r) = $crate::__var_access!(@set $want $gty (&mut *self), (), value.take().unwrap_or_default(), $gkind ( $($gacc)* )) {
                        return r;
                    }
                }
            )*
            $(
                if vr >= $stride && vr % $stride == vr::$iid {
                    let k = (vr / $stride - 1) as usize;
                    if let Some(r) = $crate::__var_access!(@set $want $ity (&mut *self), (k), value.take().unwrap_or_default(), $ikind ( $($iacc)* )) {
                        return r;
                    }
                }
            )*
            Err($crate::ModelError::error(format!(
                concat!("value reference {} is no settable ", stringify!($want), " variable of this model"),
                vr
            )))
        }
    };
}

/// Internal: one entry's access, filtered by type.
#[doc(hidden)]
#[macro_export]
macro_rules! __var_access {
    // The value of any type (start values): `Option<FmiType>`.
    (@get_any $s:expr, (), field(|$m:ident| $place:expr)) => {{
        let $m = $s;
        Some($crate::variables::FieldValue::to_fmi(&$place))
    }};
    (@get_any $s:expr, ($k:expr), field(|$m:ident, $i:ident| $place:expr)) => {{
        let ($m, $i) = ($s, $k);
        Some($crate::variables::FieldValue::to_fmi(&$place))
    }};
    (@get_any $s:expr, (), access(|$m:ident| $g:expr, $($rest:tt)*)) => {{
        let $m = $s;
        Some($g)
    }};
    (@get_any $s:expr, ($k:expr), access(|$m:ident, $i:ident| $g:expr, $($rest:tt)*)) => {{
        let ($m, $i) = ($s, $k);
        Some($g)
    }};
    (@get_any $s:expr, $k:tt, get($($rest:tt)*)) => {{
        // Outputs and locals have no start value.
        None::<f64>
    }};

    // Typed getters: `Option<T>`, `None` when the entry has another type.
    (@get Real Real $($rest:tt)*) => { $crate::__var_access!(@get_typed $($rest)*) };
    (@get Integer Integer $($rest:tt)*) => { $crate::__var_access!(@get_typed $($rest)*) };
    (@get Boolean Boolean $($rest:tt)*) => { $crate::__var_access!(@get_typed $($rest)*) };
    (@get String String $($rest:tt)*) => { $crate::__var_access!(@get_typed $($rest)*) };
    (@get $want:ident $ty:ident $($rest:tt)*) => { None };

    (@get_typed $s:expr, (), field(|$m:ident| $place:expr)) => {{
        let $m = $s;
        Some($crate::variables::FieldValue::to_fmi(&$place))
    }};
    (@get_typed $s:expr, ($k:expr), field(|$m:ident, $i:ident| $place:expr)) => {{
        let ($m, $i) = ($s, $k);
        Some($crate::variables::FieldValue::to_fmi(&$place))
    }};
    (@get_typed $s:expr, (), get(|$m:ident| $g:expr)) => {{
        let $m = $s;
        Some($g)
    }};
    (@get_typed $s:expr, ($k:expr), get(|$m:ident, $i:ident| $g:expr)) => {{
        let ($m, $i) = ($s, $k);
        Some($g)
    }};
    (@get_typed $s:expr, (), access(|$m:ident| $g:expr, $($rest:tt)*)) => {{
        let $m = $s;
        Some($g)
    }};
    (@get_typed $s:expr, ($k:expr), access(|$m:ident, $i:ident| $g:expr, $($rest:tt)*)) => {{
        let ($m, $i) = ($s, $k);
        Some($g)
    }};

    // Typed setters: `Option<Result<(), ModelError>>`.
    (@set Real Real $($rest:tt)*) => { $crate::__var_access!(@set_typed $($rest)*) };
    (@set Integer Integer $($rest:tt)*) => { $crate::__var_access!(@set_typed $($rest)*) };
    (@set Boolean Boolean $($rest:tt)*) => { $crate::__var_access!(@set_typed $($rest)*) };
    (@set String String $($rest:tt)*) => { $crate::__var_access!(@set_typed $($rest)*) };
    (@set $want:ident $ty:ident $($rest:tt)*) => { None };

    (@set_typed $s:expr, (), $v:expr, field(|$m:ident| $place:expr)) => {{
        let $m = $s;
        Some($crate::variables::FieldValue::from_fmi($v).map(|x| $place = x))
    }};
    (@set_typed $s:expr, ($k:expr), $v:expr, field(|$m:ident, $i:ident| $place:expr)) => {{
        let ($m, $i) = ($s, $k);
        Some($crate::variables::FieldValue::from_fmi($v).map(|x| $place = x))
    }};
    (@set_typed $s:expr, $k:tt, $v:expr, get($($rest:tt)*)) => { None };
    (@set_typed $s:expr, (), $v:expr, access(|$gm:ident| $g:expr, |$m:ident, $x:ident| $set:expr)) => {{
        let ($m, $x) = ($s, $v);
        Some($set)
    }};
    (@set_typed $s:expr, ($k:expr), $v:expr,
        access(|$gm:ident, $gi:ident| $g:expr, |$m:ident, $i:ident, $x:ident| $set:expr)) => {{
        let ($m, $i, $x) = ($s, $k, $v);
        Some($set)
    }};
}
