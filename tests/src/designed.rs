//! The designed errors of the moving-frame laws, from the initial state alone: the initial
//! derivatives of the error that the state (and the controller state) imply, and the
//! closed-form solution of each law's designed linear ODE from them — (19) for the dynamic
//! feedback in world coordinates, (21a)/(21b) for the quasi-static feedback in reference
//! coordinates, (17) for the twist of both, with or without integral action.

use aerobat_control::{DynamicGains, QuasiStaticGains};
use aerobat_core::{ReferenceSample, RigidBodyState};
use aerobat_so3::TiltTwist;
use aerobat_testkit::transport_matrices;
use nalgebra::{Vector2, Vector3};

use crate::designed_error;

/// (d, ḋ, d̈, d⁽³⁾)(0) of the dynamic feedback, per world axis (rows), from `x0`, ξ(0) = `xi0`
/// and `r0`: d̈ = g + R e₃ ξ₁ − r̈_R and d⁽³⁾ = R (ω × e₃) ξ₁ + R e₃ ξ₂ − r_R⁽³⁾.
///
/// # Example
/// ```
/// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
/// use nalgebra::{Vector2, Vector3};
/// let r0 = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x0 = RigidBodyState::at_rest(Vector3::new(0.5, 0.0, 0.0));
/// // Hover thrust: no acceleration error.
/// let jet = aerobat_tests::dynamic_initial_jet(&x0, &Vector2::new(9.81, 0.0), &r0);
/// assert_eq!(jet[0], [0.5, 0.0, 0.0, 0.0]);
/// ```
#[must_use]
pub fn dynamic_initial_jet(
    x0: &RigidBodyState,
    xi0: &Vector2<f64>,
    r0: &ReferenceSample,
) -> [[f64; 4]; 3] {
    let r = x0.world_from_body.matrix();
    let e3 = Vector3::z();
    let jet = &r0.position_derivatives;
    let d = x0.position_world - jet[0];
    let d1 = x0.velocity_world - jet[1];
    let d2 = r0.gravity_world + r * e3 * xi0.x - jet[2];
    let d3 = r * x0.omega_body.cross(&e3) * xi0.x + r * e3 * xi0.y - jet[3];
    core::array::from_fn(|i| [d[i], d1[i], d2[i], d3[i]])
}

/// The designed world-coordinate error d(t) of the dynamic feedback (19) from the initial state
/// `x0`, controller state ξ(0) = `xi0` and reference sample `r0` (t relative to the start):
/// per axis the 4th-order ODE of the gains from [`dynamic_initial_jet`].
///
/// # Example
/// ```
/// use aerobat_control::DynamicGains;
/// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
/// use nalgebra::{Vector2, Vector3};
/// let r0 = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x0 = RigidBodyState::at_rest(Vector3::new(0.5, 0.0, 0.0));
/// let xi0 = Vector2::new(9.81, 0.0);
/// let d = aerobat_tests::designed_dynamic_error(&DynamicGains::default(), &x0, &xi0, &r0, 0.0);
/// assert_eq!(d, Vector3::new(0.5, 0.0, 0.0));
/// ```
#[must_use]
pub fn designed_dynamic_error(
    gains: &DynamicGains,
    x0: &RigidBodyState,
    xi0: &Vector2<f64>,
    r0: &ReferenceSample,
    t: f64,
) -> Vector3<f64> {
    let jet = dynamic_initial_jet(x0, xi0, r0);
    Vector3::from_fn(|i, _| designed_error(gains.position()[i].coefficients(), &jet[i], t))
}

/// (δ, δ̇)(0) that `x0` implies against `r0` (δ the twist of D = R_Rᵀ R, δ̇ from the relative
/// rate ω − Dᵀω̄_R through the tilt–twist rate map).
///
/// # Example
/// ```
/// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
/// use nalgebra::Vector3;
/// let r0 = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let mut x0 = RigidBodyState::at_rest(Vector3::zeros());
/// x0.world_from_body = aerobat_so3::rot_z(0.4);
/// let [delta, _] = aerobat_tests::twist_initial(&x0, &r0);
/// assert!((delta - 0.4).abs() < 1e-15);
/// ```
#[must_use]
pub fn twist_initial(x0: &RigidBodyState, r0: &ReferenceSample) -> [f64; 2] {
    let d = r0.world_from_reference.inverse() * x0.world_from_body;
    let tt = TiltTwist::from_rotation(&d).expect("initial state away from the singular set");
    let omega_d = x0.omega_body - d.inverse() * r0.omega_reference();
    [tt.twist(), tt.rates_from_omega(&omega_d).z]
}

/// δ(t) of the designed torsion dynamics (17) (2nd order; 3rd with the integral of δ, which
/// starts at 0) from the [`twist_initial`] that `x0` implies.
///
/// # Example
/// ```
/// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
/// use nalgebra::Vector3;
/// let r0 = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x0 = RigidBodyState::at_rest(Vector3::zeros());
/// assert_eq!(aerobat_tests::designed_twist(&[2.25, 3.0], &x0, &r0, 1.0), 0.0);
/// ```
#[must_use]
pub fn designed_twist(
    coefficients: &[f64],
    x0: &RigidBodyState,
    r0: &ReferenceSample,
    t: f64,
) -> f64 {
    designed_error(coefficients, &twist_initial(x0, r0), t)
}

