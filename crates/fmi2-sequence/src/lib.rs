//! A sequence of FMI 2.0 Co-Simulation calls, chosen and parameterised by arbitrary bytes, on
//! one FMU's exported C functions.
//!
//! The bytes pick every call and every argument: instance names, GUIDs and resource locations
//! (right, wrong, empty, NULL), experiment times and tolerances (NaN and infinities included),
//! value references (the FMU's own, of any type, or arbitrary), values of every type, strings
//! that are not UTF-8, step sizes from 1e-9 s to 1e300 s, states saved, restored, serialised,
//! mangled and deserialised, status queries of every kind, in any order, including calls that the
//! FMI 2.0 state machine forbids. The driver keeps to the memory contract itself: every array
//! pointer it passes is NULL with a count of 0 or valid for the count, and it frees what it owns.
//! It deliberately breaks the rest of the contract (NULL or empty instance names, NULL callbacks,
//! NULL strings in `fmi2SetString`), which our FMUs harden against: a conforming FMU of another
//! exporter might crash on those without a bug. What our FMUs must do is return a status (or
//! NULL) without crashing, hanging or unwinding.

/// The plant FMU's committed model description.
pub const PLANT_MD: &str = include_str!("../../../modelDescription/plant.xml");
/// The controller FMU's committed model description.
pub const CONTROLLER_MD: &str = include_str!("../../../modelDescription/controller.xml");
/// The farm controller FMU's committed model description.
pub const FARM_CONTROLLER_MD: &str = include_str!("../../../modelDescription/farm_controller.xml");

use fmi2::abi::{
    fmi2Boolean, fmi2Byte, fmi2Component, fmi2FMUstate, fmi2Integer, fmi2Real, fmi2Status,
    fmi2String, fmi2ValueReference,
};
use fmi2_host::{Functions, ModelDescription, VariableType};
use std::ffi::{CString, c_char};
use std::ptr::{null, null_mut};

/// What the driver knows of the FMU: its GUID and its value references by type.
#[derive(Debug, Clone)]
pub struct Described {
    guid: CString,
    real: Vec<u32>,
    integer: Vec<u32>,
    boolean: Vec<u32>,
    string: Vec<u32>,
}

impl Described {
    /// From a model description's text.
    ///
    /// # Panics
    /// If the text is not a valid FMI 2.0 model description (the driver is given our own).
    pub fn from_xml(xml: &str) -> Self {
        let md: ModelDescription = fmi2_host::md::parse(xml).expect("a valid model description");
        // File-name parameters (the plant's `wind.file`, `snapshot.file`) are left out: set to
        // fuzzed bytes they would make the FMU read or write any path (the first plant campaign
        // wrote a 2 MB snapshot to a file it named `F`).
        let of = |f: fn(&VariableType) -> bool| {
            md.model_variables
                .iter()
                .filter(|v| f(&v.ty) && !v.name.ends_with(".file"))
                .map(|v| v.value_reference)
                .collect::<Vec<u32>>()
        };
        Described {
            guid: CString::new(md.guid.clone()).expect("no NUL in the GUID"),
            real: of(|t| matches!(t, VariableType::Real { .. })),
            integer: of(|t| {
                matches!(
                    t,
                    VariableType::Integer { .. } | VariableType::Enumeration { .. }
                )
            }),
            boolean: of(|t| matches!(t, VariableType::Boolean { .. })),
            string: of(|t| matches!(t, VariableType::String { .. })),
        }
    }
}

/// Reads the fuzzer's bytes; past the end every read is zero, so any input is a whole program.
struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
}

