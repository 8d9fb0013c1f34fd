use super::*;

#[test]
fn static_strings() {
    // SAFETY: both are static NUL-terminated literals.
    let (p, v) = unsafe {
        (
            CStr::from_ptr(get_types_platform()),
            CStr::from_ptr(get_version()),
        )
    };
    assert_eq!(p.to_str().unwrap(), "default");
    assert_eq!(v.to_str().unwrap(), "2.0");
}

#[test]
fn array_checks() {
    assert!(array_ok::<f64>(std::ptr::null(), 0));
    assert!(!array_ok::<f64>(std::ptr::null(), 1));
    let x = [1.0f64, 2.0];
    assert!(array_ok(x.as_ptr(), 2));
    assert!(!array_ok(x.as_ptr(), usize::MAX));
    // SAFETY: a valid two-element array.
    assert_eq!(unsafe { in_slice(x.as_ptr(), 2) }, Some(&x[..]));
    let misaligned = x.as_ptr().cast::<u8>().wrapping_add(1).cast::<f64>();
    assert!(!array_ok(misaligned, 1));
}

#[test]
fn panic_payloads() {
    let r = catch_unwind(|| panic!("boom {}", 1)).unwrap_err();
    assert_eq!(payload_text(&*r), "boom 1");
    let r = catch_unwind(|| std::panic::panic_any(7u8)).unwrap_err();
    assert_eq!(payload_text(&*r), "non-string panic payload");
}
