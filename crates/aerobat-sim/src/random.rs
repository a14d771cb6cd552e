//! Seeded random numbers for noise and Monte Carlo perturbations, hand-rolled on any
//! `rand::Rng` (the campaigns use `rand_xoshiro::Xoshiro256PlusPlus`): uniform variates with
//! 53 random bits, standard normals by Box–Muller, random vectors and rotation vectors, and the
//! measurement-noise model of the sampled-data loop. Everything here is deterministic for a
//! given generator state and allocates nothing.

use aerobat_core::RigidBodyState;
use nalgebra::Vector3;
use rand::Rng;

use crate::config::NoiseConfig;

/// A uniform variate in [0, 1) with 53 random bits.
///
/// # Example
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// let u = aerobat_sim::random::uniform01(&mut rng);
/// assert!((0.0..1.0).contains(&u));
/// ```
#[inline]
pub fn uniform01<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniform variate in [lo, hi).
///
/// # Example
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// let u = aerobat_sim::random::uniform(&mut rng, -2.0, 3.0);
/// assert!((-2.0..3.0).contains(&u));
/// ```
#[inline]
pub fn uniform<R: Rng + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * uniform01(rng)
}

/// `nominal·(1 + spread·u)` with u uniform in [−1, 1): a relative perturbation of a parameter.
///
/// # Example
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// let m = aerobat_sim::random::relative(&mut rng, 0.8, 0.1);
/// assert!((0.72..0.88).contains(&m));
/// ```
#[inline]
pub fn relative<R: Rng + ?Sized>(rng: &mut R, nominal: f64, spread: f64) -> f64 {
    nominal * (1.0 + spread * uniform(rng, -1.0, 1.0))
}

/// Two independent standard normal variates (Box–Muller).
///
/// # Example
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// let (a, b) = aerobat_sim::random::standard_normal_pair(&mut rng);
/// assert!(a.is_finite() && b.is_finite());
/// ```
#[inline]
pub fn standard_normal_pair<R: Rng + ?Sized>(rng: &mut R) -> (f64, f64) {
    // u1 ∈ (0, 1] so that ln u1 is finite; u2 ∈ [0, 1).
    let u1 = 1.0 - uniform01(rng);
    let u2 = uniform01(rng);
    let radius = f64::sqrt(-2.0 * u1.ln());
    let (s, c) = f64::sin_cos(core::f64::consts::TAU * u2);
    (radius * c, radius * s)
}

/// One standard normal variate (the first of a Box–Muller pair).
///
/// # Example
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// assert!(aerobat_sim::random::standard_normal(&mut rng).is_finite());
/// ```
#[inline]
pub fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    standard_normal_pair(rng).0
}

/// A vector of independent N(0, σ²) components.
///
/// # Example
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// assert_eq!(aerobat_sim::random::gaussian_vector(&mut rng, 0.0).norm(), 0.0);
/// ```
#[inline]
pub fn gaussian_vector<R: Rng + ?Sized>(rng: &mut R, std: f64) -> Vector3<f64> {
    let (a, b) = standard_normal_pair(rng);
    let c = standard_normal(rng);
    Vector3::new(a, b, c) * std
}

/// A uniformly distributed unit vector (normalized Gaussian; a zero draw, of probability 0,
/// falls back to e_z).
///
/// # Example
/// ```
/// use approx::assert_relative_eq;
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// assert_relative_eq!(aerobat_sim::random::unit_vector(&mut rng).norm(), 1.0, epsilon = 1e-15);
/// ```
pub fn unit_vector<R: Rng + ?Sized>(rng: &mut R) -> Vector3<f64> {
    let v = gaussian_vector(rng, 1.0);
    let n = v.norm();
    if n > 0.0 { v / n } else { Vector3::z() }
}

/// A point uniformly distributed in the ball of radius `radius`.
///
/// # Example
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// assert!(aerobat_sim::random::in_ball(&mut rng, 0.5).norm() <= 0.5);
/// ```
pub fn in_ball<R: Rng + ?Sized>(rng: &mut R, radius: f64) -> Vector3<f64> {
    unit_vector(rng) * (radius * uniform01(rng).cbrt())
}

/// A rotation vector with a uniformly random axis and an angle uniform in [0, max_angle) (rad),
/// e.g. an initial attitude error `R·exp(hat θ)`.
///
/// # Example
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// assert!(aerobat_sim::random::rotation_vector(&mut rng, 0.2).norm() < 0.2);
/// ```
pub fn rotation_vector<R: Rng + ?Sized>(rng: &mut R, max_angle: f64) -> Vector3<f64> {
    unit_vector(rng) * uniform(rng, 0.0, max_angle)
}

/// The measured state: the true state plus Gaussian noise on position, velocity and body rate,
/// and the attitude `R·exp(hat θ)` with θ Gaussian in body coordinates.
///
/// # Example
/// ```
/// use aerobat_core::RigidBodyState;
/// use aerobat_sim::{NoiseConfig, random::measure};
/// use nalgebra::Vector3;
/// use rand::SeedableRng;
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// let truth = RigidBodyState::at_rest(Vector3::zeros());
/// let exact = measure(&truth, &NoiseConfig::new(0.0, 0.0, 0.0, 0.0, 0), &mut rng);
/// assert_eq!(exact, truth);
/// ```
pub fn measure<R: Rng + ?Sized>(
    truth: &RigidBodyState,
    noise: &NoiseConfig,
    rng: &mut R,
) -> RigidBodyState {
    let dp = gaussian_vector(rng, noise.position_std);
    let dv = gaussian_vector(rng, noise.velocity_std);
    let dtheta = gaussian_vector(rng, noise.attitude_std);
    let dw = gaussian_vector(rng, noise.omega_std);
    RigidBodyState {
        position_world: truth.position_world + dp,
        velocity_world: truth.velocity_world + dv,
        world_from_body: if noise.attitude_std == 0.0 {
            truth.world_from_body
        } else {
            truth.world_from_body * aerobat_so3::exp(&dtheta)
        },
        omega_body: truth.omega_body + dw,
    }
}