impl Bytes<'_> {
    fn done(&self) -> bool {
        self.at >= self.data.len()
    }
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }
    fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    /// A real: usually a plain value, sometimes any bit pattern (NaN, infinities, subnormals).
    fn real(&mut self) -> f64 {
        match self.u8() % 8 {
            0 => f64::from_bits(self.u64()),
            1 => f64::NAN,
            2 => f64::INFINITY * if self.bool() { 1.0 } else { -1.0 },
            3 => 0.0,
            4 => 1.0,
            _ => f64::from(self.u32() as i32) / 1000.0,
        }
    }
    /// A time \[s]: from a nanosecond to 1e300 s, negative, or any bits.
    fn time(&mut self) -> f64 {
        const TIMES: [f64; 10] = [1.0, 0.5, 0.1, 1e-3, 1e-9, 5.0, 60.0, 3600.0, 1e7, 1e300];
        match self.u8() % 4 {
            0 => TIMES[usize::from(self.u8()) % TIMES.len()],
            1 => -TIMES[usize::from(self.u8()) % TIMES.len()],
            2 => f64::from(self.u8()),
            _ => self.real(),
        }
    }
    /// A step size \[s]: valid ones up to a minute (longer valid steps only cost time: the FMUs'
    /// own tests cover their limits, 86 400 s and 3600 samples), and ones the FMUs must refuse
    /// (zero, negative, NaN, infinite, beyond their limits).
    fn step(&mut self) -> f64 {
        const STEPS: [f64; 12] = [
            1.0,
            0.5,
            0.1,
            1e-3,
            1e-9,
            5.0,
            60.0,
            0.0,
            -1.0,
            f64::NAN,
            1e7,
            1e300,
        ];
        match self.u8() % 4 {
            0 | 1 => STEPS[usize::from(self.u8()) % STEPS.len()],
            2 => f64::from(self.u8() % 61),
            _ => {
                let x = self.real();
                if x.abs() > 60.0 && x.abs() < 1e6 {
                    x.signum() * 60.0
                } else {
                    x
                }
            }
        }
    }
    /// Bytes for a C string (no interior NUL; maybe not UTF-8).
    fn text(&mut self) -> CString {
        let n = usize::from(self.u8() % 24);
        let bytes: Vec<u8> = (0..n).map(|_| self.u8().max(1)).collect();
        CString::new(bytes).expect("no NUL")
    }
}

/// How many `fmi2DoStep` calls a sequence makes at most.
const MAX_DO_STEPS: usize = 6;

/// The most simulated time the valid steps of one sequence add up to \[s].
const MAX_SIMULATED: f64 = 30.0;

/// The longest step either FMU accepts \[s] (the plant's limit; the controller's, 3600 samples,
/// is shorter at its 1 s sample time).
const MAX_ACCEPTED_STEP: f64 = 86_400.0;

/// How many FMU states the driver holds at most.
const MAX_STATES: usize = 4;

