//! Unit tests of the C ABI, called from Rust as C would call it: the FFI path against the Rust
//! laws bit for bit (evaluation and the held update), every status code, the rate command, the
//! rotor allocation and the storage constants.

use super::*;
use aerobat_control::{
    DynamicFeedback, DynamicGains, Estimator, EstimatorKind, IntegralDynamicFeedback,
    IntegralDynamicGains, IntegralQuasiStaticFeedback, IntegralQuasiStaticGains, Pole,
    QuasiStaticFeedback, QuasiStaticGains,
};
use aerobat_control::{
    DynamicFeedbackOf, IntegralDynamicFeedbackOf, IntegralQuasiStaticFeedbackOf,
    QuasiStaticFeedbackOf,
};
use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState};
use approx::assert_relative_eq;

fn config(law: u32) -> AerobatConfig {
    let mut c = AerobatConfig {
        law: 99,
        mass: 0.0,
        inertia_body: [0.0; 9],
        position_poles: AerobatPoles::default(),
        along_poles: AerobatPoles::default(),
        twist_poles: AerobatPoles::default(),
        estimator: 0,
        estimator_poles: AerobatPoles::default(),
        anti_windup: AerobatAntiWindup {
            acceleration: 0.0,
            angular_acceleration: 0.0,
            thrust_scale_min: 0.0,
            thrust_scale_max: 0.0,
            disturbance: 0.0,
            thrust_min: 0.0,
            thrust_max: 0.0,
        },
        free_fall_threshold: 0.0,
        antipodal_threshold: 0.0,
        orthogonal_threshold: 0.0,
    };
    // SAFETY: a valid out-pointer.
    assert_eq!(
        unsafe { aerobat_config_default(law, &mut c) },
        AEROBAT_STATUS_OK
    );
    c
}

fn create(c: &AerobatConfig) -> (Box<AerobatController>, AerobatStatus) {
    let mut controller = Box::new(AerobatController {
        storage: [0; AEROBAT_CONTROLLER_WORDS],
    });
    // SAFETY: valid pointers.
    let status = unsafe { aerobat_controller_create(&mut *controller, c) };
    (controller, status)
}

fn to_c_matrix(m: &Matrix3<f64>) -> [f64; 9] {
    core::array::from_fn(|k| m[(k / 3, k % 3)])
}

/// A reference sample with every derivative non-zero (a tilted, turning, climbing reference).
fn reference_at(t: f64) -> ReferenceSample {
    let world_from_reference =
        Rotation3::from_euler_angles(0.2 * (0.7 * t).sin(), -0.15, 0.4 + 0.3 * t);
    let mut r = ReferenceSample::hover(
        t,
        Vector3::new(t.sin(), 0.5 * t, 1.0 + 0.1 * t * t),
        0.0,
        Vector3::new(0.0, 0.0, -9.81),
    );
    r.world_from_reference = world_from_reference;
    for (i, d) in r.position_derivatives.iter_mut().enumerate().skip(1) {
        let s = 1.0 / (i as f64 + 1.0);
        *d = Vector3::new(s * (t + i as f64).cos(), -0.5 * s, 0.3 * s * t);
    }
    for (i, w) in r.omega_derivatives.iter_mut().enumerate() {
        let s = 0.5 / (i as f64 + 1.0);
        *w = Vector3::new(s, -0.3 * s * t, 0.2 + s);
    }
    r.specific_thrust = [10.2 + 0.1 * t, 0.3, -0.1];
    r
}

fn c_reference(r: &ReferenceSample) -> AerobatReference {
    AerobatReference {
        t: r.t,
        position_derivatives: r.position_derivatives.map(Into::into),
        world_from_reference: to_c_matrix(r.world_from_reference.matrix()),
        omega_derivatives: r.omega_derivatives.map(Into::into),
        specific_thrust: r.specific_thrust,
        gravity_world: r.gravity_world.into(),
        order: match r.order {
            ReferenceOrder::Snap => AEROBAT_ORDER_SNAP,
            ReferenceOrder::Full => AEROBAT_ORDER_FULL,
        },
    }
}

fn state_at(t: f64, r: &ReferenceSample) -> RigidBodyState {
    RigidBodyState::new(
        r.position() + Vector3::new(0.3 * (2.0 * t).cos(), -0.2, 0.1),
        r.velocity() + Vector3::new(0.05, 0.1 * t, -0.02),
        r.world_from_reference * Rotation3::from_euler_angles(0.1, -0.05 * t, 0.8),
        Vector3::new(0.2 * t, -0.1, 0.3),
    )
}

