//! [`FlatOutputs`] against the flatness map of a planned trajectory (the same sample to 1e-12
//! with a constant yaw, which is the fixed heading) and against central differences of its own
//! samples for a turning yaw (ω̄ = vee(R_Rᵀ Ṙ_R), ω̄⁽ᵏ⁺¹⁾ = d/dt ω̄⁽ᵏ⁾, the thrust derivatives).

use aerobat_core::{Reference, ReferenceError, ReferenceOrder, ReferenceSample, standard_gravity};
use aerobat_so3::vee;
use approx::assert_relative_eq;
use nalgebra::{DVector, Matrix3, Vector3};

use super::*;
use crate::{FlatReference, Heading, PaperCycloid, PositionTrajectory};

/// A yaw that turns with non-zero derivatives to order 4: ψ = 0.3 + 0.2 t + 0.5 sin 0.8t.
fn yaw(t: f64) -> [f64; 5] {
    let (s, c) = (0.8 * t).sin_cos();
    [
        0.3 + 0.2 * t + 0.5 * s,
        0.2 + 0.4 * c,
        -0.32 * s,
        -0.256 * c,
        0.2048 * s,
    ]
}

fn outputs_at(t: f64, order: ReferenceOrder) -> FlatOutputs {
    let jet = PaperCycloid::default().position_jet(t);
    match order {
        ReferenceOrder::Full => FlatOutputs::full(t, jet, yaw(t)),
        ReferenceOrder::Snap => {
            let y = yaw(t);
            FlatOutputs::snap(
                t,
                [jet[0], jet[1], jet[2], jet[3], jet[4]],
                [y[0], y[1], y[2]],
            )
        }
    }
}

fn assert_same(a: &ReferenceSample, b: &ReferenceSample, tol: f64) {
    assert_eq!(a.order, b.order);
    assert_relative_eq!(a.t, b.t);
    // A snap-order sample holds r..r⁽⁴⁾ (a planned one may carry the rest of its jet).
    let held = if a.order == ReferenceOrder::Snap {
        5
    } else {
        7
    };
    for k in 0..held {
        assert_relative_eq!(
            a.position_derivatives[k],
            b.position_derivatives[k],
            epsilon = tol
        );
    }
    assert_relative_eq!(
        a.world_from_reference.matrix(),
        b.world_from_reference.matrix(),
        epsilon = tol
    );
    for k in 0..4 {
        assert_relative_eq!(
            a.omega_derivatives[k],
            b.omega_derivatives[k],
            epsilon = tol
        );
    }
    for k in 0..3 {
        assert_relative_eq!(a.specific_thrust[k], b.specific_thrust[k], epsilon = tol);
    }
    assert_eq!(a.gravity_world, b.gravity_world);
}