/// Runs the call sequence encoded by `data` on the FMU whose functions are `f`.
///
/// # Safety
/// `f` must be the FMI 2.0 functions of an FMU described by `d` (with the C signatures of the
/// standard), valid for the whole call.
pub unsafe fn fmi_sequence(f: &Functions, d: &Described, data: &[u8]) {
    let mut b = Bytes { data, at: 0 };
    let callbacks = fmi2_host::silent_callbacks();
    let mut no_logger = callbacks;
    no_logger.logger = None;
    let mut c: fmi2Component = null_mut();
    let mut states: Vec<fmi2FMUstate> = Vec::new();
    let mut blob: Vec<u8> = Vec::new();
    let mut time = 0.0;
    // Names, GUIDs and resource locations must outlive the instance (the FMU may keep them).
    let mut keep: Vec<CString> = Vec::new();
    let mut steps = 0;
    // Steps cost most (a controller step solves its QP): a few per sequence reach every state.
    let mut do_steps = 0;
    let mut simulated = 0.0;
    while !b.done() && steps < 64 {
        steps += 1;
        let op = b.u8() % 30;
        let started = trace().then(|| {
            eprintln!("fmi2-sequence: op {op} at byte {}", b.at);
            std::time::Instant::now()
        });
        // SAFETY: for every call below, `c` is NULL or the live instance returned by
        // `instantiate` and not yet freed; every array pointer is NULL with a zero count or
        // points to a buffer of at least the count passed; strings are NUL-terminated and kept
        // alive in `keep` or on the stack for the call; states are ones the FMU returned for
        // this instance and not yet freed.
        unsafe {
            match op {
                0 if c.is_null() => {
                    let name = match b.u8() % 3 {
                        0 => c"fuzz".to_owned(),
                        1 => b.text(),
                        _ => CString::default(),
                    };
                    let guid = match b.u8() % 4 {
                        0 | 1 => d.guid.clone(),
                        2 => b.text(),
                        _ => c"{00000000-0000-0000-0000-000000000000}".to_owned(),
                    };
                    let location = match b.u8() % 4 {
                        0 => c"file:///nonexistent-fuzz-resources".to_owned(),
                        1 => b.text(),
                        2 => c"file:///tmp".to_owned(),
                        _ => CString::default(),
                    };
                    let null_name = b.u8().is_multiple_of(8);
                    let null_guid = b.u8().is_multiple_of(8);
                    let null_location = b.bool();
                    let which = b.u8() % 8;
                    let functions: *const fmi2::abi::fmi2CallbackFunctions = match which {
                        0 => null(),
                        1 => &no_logger,
                        _ => &callbacks,
                    };
                    let fmu_type = if b.u8().is_multiple_of(8) { 0 } else { 1 };
                    keep.extend([name, guid, location]);
                    let [name, guid, location] = &keep[keep.len() - 3..] else {
                        unreachable!()
                    };
                    c = (f.instantiate)(
                        if null_name { null() } else { name.as_ptr() },
                        fmu_type,
                        if null_guid { null() } else { guid.as_ptr() },
                        if null_location {
                            null()
                        } else {
                            location.as_ptr()
                        },
                        functions,
                        fmi2Boolean::from(b.bool()),
                        fmi2Boolean::from(b.bool()),
                    );
                    time = 0.0;
                }
                0 => {}
                1 => {
                    free_all(f, &mut c, &mut states);
                }
                _ if c.is_null() => {}
                2 => {
                    time = b.time();
                    (f.setup_experiment)(
                        c,
                        fmi2Boolean::from(b.bool()),
                        b.real(),
                        time,
                        fmi2Boolean::from(b.bool()),
                        b.time(),
                    );
                }
                3 => {
                    (f.enter_initialization_mode)(c);
                }
                4 => {
                    (f.exit_initialization_mode)(c);
                }
                5 => {
                    (f.terminate)(c);
                }
                6 => {
                    (f.reset)(c);
                }
                7 => {
                    let vrs = refs(&mut b, &d.real);
                    let values: Vec<f64> = (0..vrs.len()).map(|_| b.real()).collect();
                    (f.set_real)(c, ptr(&vrs), vrs.len(), ptr(&values));
                }
                8 => {
                    let vrs = refs(&mut b, &d.integer);
                    let values: Vec<fmi2Integer> = (0..vrs.len()).map(|_| b.u32() as i32).collect();
                    (f.set_integer)(c, ptr(&vrs), vrs.len(), ptr(&values));
                }
                9 => {
                    let vrs = refs(&mut b, &d.boolean);
                    let values: Vec<fmi2Boolean> = (0..vrs.len())
                        .map(|_| if b.bool() { 1 } else { b.u32() as i32 })
                        .collect();
                    (f.set_boolean)(c, ptr(&vrs), vrs.len(), ptr(&values));
                }
                10 => {
                    let vrs = refs(&mut b, &d.string);
                    let texts: Vec<CString> = (0..vrs.len()).map(|_| b.text()).collect();
                    let values: Vec<fmi2String> = texts
                        .iter()
                        .map(|t| {
                            if b.u8().is_multiple_of(8) {
                                null()
                            } else {
                                t.as_ptr()
                            }
                        })
                        .collect();
                    (f.set_string)(c, ptr(&vrs), vrs.len(), ptr(&values));
                }
                11 => {
                    let vrs = refs(&mut b, &d.real);
                    let mut out = vec![0.0; vrs.len()];
                    (f.get_real)(c, ptr(&vrs), vrs.len(), out.as_mut_ptr());
                }
                12 => {
                    let vrs = refs(&mut b, &d.integer);
                    let mut out = vec![0; vrs.len()];
                    (f.get_integer)(c, ptr(&vrs), vrs.len(), out.as_mut_ptr());
                }
                13 => {
                    let vrs = refs(&mut b, &d.boolean);
                    let mut out = vec![0; vrs.len()];
                    (f.get_boolean)(c, ptr(&vrs), vrs.len(), out.as_mut_ptr());
                }
                14 => {
                    let vrs = refs(&mut b, &d.string);
                    let mut out: Vec<fmi2String> = vec![null(); vrs.len()];
                    if (f.get_string)(c, ptr(&vrs), vrs.len(), out.as_mut_ptr()) <= 1 {
                        // The strings stay valid until the next call: read them now.
                        for s in out.iter().filter(|s| !s.is_null()) {
                            let _ = std::ffi::CStr::from_ptr(*s).to_bytes().len();
                        }
                    }
                }
                15 if do_steps < MAX_DO_STEPS => {
                    do_steps += 1;
                    let h = b.step();
                    // Steps within the FMUs' limits cost a controller sample (a QP) per
                    // second: a budget keeps every input fast, so a slow one is a finding.
                    // Longer ones go through: the FMUs must refuse them at once.
                    if h > 0.0 && h <= MAX_ACCEPTED_STEP {
                        if simulated + h > MAX_SIMULATED {
                            continue;
                        }
                        simulated += h;
                    }
                    let at = if b.u8().is_multiple_of(4) {
                        b.time()
                    } else {
                        time
                    };
                    let status = (f.do_step)(c, at, h, fmi2Boolean::from(b.bool()));
                    if status == fmi2::abi::fmi2OK {
                        time = at + h;
                    }
                }
                16 => {
                    let mut s: fmi2Status = 0;
                    (f.get_status)(c, kind(&mut b), &mut s);
                }
                17 => {
                    let mut x = 0.0;
                    (f.get_real_status)(c, kind(&mut b), &mut x);
                }
                18 => {
                    let mut x: fmi2Integer = 0;
                    (f.get_integer_status)(c, kind(&mut b), &mut x);
                }
                19 => {
                    let mut x: fmi2Boolean = 0;
                    (f.get_boolean_status)(c, kind(&mut b), &mut x);
                }
                20 => {
                    let mut x: fmi2String = null();
                    (f.get_string_status)(c, kind(&mut b), &mut x);
                }
                21 if states.len() < MAX_STATES => {
                    let mut s: fmi2FMUstate = null_mut();
                    if (f.get_fmu_state)(c, &mut s) <= 1 && !s.is_null() {
                        states.push(s);
                    }
                }
                22 => {
                    let s = pick(&mut b, &states);
                    (f.set_fmu_state)(c, s);
                }
                23 if !states.is_empty() => {
                    let k = usize::from(b.u8()) % states.len();
                    let mut s = states.swap_remove(k);
                    (f.free_fmu_state)(c, &mut s);
                }
                24 => {
                    let s = pick(&mut b, &states);
                    let mut size = 0usize;
                    if (f.serialized_fmu_state_size)(c, s, &mut size) <= 1 && size < (64 << 20) {
                        let mut buf = vec![0u8; size];
                        let give = if b.u8().is_multiple_of(8) {
                            size / 2
                        } else {
                            size
                        };
                        if (f.serialize_fmu_state)(c, s, buf.as_mut_ptr().cast::<fmi2Byte>(), give)
                            <= 1
                        {
                            blob = buf;
                        }
                    }
                }
                25 if states.len() < MAX_STATES => {
                    let mut bytes = blob.clone();
                    // Mangle a few bytes (or cut the blob) before reading it back.
                    for _ in 0..b.u8() % 4 {
                        if !bytes.is_empty() {
                            let i = b.u32() as usize % bytes.len();
                            bytes[i] ^= b.u8();
                        }
                    }
                    if b.u8().is_multiple_of(8) {
                        bytes.truncate(b.u32() as usize % (bytes.len() + 1));
                    }
                    let mut s: fmi2FMUstate = null_mut();
                    let p = if bytes.is_empty() {
                        null()
                    } else {
                        bytes.as_ptr().cast::<fmi2Byte>()
                    };
                    if (f.de_serialize_fmu_state)(c, p, bytes.len(), &mut s) <= 1 && !s.is_null() {
                        states.push(s);
                    }
                }
                26 => {
                    let texts: Vec<CString> = (0..b.u8() % 4)
                        .map(|_| match b.u8() % 3 {
                            0 => c"logAll".to_owned(),
                            1 => c"logStatusError".to_owned(),
                            _ => b.text(),
                        })
                        .collect();
                    let cats: Vec<*const c_char> = texts.iter().map(|t| t.as_ptr()).collect();
                    (f.set_debug_logging)(c, fmi2Boolean::from(b.bool()), cats.len(), ptr(&cats));
                }
                27 => {
                    let unknown = refs(&mut b, &d.real);
                    let known = refs(&mut b, &d.real);
                    let seed: Vec<f64> = (0..known.len()).map(|_| b.real()).collect();
                    let mut out = vec![0.0; unknown.len()];
                    (f.get_directional_derivative)(
                        c,
                        ptr(&unknown),
                        unknown.len(),
                        ptr(&known),
                        known.len(),
                        ptr(&seed),
                        out.as_mut_ptr(),
                    );
                }
                28 => {
                    let vrs = refs(&mut b, &d.real);
                    let orders: Vec<fmi2Integer> =
                        (0..vrs.len()).map(|_| i32::from(b.u8()) - 1).collect();
                    let mut values: Vec<fmi2Real> = (0..vrs.len()).map(|_| b.real()).collect();
                    if b.bool() {
                        (f.set_real_input_derivatives)(
                            c,
                            ptr(&vrs),
                            vrs.len(),
                            ptr(&orders),
                            ptr(&values),
                        );
                    } else {
                        (f.get_real_output_derivatives)(
                            c,
                            ptr(&vrs),
                            vrs.len(),
                            ptr(&orders),
                            values.as_mut_ptr(),
                        );
                    }
                }
                _ => {
                    (f.cancel_step)(c);
                    let _ = ((f.get_types_platform)(), (f.get_version)());
                }
            }
        }
        if let Some(t) = started {
            eprintln!(
                "fmi2-sequence: op {op} took {:.3} s",
                t.elapsed().as_secs_f64()
            );
        }
    }
    // SAFETY: as above; this frees the states and the instance the driver owns.
    unsafe { free_all(f, &mut c, &mut states) };
}