fn c_state(x: &RigidBodyState) -> AerobatState {
    AerobatState {
        position_world: x.position_world.into(),
        velocity_world: x.velocity_world.into(),
        world_from_body: to_c_matrix(x.world_from_body.matrix()),
        omega_body: x.omega_body.into(),
    }
}

/// Flies `law` and the FFI controller of `c` side by side through 50 periods of 2 ms along
/// the same states and samples: the wrench, the diagnostics and (through them) the held update
/// must agree bit for bit.
fn check_bit_for_bit<C: Controller>(law: &C, c: &AerobatConfig) {
    let (mut controller, status) = create(c);
    assert_eq!(status, AEROBAT_STATUS_OK);
    let h = 0.002;
    let r0 = reference_at(0.0);
    let x0 = state_at(0.0, &r0);
    let mut z = law.initial_state(0.0, &x0, &r0);
    // SAFETY: valid pointers.
    let status =
        unsafe { aerobat_controller_reset(&mut *controller, &c_state(&x0), &c_reference(&r0)) };
    assert_eq!(status, AEROBAT_STATUS_OK);
    for k in 0..50 {
        let t = k as f64 * h;
        let r = reference_at(t);
        let x = state_at(t, &r);
        let rust = law
            .evaluate(t, &x, &z, &r)
            .expect("the test states are regular");
        let mut wrench = AerobatWrench::default();
        let mut d = AerobatDiagnostics::default();
        // SAFETY: valid pointers.
        let status = unsafe {
            aerobat_controller_evaluate(
                &mut *controller,
                &c_state(&x),
                &c_reference(&r),
                &mut wrench,
                &mut d,
            )
        };
        assert_eq!(status, AEROBAT_STATUS_OK, "step {k}");
        assert_eq!(
            wrench.thrust.to_bits(),
            rust.wrench.thrust.to_bits(),
            "step {k}"
        );
        for i in 0..3 {
            assert_eq!(
                wrench.torque_body[i].to_bits(),
                rust.wrench.torque_body[i].to_bits()
            );
            assert_eq!(
                d.position_error_reference[i].to_bits(),
                rust.diagnostics.position_error_reference[i].to_bits()
            );
        }
        assert_eq!(
            d.twist_angle.to_bits(),
            rust.diagnostics.twist_angle.to_bits()
        );
        assert!(d.error_margin.is_nan());
        z = law.advance_held(&z, &rust, h);
        // SAFETY: a created controller.
        assert_eq!(
            unsafe { aerobat_controller_advance(&mut *controller, h) },
            AEROBAT_STATUS_OK
        );
    }
}

fn params() -> RigidBodyParams {
    RigidBodyParams::diagonal(0.8, [5e-3, 5e-3, 9e-3]).expect("valid")
}

fn c_state_f32(x: &RigidBodyState) -> AerobatStateF32 {
    let c = c_state(x);
    AerobatStateF32 {
        position_world: c.position_world.map(|v| v as f32),
        velocity_world: c.velocity_world.map(|v| v as f32),
        world_from_body: c.world_from_body.map(|v| v as f32),
        omega_body: c.omega_body.map(|v| v as f32),
    }
}

fn c_reference_f32(r: &ReferenceSample) -> AerobatReferenceF32 {
    let c = c_reference(r);
    AerobatReferenceF32 {
        t: c.t as f32,
        position_derivatives: c.position_derivatives.map(|v| v.map(|v| v as f32)),
        world_from_reference: c.world_from_reference.map(|v| v as f32),
        omega_derivatives: c.omega_derivatives.map(|v| v.map(|v| v as f32)),
        specific_thrust: c.specific_thrust.map(|v| v as f32),
        gravity_world: c.gravity_world.map(|v| v as f32),
        order: c.order,
    }
}

