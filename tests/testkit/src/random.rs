//! Seeded random building blocks of the sweeps: the generator, vectors in a cube, random
//! closed-form references, log-uniform magnitudes, signs and horizontal tilt axes. Each draws
//! from the generator in a fixed order, so a seed fixes every problem of a sweep.

use aerobat_core::standard_gravity;
use aerobat_so3::exp;
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};

use crate::SyntheticReference;

/// The generator of every seeded sweep (xoshiro256++).
pub type TestRng = rand_xoshiro::Xoshiro256PlusPlus;

/// The generator for `seed`.
///
/// # Example
/// ```
/// use aerobat_testkit::{random_vector, seeded};
/// assert_eq!(random_vector(&mut seeded(7), 1.0), random_vector(&mut seeded(7), 1.0));
/// ```
#[must_use]
pub fn seeded(seed: u64) -> TestRng {
    TestRng::seed_from_u64(seed)
}

/// A uniformly random vector in [−scale, scale)³.
///
/// # Example
/// ```
/// use aerobat_testkit::{random_vector, seeded};
/// let v = random_vector(&mut seeded(1), 2.0);
/// assert!(v.amax() < 2.0);
/// ```
pub fn random_vector(rng: &mut TestRng, scale: f64) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
    )
}

/// 10^u with u uniform in [lo, hi): a magnitude spread evenly over decades.
///
/// # Example
/// ```
/// use aerobat_testkit::{decade, seeded};
/// let x = decade(&mut seeded(3), -9.0, -3.0);
/// assert!((1e-9..1e-3).contains(&x));
/// ```
pub fn decade(rng: &mut TestRng, lo: f64, hi: f64) -> f64 {
    10f64.powf(rng.random_range(lo..hi))
}

/// −1 or +1 with equal probability.
///
/// # Example
/// ```
/// use aerobat_testkit::{random_sign, seeded};
/// assert_eq!(random_sign(&mut seeded(5)).abs(), 1.0);
/// ```
pub fn random_sign(rng: &mut TestRng) -> f64 {
    if rng.random_range(0.0..1.0) < 0.5 {
        -1.0
    } else {
        1.0
    }
}

/// A random unit axis in the horizontal plane (e_x when the draw is too short to normalize):
/// a tilt about it leaves the twist of a tilt–twist decomposition untouched.
///
/// # Example
/// ```
/// use aerobat_testkit::{horizontal_axis, seeded};
/// let a = horizontal_axis(&mut seeded(9));
/// assert!(a.z == 0.0 && (a.norm() - 1.0).abs() < 1e-15);
/// ```
pub fn horizontal_axis(rng: &mut TestRng) -> Vector3<f64> {
    let axis = Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        0.0,
    );
    if axis.norm() > 1e-3 {
        axis.normalize()
    } else {
        Vector3::x()
    }
}

/// A random synthetic reference in standard gravity, its attitude unrelated to the thrust
/// direction of its position.
///
/// # Example
/// ```
/// use aerobat_testkit::{random_reference, seeded};
/// assert!(random_reference(&mut seeded(2024)).at(1.0).is_finite());
/// ```
pub fn random_reference(rng: &mut TestRng) -> SyntheticReference {
    SyntheticReference {
        offset: random_vector(rng, 3.0),
        amplitude: random_vector(rng, 2.0),
        frequency: random_vector(rng, 1.5),
        phase: random_vector(rng, 3.0),
        linear: random_vector(rng, 1.0),
        quadratic: random_vector(rng, 0.3),
        yaw_axis: random_vector(rng, 1.0),
        nod_axis: random_vector(rng, 1.0),
        nod_amplitude: rng.random_range(0.0..1.0),
        nod_frequency: rng.random_range(0.0..2.0),
        nod_phase: rng.random_range(-3.0..3.0),
        nod_rate: rng.random_range(-0.5..0.5),
        constant: exp(&random_vector(rng, 3.0)),
        gravity: standard_gravity(),
    }
}