#[test]
fn a_constant_yaw_is_the_fixed_heading_of_a_planned_trajectory() {
    let g = standard_gravity();
    let mut cases = 0;
    for psi in [0.0_f64, 0.4, -2.0, 3.0] {
        let direction_world = Vector3::new(psi.cos(), psi.sin(), 0.0);
        let reference = FlatReference::new(
            PaperCycloid::default(),
            Heading::Fixed { direction_world },
            g,
        )
        .expect("the cycloid plans");
        for t in [0.0, 1.3, 4.9, 7.25, 12.0] {
            let jet = PaperCycloid::default().position_jet(t);
            for order in [ReferenceOrder::Full, ReferenceOrder::Snap] {
                let outputs = match order {
                    ReferenceOrder::Full => FlatOutputs::full(t, jet, [psi, 0.0, 0.0, 0.0, 0.0]),
                    ReferenceOrder::Snap => FlatOutputs::snap(
                        t,
                        [jet[0], jet[1], jet[2], jet[3], jet[4]],
                        [psi, 0.0, 0.0],
                    ),
                };
                let mut planned = ReferenceSample::zeroed();
                reference
                    .sample_into(t, order, &mut planned)
                    .expect("planned sample");
                let direct = outputs.to_sample(&g).expect("direct sample");
                assert_same(&planned, &direct, 1e-12);
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 40);
}

#[test]
fn a_turning_yaw_matches_central_differences() {
    let g = standard_gravity();
    let h = 1e-3;
    let sample = |t: f64| {
        outputs_at(t, ReferenceOrder::Full)
            .to_sample(&g)
            .expect("sample")
    };
    // Fourth-order central difference of f at t (error h⁴ f⁽⁵⁾/30).
    let d = |f: &dyn Fn(&ReferenceSample) -> DVector<f64>, t: f64| {
        let at = |k: f64| f(&sample(t + k * h));
        (-at(2.0) + at(1.0) * 8.0 - at(-1.0) * 8.0 + at(-2.0)) / (12.0 * h)
    };
    let vec3 = |v: &Vector3<f64>| DVector::from_column_slice(v.as_slice());
    for t in [0.5, 3.0, 6.2, 11.0] {
        let s = sample(t);
        // ω̄ = vee(R_Rᵀ Ṙ_R).
        let r_dot = d(
            &|x| DVector::from_column_slice(x.world_from_reference.matrix().as_slice()),
            t,
        );
        let r_dot = Matrix3::from_column_slice(r_dot.as_slice());
        let omega_fd = vee(&(s.world_from_reference.matrix().transpose() * r_dot));
        let scale = 1.0 + s.omega_derivatives[0].norm();
        assert_relative_eq!(s.omega_derivatives[0], omega_fd, epsilon = 1e-7 * scale);
        for k in 0..3 {
            let fd = d(&|x| vec3(&x.omega_derivatives[k]), t);
            let scale = 1.0 + s.omega_derivatives[k + 1].norm();
            assert_relative_eq!(
                vec3(&s.omega_derivatives[k + 1]),
                fd,
                epsilon = 1e-7 * scale
            );
        }
        for k in 0..2 {
            let fd = d(&|x| DVector::from_element(1, x.specific_thrust[k]), t);
            assert_relative_eq!(s.specific_thrust[k + 1], fd[0], epsilon = 1e-7);
        }
        // The yaw is the heading: h = (cos ψ, sin ψ, 0) lies in the plane of ē_x and ē_z.
        let psi = yaw(t)[0];
        let r = s.world_from_reference.matrix();
        let ey = r.column(1);
        assert_relative_eq!(
            ey.dot(&Vector3::new(psi.cos(), psi.sin(), 0.0)),
            0.0,
            epsilon = 1e-14
        );
        assert!(r.column(0).dot(&Vector3::new(psi.cos(), psi.sin(), 0.0)) > 0.0);
        // The snap-order sample agrees on what it holds and is zero above.
        let snap = outputs_at(t, ReferenceOrder::Snap)
            .to_sample(&g)
            .expect("snap sample");
        assert_eq!(snap.order, ReferenceOrder::Snap);
        for k in 0..2 {
            assert_relative_eq!(
                snap.omega_derivatives[k],
                s.omega_derivatives[k],
                epsilon = 1e-12
            );
        }
        assert_eq!(snap.omega_derivatives[2], Vector3::zeros());
        assert_eq!(snap.position_derivatives[5], Vector3::zeros());
    }
}

#[test]
fn bad_outputs_are_typed_errors() {
    let g = standard_gravity();
    let mut nan = outputs_at(1.0, ReferenceOrder::Snap);
    nan.yaw_derivatives[1] = f64::NAN;
    assert_eq!(nan.to_sample(&g), Err(ReferenceError::NonFinite { t: 1.0 }));
    // Entries above the order are ignored, even when not finite.
    let mut above = outputs_at(1.0, ReferenceOrder::Snap);
    above.position_derivatives[6] = Vector3::repeat(f64::INFINITY);
    above.yaw_derivatives[4] = f64::NAN;
    assert!(above.to_sample(&g).is_ok());
    // Thrust axis horizontal along h (r̈ − g = 5·e_x, ψ = 0): the yaw heading is undefined.
    let mut along = FlatOutputs::snap(2.0, [Vector3::zeros(); 5], [0.0; 3]);
    along.position_derivatives[2] = g + Vector3::new(5.0, 0.0, 0.0);
    assert!(matches!(
        along.to_sample(&g),
        Err(ReferenceError::HeadingUndefined {
            t: 2.0,
            strategy: "yaw",
            ..
        })
    ));
}