/// As [`check_bit_for_bit`], for the float controller against the Rust law in `f32` (its
/// inputs rounded to `f32` as a C caller rounds them).
fn check_bit_for_bit_f32<C: Controller<f32>>(law: &C, c: &AerobatConfig) {
    let mut controller = Box::new(AerobatControllerF32 {
        storage: [0; AEROBAT_CONTROLLER_F32_WORDS],
    });
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { aerobat_controller_create_f32(&mut *controller, c) },
        AEROBAT_STATUS_OK
    );
    let h = 0.002_f32;
    let r0 = reference_at(0.0);
    let x0 = state_at(0.0, &r0);
    let mut z = law.initial_state(0.0, &x0.cast(), &r0.cast());
    // SAFETY: valid pointers.
    let status = unsafe {
        aerobat_controller_reset_f32(&mut *controller, &c_state_f32(&x0), &c_reference_f32(&r0))
    };
    assert_eq!(status, AEROBAT_STATUS_OK);
    for k in 0..50 {
        let t = f64::from(k) * 0.002;
        let r = reference_at(t);
        let x = state_at(t, &r);
        let (cx, cr) = (c_state_f32(&x), c_reference_f32(&r));
        let rust = law
            .evaluate(t as f32, &x.cast(), &z, &r.cast())
            .expect("the test states are regular");
        let mut wrench = AerobatWrenchF32::default();
        let mut d = AerobatDiagnosticsF32::default();
        // SAFETY: valid pointers.
        let status = unsafe {
            aerobat_controller_evaluate_f32(&mut *controller, &cx, &cr, &mut wrench, &mut d)
        };
        assert_eq!(status, AEROBAT_STATUS_OK, "step {k}");
        assert_eq!(
            wrench.thrust.to_bits(),
            rust.wrench.thrust.to_bits(),
            "step {k}"
        );
        for i in 0..3 {
            assert_eq!(
                wrench.torque_body[i].to_bits(),
                rust.wrench.torque_body[i].to_bits()
            );
        }
        assert!(d.error_margin.is_nan());
        z = law.advance_held(&z, &rust, h);
        // SAFETY: a created controller.
        assert_eq!(
            unsafe { aerobat_controller_advance_f32(&mut *controller, h) },
            AEROBAT_STATUS_OK
        );
    }
}

#[test]
fn the_four_law_variants_in_float_evaluate_and_advance_bit_for_bit_as_the_rust_f32_laws() {
    let gains =
        DynamicGains::from_poles(&[Pole::Real(-1.5); 4], &[Pole::Real(-1.5); 2]).expect("stable");
    check_bit_for_bit_f32(
        &DynamicFeedbackOf::<f32>::new(params(), gains),
        &config(AEROBAT_LAW_DYNAMIC),
    );
    let gains = QuasiStaticGains::from_poles(
        &[Pole::Real(-1.5); 2],
        &[Pole::Real(-1.5); 4],
        &[Pole::Real(-1.5); 2],
    )
    .expect("stable");
    check_bit_for_bit_f32(
        &QuasiStaticFeedbackOf::<f32>::new(params(), gains),
        &config(AEROBAT_LAW_QUASI_STATIC),
    );
    let mut c = config(AEROBAT_LAW_DYNAMIC);
    c.position_poles.count = 5;
    c.estimator = AEROBAT_ESTIMATOR_BOTH;
    let gains = IntegralDynamicGains::from_poles(&[Pole::Real(-1.5); 5], &[Pole::Real(-1.5); 2])
        .expect("stable");
    check_bit_for_bit_f32(
        &IntegralDynamicFeedbackOf::<f32>::new(params(), gains)
            .with_estimator(Estimator::with_default_poles(EstimatorKind::Both)),
        &c,
    );
    let mut c = config(AEROBAT_LAW_QUASI_STATIC);
    c.along_poles.count = 3;
    c.estimator = AEROBAT_ESTIMATOR_THRUST_SCALE;
    let gains = IntegralQuasiStaticGains::from_poles(
        &[Pole::Real(-1.5); 3],
        &[Pole::Real(-1.5); 4],
        &[Pole::Real(-1.5); 2],
    )
    .expect("stable");
    check_bit_for_bit_f32(
        &IntegralQuasiStaticFeedbackOf::<f32>::new(params(), gains)
            .with_estimator(Estimator::with_default_poles(EstimatorKind::ThrustScale)),
        &c,
    );
}