/// `FMI2_SEQUENCE_TRACE=1`: print each call's duration (to triage a slow input).
fn trace() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("FMI2_SEQUENCE_TRACE").is_some())
}

/// Frees the held states, then the instance.
///
/// # Safety
/// As [`fmi_sequence`]: `c` is NULL or live, `states` are its own.
unsafe fn free_all(f: &Functions, c: &mut fmi2Component, states: &mut Vec<fmi2FMUstate>) {
    if c.is_null() {
        return;
    }
    for mut s in states.drain(..) {
        // SAFETY: the caller's contract.
        unsafe { (f.free_fmu_state)(*c, &mut s) };
    }
    // SAFETY: the caller's contract; `c` is not used after this.
    unsafe { (f.free_instance)(*c) };
    *c = null_mut();
}

/// A state the driver holds, or NULL.
fn pick(b: &mut Bytes<'_>, states: &[fmi2FMUstate]) -> fmi2FMUstate {
    let k = usize::from(b.u8());
    if states.is_empty() || k.is_multiple_of(5) {
        null_mut()
    } else {
        states[k % states.len()]
    }
}

/// A status kind: one of the four, or any integer.
fn kind(b: &mut Bytes<'_>) -> fmi2::abi::fmi2StatusKind {
    match b.u8() % 6 {
        5 => b.u32() as i32,
        k => i32::from(k % 4),
    }
}

