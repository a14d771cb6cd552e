//! Gain design (test a): characteristic polynomials against hand expansions and closed forms,
//! conjugate pairs, per-axis designs, and rejection of unstable, non-finite and miscounted poles.

use approx::assert_relative_eq;

use crate::{
    ControlDesignError, DynamicGains, MIN_POLE_DECAY_RATE, Pole, QuasiStaticGains, ScalarGains,
    characteristic_polynomial,
};

/// Evaluates sᴺ + Σ cᵢ sⁱ at a complex point (re, im).
fn eval_at<const N: usize>(c: &[f64; N], re: f64, im: f64) -> (f64, f64) {
    // Horner with the leading 1.
    let (mut pr, mut pi) = (1.0, 0.0);
    for k in (0..N).rev() {
        let (nr, ni) = (pr * re - pi * im + c[k], pr * im + pi * re);
        pr = nr;
        pi = ni;
    }
    (pr, pi)
}

#[test]
fn known_expansions() {
    // (s + 1)(s + 2)(s + 3)(s + 4) = s⁴ + 10s³ + 35s² + 50s + 24
    let c: [f64; 4] = characteristic_polynomial(&[
        Pole::Real(-1.0),
        Pole::Real(-2.0),
        Pole::Real(-3.0),
        Pole::Real(-4.0),
    ])
    .expect("stable");
    assert_eq!(c, [24.0, 50.0, 35.0, 10.0]);
    // (s + 1.5)⁴ = s⁴ + 6s³ + 13.5s² + 13.5s + 5.0625, (s + 1.5)² = s² + 3s + 2.25
    assert_eq!(
        *ScalarGains::<4>::default().coefficients(),
        [5.0625, 13.5, 13.5, 6.0]
    );
    assert_eq!(*ScalarGains::<2>::default().coefficients(), [2.25, 3.0]);
    // (s² + 2s + 5)(s + 3) = s³ + 5s² + 11s + 15, pair given first and last
    let c1: [f64; 3] =
        characteristic_polynomial(&[Pole::ConjugatePair { re: -1.0, im: 2.0 }, Pole::Real(-3.0)])
            .expect("stable");
    let c2: [f64; 3] =
        characteristic_polynomial(&[Pole::Real(-3.0), Pole::ConjugatePair { re: -1.0, im: -2.0 }])
            .expect("stable");
    assert_eq!(c1, [15.0, 11.0, 5.0]);
    assert_eq!(c2, c1);
    // Two pairs: (s² + 2s + 2)(s² + 4s + 13) = s⁴ + 6s³ + 23s² + 34s + 26
    let c: [f64; 4] = characteristic_polynomial(&[
        Pole::ConjugatePair { re: -1.0, im: 1.0 },
        Pole::ConjugatePair { re: -2.0, im: 3.0 },
    ])
    .expect("stable");
    assert_eq!(c, [26.0, 34.0, 23.0, 6.0]);
    // A pair with im = 0 is a double real pole.
    let c: [f64; 2] =
        characteristic_polynomial(&[Pole::ConjugatePair { re: -2.0, im: 0.0 }]).expect("stable");
    assert_eq!(c, [4.0, 4.0]);
}

#[test]
fn the_polynomial_vanishes_at_every_pole() {
    let poles = [
        Pole::Real(-0.3),
        Pole::ConjugatePair { re: -1.7, im: 2.9 },
        Pole::Real(-5.5),
        Pole::ConjugatePair { re: -0.2, im: 0.05 },
    ];
    let c: [f64; 6] = characteristic_polynomial(&poles).expect("stable");
    let scale = c.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    for p in poles {
        for im in [p.imaginary_part(), -p.imaginary_part()] {
            let (vr, vi) = eval_at(&c, p.real_part(), im);
            assert!(vr.hypot(vi) < 1e-12 * scale, "residual at {p:?}: {vr} {vi}");
        }
    }
    // Vieta: c₀ = Π|pᵢ|, c₅ = −Σ Re pᵢ (with multiplicity).
    assert_relative_eq!(
        c[0],
        0.3 * (1.7f64.powi(2) + 2.9f64.powi(2)) * 5.5 * (0.04 + 0.0025),
        max_relative = 1e-14
    );
    assert_relative_eq!(c[5], 0.3 + 3.4 + 5.5 + 0.4, max_relative = 1e-14);
}