#[test]
fn a_float_controller_is_not_a_double_one() {
    let c = config(AEROBAT_LAW_DYNAMIC);
    let mut single = Box::new(AerobatControllerF32 {
        storage: [0; AEROBAT_CONTROLLER_F32_WORDS],
    });
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { aerobat_controller_create_f32(&mut *single, &c) },
        AEROBAT_STATUS_OK
    );
    let r = reference_at(0.0);
    let x = state_at(0.0, &r);
    // The double functions refuse float memory (and the float ones double memory).
    let double_view = (&mut *single as *mut AerobatControllerF32).cast::<AerobatController>();
    // SAFETY: the tag is read from the first 8 bytes only, which the float storage has.
    let status = unsafe { aerobat_controller_reset(double_view, &c_state(&x), &c_reference(&r)) };
    assert_eq!(status, AEROBAT_STATUS_NOT_CREATED);
    let (mut double, status) = create(&c);
    assert_eq!(status, AEROBAT_STATUS_OK);
    // SAFETY: as above.
    let status = unsafe {
        aerobat_controller_reset_f32(
            (&mut *double as *mut AerobatController).cast(),
            &c_state_f32(&x),
            &c_reference_f32(&r),
        )
    };
    assert_eq!(status, AEROBAT_STATUS_NOT_CREATED);
    // A rotation of float accuracy is accepted, one off by 1e-4 is not.
    let mut off = c_state_f32(&x);
    off.world_from_body[0] *= 1.0001;
    // SAFETY: valid pointers.
    let status = unsafe { aerobat_controller_reset_f32(&mut *single, &off, &c_reference_f32(&r)) };
    assert_eq!(status, AEROBAT_STATUS_INVALID_ROTATION);
    // SAFETY: valid pointers.
    let status = unsafe {
        aerobat_controller_reset_f32(&mut *single, &c_state_f32(&x), &c_reference_f32(&r))
    };
    assert_eq!(status, AEROBAT_STATUS_OK);
    // SAFETY: a created controller.
    assert_eq!(
        unsafe { aerobat_controller_advance_f32(&mut *single, f32::NAN) },
        AEROBAT_STATUS_INVALID_PERIOD
    );
}

#[test]
fn the_four_law_variants_evaluate_and_advance_bit_for_bit_as_the_rust_laws() {
    let p = Pole::Real(aerobat_control::DEFAULT_POLE);
    let dynamic = config(AEROBAT_LAW_DYNAMIC);
    check_bit_for_bit(
        &DynamicFeedback::new(
            params(),
            DynamicGains::from_poles(&[p; 4], &[p; 2]).expect("ok"),
        ),
        &dynamic,
    );
    let quasi_static = config(AEROBAT_LAW_QUASI_STATIC);
    check_bit_for_bit(
        &QuasiStaticFeedback::new(
            params(),
            QuasiStaticGains::from_poles(&[p; 2], &[p; 4], &[p; 2]).expect("ok"),
        ),
        &quasi_static,
    );
    let mut integral_dynamic = dynamic;
    integral_dynamic.position_poles.count = 5;
    integral_dynamic.twist_poles.count = 3;
    integral_dynamic.estimator = AEROBAT_ESTIMATOR_THRUST_SCALE;
    let estimator = |kind| Estimator::with_default_poles(kind);
    check_bit_for_bit(
        &IntegralDynamicFeedback::new(
            params(),
            IntegralDynamicGains::from_poles(&[p; 5], &[p; 3]).expect("ok"),
        )
        .with_estimator(estimator(EstimatorKind::ThrustScale)),
        &integral_dynamic,
    );
    let mut integral_quasi_static = quasi_static;
    integral_quasi_static.position_poles.count = 5;
    integral_quasi_static.along_poles.count = 3;
    integral_quasi_static.estimator = AEROBAT_ESTIMATOR_BOTH;
    check_bit_for_bit(
        &IntegralQuasiStaticFeedback::new(
            params(),
            IntegralQuasiStaticGains::from_poles(&[p; 3], &[p; 5], &[p; 2]).expect("ok"),
        )
        .with_estimator(estimator(EstimatorKind::Both)),
        &integral_quasi_static,
    );
}

