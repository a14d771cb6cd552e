//! Unit tests of the core types: the state seam on vectors, tuples and the rigid body, and the
//! validation of rigid-body parameters.

use approx::assert_relative_eq;
use nalgebra::{Matrix3, Vector3};

use crate::*;

#[test]
fn vector_and_tuple_states_retract_linearly() {
    let x = (
        Vector3::new(1.0, 2.0, 3.0),
        nalgebra::Vector2::new(-1.0, 0.5),
    );
    let dx = (
        Vector3::new(0.5, 0.0, -1.0),
        nalgebra::Vector2::new(2.0, 2.0),
    );
    let y = x.retract(&dx, 0.1);
    assert_relative_eq!(y.0, Vector3::new(1.05, 2.0, 2.9), epsilon = 1e-15);
    assert_relative_eq!(y.1, nalgebra::Vector2::new(-0.8, 0.7), epsilon = 1e-15);
    let mut acc = dx;
    acc.scale(2.0);
    acc.add_scaled(-1.0, &dx);
    assert_eq!(acc, dx);
    assert_eq!(dx.bracket(&dx).0, Vector3::zeros());
    let unit: () = ().retract(&(), 1.0);
    assert!(State::<f64>::is_finite(&unit));
}

#[test]
fn rigid_body_retract_rotates_on_the_right_and_stays_orthonormal() {
    let x = RigidBodyState::at_rest(Vector3::zeros());
    let dx = RigidBodyTangent {
        velocity_world: Vector3::new(1.0, 0.0, 0.0),
        acceleration_world: Vector3::new(0.0, 0.0, -9.81),
        omega_body: Vector3::new(0.0, 0.0, 1.0),
        angular_acceleration_body: Vector3::zeros(),
    };
    let y = x.retract(&dx, core::f64::consts::FRAC_PI_2);
    assert_relative_eq!(
        y.world_from_body * Vector3::x(),
        Vector3::y(),
        epsilon = 1e-15
    );
    let mut z = y;
    for _ in 0..1000 {
        z = z.retract(&dx, 0.37);
    }
    z.normalize();
    let r = z.world_from_body.matrix();
    assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-14);
    assert!(State::is_finite(&z));
    let bad = RigidBodyState {
        omega_body: Vector3::new(f64::NAN, 0.0, 0.0),
        ..x
    };
    assert!(!State::is_finite(&bad));
}

#[test]
fn rigid_body_bracket_is_the_cross_product_on_the_rotation_part() {
    let a = RigidBodyTangent {
        velocity_world: Vector3::new(1.0, 2.0, 3.0),
        acceleration_world: Vector3::new(1.0, 2.0, 3.0),
        omega_body: Vector3::x(),
        angular_acceleration_body: Vector3::new(1.0, 2.0, 3.0),
    };
    let b = RigidBodyTangent {
        omega_body: Vector3::y(),
        ..a
    };
    let c = a.bracket(&b);
    assert_eq!(c.omega_body, Vector3::z());
    assert_eq!(c.velocity_world, Vector3::zeros());
}

