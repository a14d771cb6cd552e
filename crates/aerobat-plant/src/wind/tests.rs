//! Tests of the wind models: the gust formula, the Dryden spectra's normalization
//! (∫Φ = σ²), the realized turbulence's variance and autocovariance against the Dryden
//! closed forms, its time average, determinism by seed, the turbulence axes, and the typed
//! parameter errors.

use approx::assert_relative_eq;
use nalgebra::Vector3;

use crate::{DrydenParams, PlantError, Turbulence, Wind};

fn params() -> DrydenParams {
    DrydenParams {
        mean_wind_world: Vector3::new(3.0, 4.0, 0.0),
        intensity: [1.0, 0.8, 0.5],
        length_scale: [20.0, 20.0, 10.0],
        airspeed: 5.0,
        components_per_axis: 64,
        seed: 17,
    }
}

#[test]
fn gust_is_the_documented_sinusoid() {
    let mean = Vector3::new(1.0, -2.0, 0.5);
    let amp = Vector3::new(0.3, 0.0, -0.1);
    let wind = Wind::gust(mean, amp, 2.0, 0.4).expect("valid");
    for t in [0.0, 0.3, 1.7, 10.0] {
        assert_relative_eq!(
            wind.velocity_world(t),
            mean + amp * (2.0 * t + 0.4).sin(),
            epsilon = 1e-15
        );
    }
    assert!(!wind.is_calm() && Wind::default().is_calm());
}

#[test]
fn dryden_spectra_integrate_to_the_variance() {
    let p = params();
    for axis in 0..3 {
        // Trapezoid rule on a log grid of ω over 16 decades around V/L.
        let v_over_l = p.airspeed / p.length_scale[axis];
        let n = 20_000;
        let (lo, hi) = ((1e-8 * v_over_l).ln(), (1e8 * v_over_l).ln());
        let mut integral = 0.0;
        for k in 0..n {
            let (a, b) = (
                lo + (hi - lo) * k as f64 / n as f64,
                lo + (hi - lo) * (k + 1) as f64 / n as f64,
            );
            let (wa, wb) = (a.exp(), b.exp());
            integral += 0.5 * (p.spectrum(axis, wa) * wa + p.spectrum(axis, wb) * wb) * (b - a);
        }
        assert_relative_eq!(integral, p.intensity[axis].powi(2), max_relative = 1e-6);
    }
}

#[test]
fn realized_turbulence_has_the_dryden_variance_and_correlation() {
    let p = params();
    let turbulence = Turbulence::dryden(&p).expect("valid");
    let variance = turbulence.variance();
    for (axis, &realized) in variance.iter().enumerate() {
        assert_relative_eq!(realized, p.intensity[axis].powi(2), max_relative = 1e-12);
        let l_over_v = p.length_scale[axis] / p.airspeed;
        let sigma2 = p.intensity[axis].powi(2);
        for xi in [0.25_f64, 0.5, 1.0, 2.0] {
            // Dryden autocorrelations: e^{−ξ} (u) and e^{−ξ}(1 − ξ/2) (v, w), ξ = Vτ/L.
            let expected = if axis == 0 {
                sigma2 * (-xi).exp()
            } else {
                sigma2 * (-xi).exp() * (1.0 - xi / 2.0)
            };
            let got = turbulence.autocovariance(xi * l_over_v)[axis];
            assert!(
                (got - expected).abs() < 0.08 * sigma2,
                "axis {axis}, ξ = {xi}: {got} vs {expected}"
            );
        }
    }
}

#[test]
fn time_average_of_short_scale_turbulence_matches_mean_and_variance() {
    // Short scale lengths so that the slowest component (ω = 0.01 V/L = 0.1 rad/s) averages
    // out over 3000 s.
    let p = DrydenParams {
        length_scale: [1.0, 1.0, 1.0],
        airspeed: 10.0,
        ..params()
    };
    let turbulence = Turbulence::dryden(&p).expect("valid");
    let n = 60_000;
    let dt = 0.05;
    let mut sum = Vector3::zeros();
    let mut sum_sq = [0.0; 3];
    for k in 0..n {
        let fluctuation = turbulence.velocity_world(k as f64 * dt) - turbulence.mean_world();
        sum += fluctuation;
        for (axis, s) in sum_sq.iter_mut().enumerate() {
            *s += fluctuation.dot(&turbulence.axes_world()[axis]).powi(2);
        }
    }
    assert!((sum / n as f64).norm() < 0.05);
    for (axis, &s) in sum_sq.iter().enumerate() {
        let var = s / n as f64;
        assert_relative_eq!(var, p.intensity[axis].powi(2), max_relative = 0.1);
    }
}

#[test]
fn turbulence_is_deterministic_by_seed_and_aligned_with_the_mean_wind() {
    let a = Wind::turbulence(&params()).expect("valid");
    let b = Wind::turbulence(&params()).expect("valid");
    let c = Wind::turbulence(&DrydenParams {
        seed: 18,
        ..params()
    })
    .expect("valid");
    for t in [0.0, 0.1, 5.0, 123.4] {
        assert_eq!(a.velocity_world(t), b.velocity_world(t));
        assert!((a.velocity_world(t) - c.velocity_world(t)).norm() > 1e-6);
    }
    let turbulence = Turbulence::dryden(&params()).expect("valid");
    let [u, v, w] = *turbulence.axes_world();
    assert_relative_eq!(u, Vector3::new(0.6, 0.8, 0.0), epsilon = 1e-15);
    assert_relative_eq!(v, Vector3::new(-0.8, 0.6, 0.0), epsilon = 1e-15);
    assert_eq!(w, Vector3::z());
    // No horizontal mean wind: u falls back to world x.
    let still = Turbulence::dryden(&DrydenParams {
        mean_wind_world: Vector3::zeros(),
        ..params()
    })
    .expect("valid");
    assert_eq!(still.axes_world()[0], Vector3::x());
}

#[test]
fn bad_wind_parameters_are_typed_errors() {
    let cases: [(DrydenParams, &str); 5] = [
        (
            DrydenParams {
                intensity: [1.0, -0.1, 0.0],
                ..params()
            },
            "turbulence intensity",
        ),
        (
            DrydenParams {
                length_scale: [1.0, 0.0, 1.0],
                ..params()
            },
            "turbulence length scale",
        ),
        (
            DrydenParams {
                airspeed: 0.0,
                ..params()
            },
            "airspeed",
        ),
        (
            DrydenParams {
                components_per_axis: 0,
                ..params()
            },
            "components_per_axis",
        ),
        (
            DrydenParams {
                mean_wind_world: Vector3::new(f64::NAN, 0.0, 0.0),
                ..params()
            },
            "mean_wind_world",
        ),
    ];
    for (p, name) in cases {
        match Turbulence::dryden(&p) {
            Err(
                PlantError::Negative { name: n, .. }
                | PlantError::NonPositive { name: n, .. }
                | PlantError::NonFinite { name: n },
            ) => {
                assert_eq!(n, name);
            }
            other => panic!("{name}: expected a typed error, got {other:?}"),
        }
    }
    assert!(matches!(
        Wind::gust(Vector3::zeros(), Vector3::zeros(), f64::INFINITY, 0.0),
        Err(PlantError::NonFinite {
            name: "gust angular frequency"
        })
    ));
    assert!(matches!(
        Wind::constant(Vector3::new(0.0, f64::INFINITY, 0.0)),
        Err(PlantError::NonFinite {
            name: "wind velocity"
        })
    ));
}
