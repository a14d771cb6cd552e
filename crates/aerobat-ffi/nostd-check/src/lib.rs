//! A `#![no_std]` static library over aerobat's control stack (aerobat-so3, aerobat-core and
//! aerobat-control without their `std` feature), exporting C functions that fly the
//! moving-frame laws one evaluation at a time. `cargo xtask verify` builds it and links it into
//! `check.c` with the system C compiler: a std anywhere in the dependency graph fails the build
//! (two panic handlers), and with the `panic-unreachable` feature the panic handler calls a
//! symbol no one defines, so the link fails if any panic is still reachable from the exported
//! functions.

#![no_std]

use aerobat_control::{
    DynamicFeedback, DynamicGains, Estimator, EstimatorKind, IntegralDynamicFeedback,
    IntegralDynamicGains, IntegralQuasiStaticFeedback, IntegralQuasiStaticGains, Pole,
    QuasiStaticFeedback, QuasiStaticGains,
};
use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState};
use nalgebra::{Rotation3, Vector3};

#[cfg(feature = "panic-unreachable")]
unsafe extern "C" {
    /// Defined nowhere: referenced only if a panic survives optimization.
    fn aerobat_nostd_check_panic_is_reachable() -> !;
}

#[panic_handler]
fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
    #[cfg(feature = "panic-unreachable")]
    // SAFETY: never defined, so never called: a reference to it fails the link.
    unsafe {
        aerobat_nostd_check_panic_is_reachable()
    }
    #[cfg(not(feature = "panic-unreachable"))]
    loop {}
}

/// One evaluation of `law` at a tilted, moving state against a climbing reference: the thrust
/// (N), or NaN if the law reports an error.
fn evaluate<C: Controller>(law: &C) -> f64 {
    let gravity = Vector3::new(0.0, 0.0, -9.81);
    let mut r = ReferenceSample::hover(0.0, Vector3::new(1.0, -0.5, 2.0), 0.3, gravity);
    r.position_derivatives[1] = Vector3::new(0.2, 0.1, 0.3);
    r.position_derivatives[2] = Vector3::new(0.05, -0.02, 0.1);
    let x = RigidBodyState::new(
        Vector3::new(1.1, -0.4, 1.9),
        Vector3::new(0.1, 0.0, 0.2),
        Rotation3::from_euler_angles(0.05, -0.04, 0.2),
        Vector3::new(0.01, -0.02, 0.03),
    );
    let z = law.initial_state(0.0, &x, &r);
    match law.evaluate(0.0, &x, &z, &r) {
        Ok(out) => {
            let z1 = law.advance_held(&z, &out, 0.002);
            match law.evaluate(0.002, &x, &z1, &r) {
                Ok(out) => out.wrench.thrust,
                Err(_) => f64::NAN,
            }
        }
        Err(_) => f64::NAN,
    }
}

/// The thrust (N) of each moving-frame law (dynamic, quasi-static, and both with integral
/// action and the thrust-scale estimator) after one held update, written to `thrust[0..4]`;
/// returns 0, or −1 if the vehicle or the poles are rejected.
///
/// # Safety
/// `thrust` points to 4 writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aerobat_nostd_check_thrust(pole: f64, thrust: *mut f64) -> i32 {
    let Ok(params) = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009]) else {
        return -1;
    };
    let p = Pole::Real(pole);
    let (Ok(dynamic), Ok(quasi_static), Ok(integral_dynamic), Ok(integral_quasi_static)) = (
        DynamicGains::from_poles(&[p; 4], &[p; 2]),
        QuasiStaticGains::from_poles(&[p; 2], &[p; 4], &[p; 2]),
        IntegralDynamicGains::from_poles(&[p; 5], &[p; 3]),
        IntegralQuasiStaticGains::from_poles(&[p; 3], &[p; 5], &[p; 3]),
    ) else {
        return -1;
    };
    let Ok(estimator) = Estimator::new(EstimatorKind::ThrustScale, &[p; 2]) else {
        return -1;
    };
    let values = [
        evaluate(&DynamicFeedback::new(params, dynamic)),
        evaluate(&QuasiStaticFeedback::new(params, quasi_static)),
        evaluate(&IntegralDynamicFeedback::new(params, integral_dynamic).with_estimator(estimator)),
        evaluate(
            &IntegralQuasiStaticFeedback::new(params, integral_quasi_static)
                .with_estimator(estimator),
        ),
    ];
    // SAFETY: the caller provides 4 doubles.
    let out = unsafe { core::slice::from_raw_parts_mut(thrust, values.len()) };
    out.copy_from_slice(&values);
    0
}
