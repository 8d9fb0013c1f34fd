//! FMU state get/set/free, refused when the table says so; unsupported serialisation and derivatives.

use crate::harness::*;
use crate::*;

#[test]
fn fmu_state_round_trip() {
    let fmu = Fmu::new("state");
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real(&[U], &[1.0]), fmi2OK);
    fmu.run(0.0, 0.1, 10);
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: live instance, valid slot.
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut s) }, fmi2OK);
    assert!(!s.is_null());
    let ahead = fmu.run(1.0, 0.1, 10);
    assert_eq!(fmu.set_real(&[U], &[-7.0]), fmi2OK);
    // SAFETY: a state from this instance.
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, s) }, fmi2OK);
    assert_eq!(fmu.real(U), 1.0);
    assert_eq!(fmu.integer(STEPS), 10);
    assert_eq!(fmu.last_successful_time().1, 1.0);
    assert_eq!(fmu.run(1.0, 0.1, 10), ahead);
    // Overwriting a state in place keeps the pointer.
    let before = s;
    // SAFETY: `s` was returned by this instance.
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut s) }, fmi2OK);
    assert_eq!(s, before);
    // Restore into the error state's opposite: state captured in stepComplete revives after error.
    assert_eq!(fmu.set_real(&[FAIL_AT], &[0.0]), fmi2OK);
    assert_eq!(fmu.step(2.0, 0.1), fmi2Error);
    assert_eq!(fmu.set_real(&[FAIL_AT], &[1e9]), fmi2Error, "error state");
    // SAFETY: a state from this instance.
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, s) }, fmi2OK);
    assert_eq!(fmu.step(2.0, 0.1), fmi2OK);
    // Foreign pointers are rejected, NULL is rejected, free sets NULL.
    let mut bogus = 0u64;
    // SAFETY: the runtime never dereferences a state it did not create.
    unsafe {
        assert_eq!(
            fmi2SetFMUstate(fmu.c, ptr::from_mut(&mut bogus).cast()),
            fmi2Error
        );
        assert_eq!(fmi2SetFMUstate(fmu.c, ptr::null_mut()), fmi2Error);
        let mut b: fmi2FMUstate = ptr::from_mut(&mut bogus).cast();
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut b), fmi2Error);
        assert_eq!(fmi2GetFMUstate(fmu.c, ptr::null_mut()), fmi2Error);
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut s), fmi2OK);
        assert!(s.is_null());
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut s), fmi2OK, "NULL state: no-op");
        assert_eq!(fmi2SetFMUstate(fmu.c, before), fmi2Error, "freed");
        // A state not freed by the master is freed with the instance.
        let mut leak: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(fmu.c, &mut leak), fmi2OK);
    }
    assert!(fmu.log.contains("was not created by this instance"));
}

#[test]
fn serialization_and_derivatives_are_unsupported() {
    let fmu = Fmu::new("unsup");
    let mut size = 0usize;
    let mut st: fmi2FMUstate = ptr::null_mut();
    let mut r = [0.0];
    // SAFETY: live instance; the unsupported functions read none of their arguments.
    unsafe {
        assert_eq!(fmi2SerializedFMUstateSize(fmu.c, st, &mut size), fmi2Error);
        assert_eq!(
            fmi2SerializeFMUstate(fmu.c, st, ptr::null_mut(), 0),
            fmi2Error
        );
        assert_eq!(
            fmi2DeSerializeFMUstate(fmu.c, ptr::null(), 0, &mut st),
            fmi2Error
        );
        assert_eq!(
            fmi2GetDirectionalDerivative(fmu.c, &Y, 1, &U, 1, r.as_ptr(), r.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2SetRealInputDerivatives(fmu.c, &U, 1, &1, r.as_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.c, &Y, 1, &1, r.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(fmi2CancelStep(fmu.c), fmi2Error);
    }
    for f in [
        "fmi2SerializedFMUstateSize: not supported",
        "fmi2SerializeFMUstate: not supported",
        "fmi2DeSerializeFMUstate: not supported",
        "fmi2GetDirectionalDerivative: not supported",
        "fmi2SetRealInputDerivatives: not supported",
        "fmi2GetRealOutputDerivatives: not supported",
        "fmi2CancelStep: not supported",
    ] {
        assert!(fmu.log.contains(f), "{f}");
    }
    // The instance is still fine.
    fmu.init(0.0, None);
    assert_eq!(fmu.step(0.0, 1.0), fmi2OK);
}

/// A model whose table says `canGetAndSetFMUstate = false`, driven through the generic
/// runtime functions directly (no second `export_fmu!` in this binary).
#[derive(Clone)]
struct NoState(Lag);

impl CoSimModel for NoState {
    fn variables(r: Option<&Path>) -> Result<VarTable, ModelError> {
        Ok(VarTable {
            can_get_and_set_fmu_state: false,
            ..Lag::variables(r)?
        })
    }
    fn instantiate(r: Option<&Path>, t: &VarTable) -> Result<Self, ModelError> {
        Lag::instantiate(r, t).map(NoState)
    }
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        self.0.set_real(vr, v)
    }
    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        self.0.get_real(vr)
    }
    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        self.0.exit_initialization(log)
    }
    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        self.0.do_step(t, h, log)
    }
}

#[test]
fn fmu_state_refused_when_the_table_says_so() {
    use fmi2_export::runtime as rt;
    let log = Messages::default();
    let g = CString::new(fmi2::guid_of(&NoState::variables(None).unwrap())).unwrap();
    let cb = fmi2CallbackFunctions {
        logger: variadic_logger(),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::from_ref(&log).cast_mut().cast(),
    };
    // SAFETY: valid strings and callbacks; `log` outlives the instance.
    unsafe {
        let c = rt::instantiate::<NoState>(
            c"ns".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        let mut s: fmi2FMUstate = ptr::null_mut();
        assert_eq!(rt::get_fmu_state::<NoState>(c, &mut s), fmi2Error);
        assert!(s.is_null());
        assert_eq!(rt::set_fmu_state::<NoState>(c, s), fmi2Error);
        assert_eq!(rt::free_fmu_state::<NoState>(c, &mut s), fmi2Error);
        // The default Integer accessors of the trait report "unsupported" as a model error.
        let mut i = 0;
        assert_eq!(rt::get_integer::<NoState>(c, &STEPS, 1, &mut i), fmi2Error);
        rt::free_instance::<NoState>(c);
    }
    assert!(log.contains(
        "3|logStatusError|ns|fmi2GetFMUstate: not supported (canGetAndSetFMUstate is false)"
    ));
    assert!(log.contains("get_integer is not supported by this model"));
}