/// The reference-coordinate error jet (d̄, d̄̇, d̄̈, d̄⁽³⁾)(0) that the quasi-static law implies
/// at `x0` against `r0` when its error along ē_z obeys the ODE of `along` (coefficients lowest
/// first: 2 plain, 3 with ∫d̄ᶻ, which starts at 0): with the transport matrices
/// M_k = R_Rᵀ R_R⁽ᵏ⁾, the force balance R_Rᵀ(r̈_R − g) + Σ C(2,k) M_k d̄⁽²⁻ᵏ⁾ = D e₃ ξ₁ and its
/// derivative R_Rᵀ r_R⁽³⁾ + Σ C(3,k) M_k d̄⁽³⁻ᵏ⁾ = D [(ω × e₃) ξ₁ + e₃ ξ₂], with ξ₁, ξ₂ chosen so
/// that d̄̈ᶻ, d̄⁽³⁾ᶻ obey (21a). Asserts that the full vectors reproduce the prescribed z
/// components (a consistency check of the solve).
///
/// # Example
/// ```
/// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
/// use nalgebra::Vector3;
/// let r0 = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x0 = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 0.2));
/// let jet = aerobat_tests::quasi_static_initial_jet(&[2.25, 3.0], &x0, &r0);
/// assert!((jet[2].z + 2.25 * 0.2).abs() < 1e-14);
/// ```
#[must_use]
pub fn quasi_static_initial_jet(
    along: &[f64],
    x0: &RigidBodyState,
    r0: &ReferenceSample,
) -> [Vector3<f64>; 4] {
    let (integral, c0, c1) = match along.len() {
        2 => (0.0, along[0], along[1]),
        3 => (along[0], along[1], along[2]),
        n => panic!("along-axis order {n}"),
    };
    let q = r0.world_from_reference.inverse();
    let m = transport_matrices(&r0.omega_derivatives);
    let d = q * x0.world_from_body;
    let dz = d * Vector3::z();
    let rd = &r0.position_derivatives;
    let db0 = q * (x0.position_world - rd[0]);
    let db1 = q * (x0.velocity_world - rd[1]) - m[1] * db0;
    let dz2 = -c1 * db1.z - c0 * db0.z;
    let a2 = q * (rd[2] - r0.gravity_world);
    let k2 = m[1] * db1 * 2.0 + m[2] * db0;
    let xi1 = (a2.z + dz2 + k2.z) / dz.z;
    let db2 = dz * xi1 - a2 - k2;
    let a3 = q * rd[3];
    let k3 = m[1] * db2 * 3.0 + m[2] * db1 * 3.0 + m[3] * db0;
    let u = d * x0.omega_body.cross(&Vector3::z());
    let dz3 = -c1 * dz2 - c0 * db1.z - integral * db0.z;
    let xi2 = (a3.z + dz3 + k3.z - u.z * xi1) / dz.z;
    let db3 = u * xi1 + dz * xi2 - a3 - k3;
    assert!(
        (db2.z - dz2).abs() < 1e-12 && (db3.z - dz3).abs() < 1e-12,
        "the force balance does not reproduce d̄̈ᶻ, d̄⁽³⁾ᶻ: {} vs {dz2}, {} vs {dz3}",
        db2.z,
        db3.z
    );
    [db0, db1, db2, db3]
}

/// The designed d̄(t) of the quasi-static feedback with (or without) integral action: along ē_z
/// the ODE of `along` (coefficients lowest first: 2 plain, 3 with ∫d̄ᶻ), across the ODE of
/// `lateral` (4 or 5 each), from the [`quasi_static_initial_jet`] (the integrals start at 0).
///
/// # Example
/// ```
/// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
/// use nalgebra::Vector3;
/// let r0 = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x0 = RigidBodyState::at_rest(Vector3::new(0.1, 0.0, 0.2));
/// let lateral = [1.0, 4.0, 6.0, 4.0];
/// let d = aerobat_tests::designed_quasi_static_integral_error(&[1.0, 2.0], [&lateral, &lateral], &x0, &r0, 0.0);
/// assert!((d - Vector3::new(0.1, 0.0, 0.2)).norm() < 1e-15);
/// ```
#[must_use]
pub fn designed_quasi_static_integral_error(
    along: &[f64],
    lateral: [&[f64]; 2],
    x0: &RigidBodyState,
    r0: &ReferenceSample,
    t: f64,
) -> Vector3<f64> {
    let jet = quasi_static_initial_jet(along, x0, r0);
    let lateral_at = |i: usize| designed_error(lateral[i], &jet.map(|v| v[i]), t);
    Vector3::new(
        lateral_at(0),
        lateral_at(1),
        designed_error(along, &[jet[0].z, jet[1].z], t),
    )
}

/// The designed reference-coordinate error d̄(t) of the plain quasi-static feedback (21):
/// d̄ᶻ by the 2nd-order ODE, d̄ˣ, d̄ʸ by the 4th-order ODEs of `gains`, from the
/// [`quasi_static_initial_jet`].
///
/// # Example
/// ```
/// use aerobat_control::QuasiStaticGains;
/// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
/// use nalgebra::Vector3;
/// let r0 = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x0 = RigidBodyState::at_rest(Vector3::zeros());
/// let d = aerobat_tests::designed_quasi_static_error(&QuasiStaticGains::default(), &x0, &r0, 2.0);
/// assert_eq!(d, Vector3::zeros());
/// ```
#[must_use]
pub fn designed_quasi_static_error(
    gains: &QuasiStaticGains,
    x0: &RigidBodyState,
    r0: &ReferenceSample,
    t: f64,
) -> Vector3<f64> {
    let lateral = gains.lateral();
    designed_quasi_static_integral_error(
        gains.along().coefficients(),
        [lateral[0].coefficients(), lateral[1].coefficients()],
        x0,
        r0,
        t,
    )
}