#[test]
fn rejects_unstable_non_finite_and_miscounted_poles() {
    let r = ScalarGains::<2>::from_poles(&[Pole::Real(-1.0), Pole::Real(0.0)]);
    assert_eq!(
        r,
        Err(ControlDesignError::UnstablePole {
            subsystem: "error dynamics",
            index: 1,
            re: 0.0
        })
    );
    let r = ScalarGains::<2>::from_poles(&[Pole::ConjugatePair { re: 0.5, im: 1.0 }]);
    assert_eq!(
        r,
        Err(ControlDesignError::UnstablePole {
            subsystem: "error dynamics",
            index: 0,
            re: 0.5
        })
    );
    for re in [-5e-324, -1e-7] {
        assert_eq!(
            ScalarGains::<3>::from_poles(&[Pole::Real(-1.0), Pole::ConjugatePair { re, im: 1.0 }]),
            Err(ControlDesignError::NegligiblePole {
                subsystem: "error dynamics",
                index: 1,
                re
            })
        );
    }
    assert!(ScalarGains::<1>::from_poles(&[Pole::Real(-MIN_POLE_DECAY_RATE)]).is_ok());
    assert!(matches!(
        ScalarGains::<2>::from_poles(&[Pole::Real(f64::NAN), Pole::Real(-1.0)]),
        Err(ControlDesignError::NonFinitePole { index: 0, .. })
    ));
    assert!(matches!(
        ScalarGains::<2>::from_poles(&[Pole::ConjugatePair {
            re: -1.0,
            im: f64::INFINITY
        }]),
        Err(ControlDesignError::NonFinitePole { index: 0, .. })
    ));
    assert!(matches!(
        ScalarGains::<2>::from_poles(&[Pole::Real(f64::NEG_INFINITY), Pole::Real(-1.0)]),
        Err(ControlDesignError::NonFinitePole { .. })
    ));
    assert!(matches!(
        ScalarGains::<4>::from_poles(&[Pole::Real(-1e100); 4]),
        Err(ControlDesignError::NonFiniteGain { .. })
    ));
    assert_eq!(
        ScalarGains::<4>::from_poles(&[
            Pole::ConjugatePair { re: -1.0, im: 1.0 },
            Pole::Real(-1.0)
        ]),
        Err(ControlDesignError::WrongPoleCount {
            subsystem: "error dynamics",
            expected: 4,
            got: 3
        })
    );
    assert!(ScalarGains::<2>::repeated(1.0).is_err());
    // The subsystem is named in the composite designs.
    let e = DynamicGains::from_axis_poles(
        [
            &[Pole::Real(-1.0); 4],
            &[Pole::Real(-1.0); 3],
            &[Pole::Real(-1.0); 4],
        ],
        &[Pole::Real(-1.0); 2],
    );
    assert_eq!(
        e,
        Err(ControlDesignError::WrongPoleCount {
            subsystem: "position y",
            expected: 4,
            got: 3
        })
    );
    let e = QuasiStaticGains::from_poles(
        &[Pole::Real(-1.0); 2],
        &[Pole::Real(-1.0); 4],
        &[Pole::Real(1.0); 2],
    );
    assert!(matches!(
        e,
        Err(ControlDesignError::UnstablePole {
            subsystem: "twist",
            ..
        })
    ));
    let message = e.expect_err("unstable").to_string();
    assert!(message.contains("real part"), "{message}");
    assert!(message.starts_with("twist: "), "{message}");
    let e = DynamicGains::from_poles(
        &[
            Pole::Real(-1.0),
            Pole::Real(-1.0),
            Pole::Real(0.5),
            Pole::Real(-1.0),
        ],
        &[Pole::Real(-1.0); 2],
    );
    assert!(
        matches!(
            e,
            Err(ControlDesignError::UnstablePole {
                subsystem: "position x",
                index: 2,
                ..
            })
        ),
        "{e:?}"
    );
}

#[test]
fn composite_designs_and_defaults() {
    let g = DynamicGains::default();
    for axis in g.position() {
        assert_eq!(*axis.coefficients(), [5.0625, 13.5, 13.5, 6.0]);
        assert_eq!(axis.poles(), &[Pole::Real(-1.5); 4]);
    }
    assert_eq!(*g.twist().coefficients(), [2.25, 3.0]);
    let q = QuasiStaticGains::default();
    assert_eq!(*q.along().coefficients(), [2.25, 3.0]);
    assert_eq!(*q.lateral()[0].coefficients(), [5.0625, 13.5, 13.5, 6.0]);
    assert_eq!(*q.twist().coefficients(), [2.25, 3.0]);
    let pair = [
        Pole::ConjugatePair { re: -1.0, im: 1.0 },
        Pole::ConjugatePair { re: -1.0, im: 1.0 },
    ];
    let q = QuasiStaticGains::from_axis_poles(
        &[Pole::Real(-2.0); 2],
        [&[Pole::Real(-1.0); 4], &pair],
        &[Pole::Real(-1.0); 2],
    )
    .expect("stable");
    assert_eq!(*q.lateral()[1].coefficients(), [4.0, 8.0, 8.0, 4.0]); // (s² + 2s + 2)²
    assert_eq!(q.lateral()[1].poles(), &pair);
    assert_eq!(*q.along().coefficients(), [4.0, 4.0]);
    // command: y⁽ᴺ⁾ = −Σ cᵢ y⁽ⁱ⁾
    assert_eq!(q.lateral()[1].command(&[1.0, 0.0, 0.0, -1.0]), -4.0 + 4.0);
}