#[test]
fn every_failure_is_a_status_code() {
    let c = config(AEROBAT_LAW_DYNAMIC);
    let r = reference_at(0.3);
    let x = state_at(0.3, &r);
    let (cx, cr) = (c_state(&x), c_reference(&r));
    let mut w = AerobatWrench::default();
    let null_c: *mut AerobatController = core::ptr::null_mut();
    // SAFETY: every pointer is valid or NULL.
    unsafe {
        assert_eq!(
            aerobat_config_default(7, &mut config(0)),
            AEROBAT_STATUS_INVALID_LAW
        );
        assert_eq!(
            aerobat_config_default(0, core::ptr::null_mut()),
            AEROBAT_STATUS_NULL_POINTER
        );
        assert_eq!(
            aerobat_controller_create(null_c, &c),
            AEROBAT_STATUS_NULL_POINTER
        );
        assert_eq!(
            aerobat_controller_evaluate(null_c, &cx, &cr, &mut w, core::ptr::null_mut()),
            AEROBAT_STATUS_NULL_POINTER
        );
        assert_eq!(
            aerobat_controller_advance(null_c, 0.002),
            AEROBAT_STATUS_NULL_POINTER
        );

        let mut blank = AerobatController {
            storage: [0; AEROBAT_CONTROLLER_WORDS],
        };
        assert_eq!(
            aerobat_controller_evaluate(&mut blank, &cx, &cr, &mut w, core::ptr::null_mut()),
            AEROBAT_STATUS_NOT_CREATED
        );
        assert_eq!(
            aerobat_controller_reset(&mut blank, &cx, &cr),
            AEROBAT_STATUS_NOT_CREATED
        );

        let bad = |edit: &dyn Fn(&mut AerobatConfig)| {
            let mut b = c;
            edit(&mut b);
            create(&b).1
        };
        assert_eq!(bad(&|b| b.law = 2), AEROBAT_STATUS_INVALID_LAW);
        assert_eq!(bad(&|b| b.estimator = 4), AEROBAT_STATUS_INVALID_LAW);
        assert_eq!(bad(&|b| b.mass = -1.0), AEROBAT_STATUS_INVALID_VEHICLE);
        assert_eq!(
            bad(&|b| b.inertia_body[1] = 1e-3),
            AEROBAT_STATUS_INVALID_VEHICLE
        );
        assert_eq!(
            bad(&|b| b.position_poles.count = 6),
            AEROBAT_STATUS_INVALID_POLES
        );
        assert_eq!(
            bad(&|b| b.position_poles.count = 3),
            AEROBAT_STATUS_INVALID_POLES
        );
        assert_eq!(
            bad(&|b| b.twist_poles.poles[0].re = 0.1),
            AEROBAT_STATUS_INVALID_POLES
        );
        assert_eq!(
            bad(&|b| b.twist_poles.poles[0].re = f64::NAN),
            AEROBAT_STATUS_INVALID_POLES
        );
        assert_eq!(
            bad(&|b| b.free_fall_threshold = -1.0),
            AEROBAT_STATUS_INVALID_LIMIT
        );
        assert_eq!(
            bad(&|b| {
                b.estimator = AEROBAT_ESTIMATOR_BOTH;
                b.anti_windup.thrust_scale_min = 1.5;
            }),
            AEROBAT_STATUS_INVALID_LIMIT
        );

        let (mut ctrl, status) = create(&c);
        assert_eq!(status, AEROBAT_STATUS_OK);
        assert_eq!(
            aerobat_controller_evaluate(&mut *ctrl, &cx, &cr, &mut w, core::ptr::null_mut()),
            AEROBAT_STATUS_NOT_STARTED
        );
        assert_eq!(
            aerobat_controller_reset(&mut *ctrl, &cx, &cr),
            AEROBAT_STATUS_OK
        );
        assert_eq!(
            aerobat_controller_advance(&mut *ctrl, 0.002),
            AEROBAT_STATUS_NO_EVALUATION
        );
        assert_eq!(
            aerobat_controller_evaluate(
                &mut *ctrl,
                &cx,
                &cr,
                core::ptr::null_mut(),
                core::ptr::null_mut()
            ),
            AEROBAT_STATUS_NULL_POINTER
        );
        assert_eq!(
            aerobat_controller_evaluate(&mut *ctrl, &cx, &cr, &mut w, core::ptr::null_mut()),
            AEROBAT_STATUS_OK
        );
        for h in [0.0, -0.002, f64::NAN, f64::INFINITY] {
            assert_eq!(
                aerobat_controller_advance(&mut *ctrl, h),
                AEROBAT_STATUS_INVALID_PERIOD
            );
        }

        let mut nan = cx;
        nan.velocity_world[1] = f64::NAN;
        assert_eq!(
            aerobat_controller_evaluate(&mut *ctrl, &nan, &cr, &mut w, core::ptr::null_mut()),
            AEROBAT_STATUS_NON_FINITE
        );
        let mut skewed = cx;
        skewed.world_from_body[0] *= 1.01;
        assert_eq!(
            aerobat_controller_evaluate(&mut *ctrl, &skewed, &cr, &mut w, core::ptr::null_mut()),
            AEROBAT_STATUS_INVALID_ROTATION
        );
        let mut reflected = cx;
        for v in &mut reflected.world_from_body[6..] {
            *v = -*v;
        }
        assert_eq!(
            aerobat_controller_evaluate(&mut *ctrl, &reflected, &cr, &mut w, core::ptr::null_mut()),
            AEROBAT_STATUS_INVALID_ROTATION
        );
        let mut order = cr;
        order.order = 5;
        assert_eq!(
            aerobat_controller_evaluate(&mut *ctrl, &cx, &order, &mut w, core::ptr::null_mut()),
            AEROBAT_STATUS_REFERENCE_ORDER
        );

        // Upside down against an upright reference: 1 + D_zz = 0, the antipodal set, margin 0.
        let mut flipped = cx;
        let down = Rotation3::from_axis_angle(&Vector3::x_axis(), core::f64::consts::PI);
        flipped.world_from_body = to_c_matrix((r.world_from_reference * down).matrix());
        let mut d = AerobatDiagnostics::default();
        assert_eq!(
            aerobat_controller_evaluate(&mut *ctrl, &flipped, &cr, &mut w, &mut d),
            AEROBAT_STATUS_SINGULAR_ANTIPODAL
        );
        assert!(d.error_margin.abs() < 1e-12, "margin {}", d.error_margin);
        assert!(d.tilt_angle.is_nan());

        // The quasi-static law reads a full sample and says so.
        let (mut qs, status) = create(&config(AEROBAT_LAW_QUASI_STATIC));
        assert_eq!(status, AEROBAT_STATUS_OK);
        assert_eq!(
            aerobat_controller_reset(&mut *qs, &cx, &cr),
            AEROBAT_STATUS_OK
        );
        let mut snap = cr;
        snap.order = AEROBAT_ORDER_SNAP;
        assert_eq!(
            aerobat_controller_evaluate(&mut *qs, &cx, &snap, &mut w, core::ptr::null_mut()),
            AEROBAT_STATUS_REFERENCE_ORDER
        );
    }
    for status in 0..=AEROBAT_STATUS_SINGULAR_ALLOCATION {
        // SAFETY: a static NUL-terminated string.
        let message = unsafe { core::ffi::CStr::from_ptr(aerobat_status_message(status)) };
        assert_ne!(message.to_bytes(), b"unknown status", "status {status}");
    }
}

