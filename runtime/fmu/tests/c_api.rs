//! The C API called as an importer calls it: instantiation by token, the mode transitions, the
//! derivatives against the runtime's forward dynamics, and errors reported to the logger.

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use occupant_fmu::api::*;
use occupant_fmu::instantiation_token;
use occupant_runtime::{forward_dynamics, System, Workspace};

/// The messages the FMU logged, with their status.
static LOG: Mutex<Vec<(Status, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn logger(
    _environment: *mut c_void,
    status: Status,
    _category: *const c_char,
    message: *const c_char,
) {
    let text = CStr::from_ptr(message).to_string_lossy().into_owned();
    LOG.lock().unwrap().push((status, text));
}

fn logged_containing(needle: &str) -> bool {
    LOG.lock().unwrap().iter().any(|(_, m)| m.contains(needle))
}

unsafe fn instantiate(token: &str, name: &str) -> *mut c_void {
    let token = CString::new(token).unwrap();
    let name = CString::new(name).unwrap();
    fmi3InstantiateModelExchange(
        name.as_ptr(),
        token.as_ptr(),
        std::ptr::null(),
        false,
        false,
        std::ptr::null_mut(),
        Some(logger),
    )
}

#[test]
fn an_unknown_token_is_refused_with_a_message() {
    let instance = unsafe { instantiate("{occupant:design:0000}", "stale") };
    assert!(instance.is_null());
    assert!(logged_containing(
        "stale: instantiation token {occupant:design:0000} matches no model"
    ));
}

#[test]
fn derivatives_are_the_forward_dynamics_and_modes_are_enforced() {
    let model = occupant_generated::model("cart_pole").unwrap();
    let info = model.info();
    let nq = info.nq();
    unsafe {
        let instance = instantiate(&instantiation_token(info), "cart");
        assert!(!instance.is_null());
        // Not yet in Continuous-Time Mode.
        assert_eq!(fmi3SetTime(instance, 0.5), Status::Error);
        assert!(logged_containing(
            "cart: fmi3SetTime cannot be called in the instantiated state"
        ));

        assert_eq!(
            fmi3EnterInitializationMode(instance, false, 0.0, 0.0, false, 0.0),
            Status::Ok
        );
        assert_eq!(fmi3ExitInitializationMode(instance), Status::Ok);
        assert_eq!(fmi3EnterContinuousTimeMode(instance), Status::Ok);

        let mut n = 0;
        assert_eq!(
            fmi3GetNumberOfContinuousStates(instance, &mut n),
            Status::Ok
        );
        assert_eq!(n, 2 * nq);
        let x: Vec<f64> = (0..n).map(|i| 0.3 - 0.1 * i as f64).collect();
        assert_eq!(fmi3SetContinuousStates(instance, x.as_ptr(), n), Status::Ok);
        // The first input (value reference 1 + 4 nq) to 2.
        let input_vr = (1 + 4 * nq) as u32;
        assert_eq!(fmi3SetFloat64(instance, &input_vr, 1, &2.0, 1), Status::Ok);
        let mut dx = vec![0.0; n];
        assert_eq!(
            fmi3GetContinuousStateDerivatives(instance, dx.as_mut_ptr(), n),
            Status::Ok
        );

        let system = System::new(model);
        let mut ws = Workspace::new(info);
        let mut u = vec![0.0; info.nu()];
        u[0] = 2.0;
        let mut qdd = vec![0.0; nq];
        forward_dynamics(&system, &mut ws, 0.0, &x[..nq], &x[nq..], &u, &mut qdd).unwrap();
        assert_eq!(&dx[..nq], &x[nq..]);
        assert_eq!(&dx[nq..], &qdd[..]);

        // A derivative cannot be set; the wrong count of values is refused.
        let derivative_vr = (1 + 2 * nq) as u32;
        assert_eq!(
            fmi3SetFloat64(instance, &derivative_vr, 1, &1.0, 1),
            Status::Error
        );
        assert!(logged_containing("cannot be set"));
        assert_eq!(
            fmi3GetContinuousStateDerivatives(instance, dx.as_mut_ptr(), n - 1),
            Status::Error
        );
        assert_eq!(fmi3Terminate(instance), Status::Ok);
        fmi3FreeInstance(instance);
    }
}