#[test]
fn params_reject_each_kind_of_bad_input() {
    let good = Matrix3::from_diagonal(&Vector3::new(0.005, 0.006, 0.009));
    assert!(RigidBodyParams::new(0.8, good).is_ok());
    assert!(matches!(
        RigidBodyParams::new(f64::NAN, good),
        Err(ParamError::NonFinite { name: "mass" })
    ));
    assert!(matches!(
        RigidBodyParams::new(0.0, good),
        Err(ParamError::NonPositive { name: "mass", .. })
    ));
    let mut nan = good;
    nan[(0, 1)] = f64::INFINITY;
    assert!(matches!(
        RigidBodyParams::new(1.0, nan),
        Err(ParamError::NonFinite { name: "inertia" })
    ));
    let mut asym = good;
    asym[(0, 1)] = 1e-4;
    assert!(matches!(
        RigidBodyParams::new(1.0, asym),
        Err(ParamError::InertiaNotSymmetric { .. })
    ));
    assert!(matches!(
        RigidBodyParams::diagonal(1.0, [0.01, -0.01, 0.01]),
        Err(ParamError::InertiaNotPositiveDefinite { .. })
    ));
    assert!(matches!(
        RigidBodyParams::diagonal(1.0, [0.001, 0.001, 0.01]),
        Err(ParamError::InertiaTriangleInequality { .. })
    ));
    // A rotated (non-diagonal) valid inertia is accepted and its inverse is exact.
    let q = aerobat_so3::exp(&Vector3::new(0.3, -0.5, 0.9));
    let rotated = q.matrix() * good * q.matrix().transpose();
    let rotated = (rotated + rotated.transpose()) * 0.5;
    let p = RigidBodyParams::new(1.0, rotated).expect("rotated inertia is valid");
    assert_relative_eq!(
        p.inertia() * p.inertia_inverse(),
        Matrix3::identity(),
        epsilon = 1e-12
    );
    // The products with Θ and Θ⁻¹ equal the matrix products bit for bit, on the general path
    // (rotated) and on the diagonal fast path.
    let diagonal = RigidBodyParams::new(1.0, good).expect("valid");
    for params in [p, diagonal] {
        for v in [
            Vector3::new(1.0, -2.0, 3.0),
            Vector3::new(-1e-300, 7e12, 0.0),
            Vector3::new(0.1, 0.2, -0.3),
        ] {
            assert_eq!(params.inertia_times(&v), params.inertia() * v);
            assert_eq!(
                params.inertia_inverse_times(&v),
                params.inertia_inverse() * v
            );
        }
    }
}

#[test]
fn hover_sample_is_a_consistent_reference() {
    let r = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 2.0), 0.7, standard_gravity());
    assert_relative_eq!(r.thrust_axis_world(), Vector3::z(), epsilon = 1e-15);
    assert!(r.is_finite());
    let later = r.sample(3.0).expect("constant reference");
    assert_eq!(later.t, 3.0);
    assert_eq!(later.position(), r.position());
}

#[test]
fn reference_sample_finiteness_catches_every_field_and_accepts_huge_values() {
    let good = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 2.0), 0.7, standard_gravity());
    let mut huge = good;
    huge.position_derivatives[3] = Vector3::new(f64::MAX, f64::MAX, -f64::MAX);
    assert!(huge.is_finite());
    let mutations: [fn(&mut ReferenceSample); 7] = [
        |r| r.t = f64::NAN,
        |r| r.position_derivatives[6].y = f64::INFINITY,
        |r| r.omega_derivatives[3].z = f64::NAN,
        |r| r.specific_thrust[2] = f64::NEG_INFINITY,
        |r| r.gravity_world.x = f64::NAN,
        |r| {
            let mut m = *r.world_from_reference.matrix();
            m[(1, 2)] = f64::NAN;
            r.world_from_reference = nalgebra::Rotation3::from_matrix_unchecked(m);
        },
        |r| r.position_derivatives[0].x = f64::NAN,
    ];
    for mutate in mutations {
        let mut bad = good;
        mutate(&mut bad);
        assert!(!bad.is_finite(), "{bad:?}");
    }
}

/// `FiniteCheck` agrees with `f64::is_finite` on every class of double, alone and mixed.
#[test]
fn finite_check_matches_is_finite_on_every_class() {
    let values = [
        0.0,
        -0.0,
        1.0,
        -1.5,
        f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
        f64::from_bits(0x7ff0_0000_0000_0001), // signalling NaN
        f64::from_bits(0xfff8_dead_beef_0000), // negative NaN with payload
    ];
    for &v in &values {
        let mut check = crate::FiniteCheck::new();
        assert_eq!(check.scalar(v).all_finite(), v.is_finite(), "{v:e}");
        for &w in &values {
            let mut pair = crate::FiniteCheck::new();
            pair.scalar(v).scalar(w);
            assert_eq!(
                pair.all_finite(),
                v.is_finite() && w.is_finite(),
                "{v:e}, {w:e}"
            );
        }
    }
    let mut all = crate::FiniteCheck::new();
    all.slice(&values[..10]);
    assert!(all.all_finite());
    all.slice(&values[10..11]);
    assert!(!all.all_finite());
}