#[test]
fn the_rate_command_is_the_law_own_angular_acceleration_and_its_integral() {
    let c = config(AEROBAT_LAW_DYNAMIC);
    let (mut ctrl, _) = create(&c);
    let law = DynamicFeedback::new(params(), DynamicGains::default());
    let h = 0.002;
    let r0 = reference_at(0.0);
    let x0 = state_at(0.0, &r0);
    let mut z = law.initial_state(0.0, &x0, &r0);
    let mut omega_cmd = x0.omega_body;
    // SAFETY: valid pointers.
    unsafe {
        assert_eq!(
            aerobat_controller_reset(&mut *ctrl, &c_state(&x0), &c_reference(&r0)),
            AEROBAT_STATUS_OK
        );
    }
    for k in 0..20 {
        let t = k as f64 * h;
        let r = reference_at(t);
        let x = state_at(t, &r);
        let out = law.evaluate(t, &x, &z, &r).expect("regular");
        let mut cmd = AerobatRateCommand::default();
        // SAFETY: valid pointers.
        let status = unsafe {
            aerobat_controller_evaluate_rates(
                &mut *ctrl,
                &c_state(&x),
                &c_reference(&r),
                &mut cmd,
                core::ptr::null_mut(),
            )
        };
        assert_eq!(status, AEROBAT_STATUS_OK);
        assert_eq!(cmd.thrust, out.wrench.thrust);
        assert_eq!(Vector3::from(cmd.omega_body), omega_cmd);
        // (15) forward: Θω̇ + ω × Θω is the law's torque.
        let omega_dot = Vector3::from(cmd.omega_dot_body);
        let torque = params().inertia_times(&omega_dot)
            + x.omega_body.cross(&params().inertia_times(&x.omega_body));
        assert_relative_eq!(torque, out.wrench.torque_body, epsilon = 1e-14);
        omega_cmd += omega_dot * h;
        z = law.advance_held(&z, &out, h);
        // SAFETY: a created controller.
        assert_eq!(
            unsafe { aerobat_controller_advance(&mut *ctrl, h) },
            AEROBAT_STATUS_OK
        );
    }
}