/// Up to 8 value references: the FMU's own of the wanted type, of another type, or any.
fn refs(b: &mut Bytes<'_>, own: &[u32]) -> Vec<fmi2ValueReference> {
    let n = usize::from(b.u8() % 9);
    (0..n)
        .map(|_| match b.u8() % 8 {
            0 => b.u32(),
            1 => u32::from(b.u8()),
            _ if own.is_empty() => b.u32(),
            _ => own[b.u32() as usize % own.len()],
        })
        .collect()
}

/// NULL for an empty slice (the FMU must not read it), else its pointer.
fn ptr<T>(v: &[T]) -> *const T {
    if v.is_empty() { null() } else { v.as_ptr() }
}

/// Checks that `f` are the functions of the FMU `d` describes: an instance with its GUID and no
/// resources is made and freed (a fuzzer linked to the wrong crate would otherwise fuzz nothing).
///
/// # Safety
/// As [`fmi_sequence`].
///
/// # Panics
/// If the FMU refuses its own GUID.
pub unsafe fn assert_instantiates(f: &Functions, d: &Described) {
    let callbacks = fmi2_host::silent_callbacks();
    // SAFETY: valid NUL-terminated strings and callbacks that outlive the instance, which is
    // freed before they are.
    unsafe {
        let c = (f.instantiate)(
            c"check".as_ptr(),
            1,
            d.guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert!(
            !c.is_null(),
            "the FMU refuses its own GUID: wrong functions linked?"
        );
        (f.free_instance)(c);
    }
}