#[test]
fn rotor_forces_reproduce_the_wrench_through_the_allocation() {
    // The paper's "+" allocation, arm 0.17 m, torque coefficient 0.016 m.
    let (a, b) = (0.17, 0.016);
    let wrench_from_rotor = [
        1.0, 1.0, 1.0, 1.0, //
        0.0, a, 0.0, -a, //
        -a, 0.0, a, 0.0, //
        -b, b, -b, b,
    ];
    let mut allocation = AerobatAllocation::default();
    let mut margin = 0.0;
    // SAFETY: 16 doubles and valid out-pointers.
    let status = unsafe {
        aerobat_allocation_create(wrench_from_rotor.as_ptr(), &mut allocation, &mut margin)
    };
    assert_eq!(status, AEROBAT_STATUS_OK);
    assert!(margin > 0.1, "margin {margin}");
    let c = config(AEROBAT_LAW_DYNAMIC);
    let (mut ctrl, _) = create(&c);
    let r = reference_at(0.1);
    let x = state_at(0.1, &r);
    let (mut w, mut f) = (AerobatWrench::default(), [0.0; 4]);
    // SAFETY: valid pointers.
    unsafe {
        aerobat_controller_reset(&mut *ctrl, &c_state(&x), &c_reference(&r));
        assert_eq!(
            aerobat_controller_evaluate(
                &mut *ctrl,
                &c_state(&x),
                &c_reference(&r),
                &mut w,
                core::ptr::null_mut()
            ),
            AEROBAT_STATUS_OK
        );
        aerobat_controller_reset(&mut *ctrl, &c_state(&x), &c_reference(&r));
        assert_eq!(
            aerobat_controller_evaluate_rotors(
                &mut *ctrl,
                &c_state(&x),
                &c_reference(&r),
                &allocation,
                f.as_mut_ptr(),
                core::ptr::null_mut()
            ),
            AEROBAT_STATUS_OK
        );
    }
    let back = Matrix4::from_row_slice(&wrench_from_rotor) * Vector4::from(f);
    assert_relative_eq!(
        back,
        Vector4::new(
            w.thrust,
            w.torque_body[0],
            w.torque_body[1],
            w.torque_body[2]
        ),
        epsilon = 1e-12
    );

    let mut singular = wrench_from_rotor;
    singular[4..8].copy_from_slice(&[0.0; 4]);
    // SAFETY: as above.
    let status =
        unsafe { aerobat_allocation_create(singular.as_ptr(), &mut allocation, &mut margin) };
    assert_eq!(status, AEROBAT_STATUS_SINGULAR_ALLOCATION);
    assert_eq!(margin, 0.0);
    singular[0] = f64::NAN;
    // SAFETY: as above.
    let status =
        unsafe { aerobat_allocation_create(singular.as_ptr(), &mut allocation, &mut margin) };
    assert_eq!(status, AEROBAT_STATUS_SINGULAR_ALLOCATION);
}

#[test]
fn the_storage_constants_describe_the_storage() {
    assert_eq!(
        core::mem::size_of::<AerobatController>(),
        AEROBAT_CONTROLLER_SIZE
    );
    assert_eq!(
        core::mem::align_of::<AerobatController>(),
        AEROBAT_CONTROLLER_ALIGN
    );
    assert!(core::mem::size_of::<controller::Inner<f64>>() <= AEROBAT_CONTROLLER_SIZE);
    assert_eq!(
        core::mem::size_of::<AerobatControllerF32>(),
        AEROBAT_CONTROLLER_F32_SIZE
    );
    assert_eq!(
        core::mem::align_of::<AerobatControllerF32>(),
        AEROBAT_CONTROLLER_ALIGN
    );
    assert!(core::mem::size_of::<controller::Inner<f32>>() <= AEROBAT_CONTROLLER_F32_SIZE);
}
