//! The plain C structs and constants of the ABI (what `include/aerobat.h` declares): status
//! codes, the configuration, the measured state, the reference sample, the outputs and the
//! opaque controller storage. Units are SI, frames as in docs/conventions.md: world z up,
//! `world_from_body` = R with the body axes as columns, ω in body coordinates. Matrices are
//! row-major `double[9]` (element (i, j) at `[3 * i + j]`). The `*F32` structs are the same in
//! `float`, for the single-precision controller (`AerobatControllerF32`, the `*_f32` functions);
//! the configuration is `double` for both (the design is computed in double and rounded once).

/// A status code: `AEROBAT_STATUS_OK` or why a call failed (`aerobat_status_message` names it).
pub type AerobatStatus = i32;

/// The call succeeded.
pub const AEROBAT_STATUS_OK: AerobatStatus = 0;
/// A required pointer argument was NULL.
pub const AEROBAT_STATUS_NULL_POINTER: AerobatStatus = 1;
/// The controller memory does not hold a controller made by `aerobat_controller_create`.
pub const AEROBAT_STATUS_NOT_CREATED: AerobatStatus = 2;
/// `law` or `estimator` of the configuration is not one of the defined constants.
pub const AEROBAT_STATUS_INVALID_LAW: AerobatStatus = 3;
/// The vehicle (mass, inertia) is rejected: non-finite, not positive, not symmetric, not
/// positive definite or violating the triangle inequality of inertia.
pub const AEROBAT_STATUS_INVALID_VEHICLE: AerobatStatus = 4;
/// A pole list is rejected: wrong count, more than `AEROBAT_MAX_POLES` entries, non-finite or
/// not strictly stable.
pub const AEROBAT_STATUS_INVALID_POLES: AerobatStatus = 5;
/// A threshold or an anti-windup limit is rejected (non-finite, negative, out of range).
pub const AEROBAT_STATUS_INVALID_LIMIT: AerobatStatus = 6;
/// `aerobat_controller_reset` has not been called since creation.
pub const AEROBAT_STATUS_NOT_STARTED: AerobatStatus = 7;
/// A state or reference input is NaN or infinite.
pub const AEROBAT_STATUS_NON_FINITE: AerobatStatus = 8;
/// A rotation matrix of the input is not a rotation (|RᵀR − I| > 1e-6 or det R < 0).
pub const AEROBAT_STATUS_INVALID_ROTATION: AerobatStatus = 9;
/// The reference sample has fewer derivatives than the law reads (`order`).
pub const AEROBAT_STATUS_REFERENCE_ORDER: AerobatStatus = 10;
/// Singular: the thrust (ξ₁ or f/m) is within the free-fall threshold; the margin is ξ₁, m/s².
pub const AEROBAT_STATUS_SINGULAR_FREE_FALL: AerobatStatus = 11;
/// Singular: the body thrust axis is antipodal to the reference one; the margin is 1 + D_zᶻ.
pub const AEROBAT_STATUS_SINGULAR_ANTIPODAL: AerobatStatus = 12;
/// Singular: the body thrust axis is orthogonal to the reference one (quasi-static law); the
/// margin is D_zᶻ.
pub const AEROBAT_STATUS_SINGULAR_ORTHOGONAL: AerobatStatus = 13;
/// Singular in another way the law reports; the margin is the law's own measure.
pub const AEROBAT_STATUS_SINGULAR_OTHER: AerobatStatus = 14;
/// `aerobat_controller_advance` without a successful evaluation since the last advance or reset.
pub const AEROBAT_STATUS_NO_EVALUATION: AerobatStatus = 15;
/// The control period is not finite and positive.
pub const AEROBAT_STATUS_INVALID_PERIOD: AerobatStatus = 16;
/// The allocation matrix is non-finite or singular; the margin is |det A| / Π‖rowᵢ‖ ∈ [0, 1].
pub const AEROBAT_STATUS_SINGULAR_ALLOCATION: AerobatStatus = 17;

/// `law`: the dynamic feedback (Konz & Rudolph §4.1), controller state ξ = (f/m, ḟ/m).
pub const AEROBAT_LAW_DYNAMIC: u32 = 0;
/// `law`: the quasi-static feedback (§4.2), no controller state but the integral options'.
pub const AEROBAT_LAW_QUASI_STATIC: u32 = 1;

/// `estimator`: none.
pub const AEROBAT_ESTIMATOR_NONE: u32 = 0;
/// `estimator`: the thrust scale k̂ (r̈ = g + k̂ R e₃ f/m).
pub const AEROBAT_ESTIMATOR_THRUST_SCALE: u32 = 1;
/// `estimator`: an additive acceleration â on the three world axes.
pub const AEROBAT_ESTIMATOR_DISTURBANCE: u32 = 2;
/// `estimator`: k̂ along the body thrust axis and â across it.
pub const AEROBAT_ESTIMATOR_BOTH: u32 = 3;

/// `order` of a reference sample: r_R to r_R⁽⁴⁾ and ω̄_R, ω̄̇_R (the dynamic law's need).
pub const AEROBAT_ORDER_SNAP: u32 = 0;
/// `order` of a reference sample: r_R to r_R⁽⁶⁾ and ω̄_R to its third derivative (the
/// quasi-static law's need).
pub const AEROBAT_ORDER_FULL: u32 = 1;

/// Most entries of a pole list.
pub const AEROBAT_MAX_POLES: usize = 5;

/// Bytes of controller memory (`AerobatController`); at least the size of the largest law.
pub const AEROBAT_CONTROLLER_SIZE: usize = 2304;
/// Alignment of controller memory, bytes.
pub const AEROBAT_CONTROLLER_ALIGN: usize = 8;
/// `AEROBAT_CONTROLLER_SIZE` in 8-byte words (the storage array's length).
pub const AEROBAT_CONTROLLER_WORDS: usize = 288;

const _: () = assert!(AEROBAT_CONTROLLER_WORDS * 8 == AEROBAT_CONTROLLER_SIZE);

/// Bytes of single-precision controller memory (`AerobatControllerF32`); aligned to
/// `AEROBAT_CONTROLLER_ALIGN`.
pub const AEROBAT_CONTROLLER_F32_SIZE: usize = 1856;
/// `AEROBAT_CONTROLLER_F32_SIZE` in 8-byte words.
pub const AEROBAT_CONTROLLER_F32_WORDS: usize = 232;

const _: () = assert!(AEROBAT_CONTROLLER_F32_WORDS * 8 == AEROBAT_CONTROLLER_F32_SIZE);

/// Storage for one controller, owned by the caller (static, stack or heap) and initialized by
/// `aerobat_controller_create`. Its contents are private; copy it only as a whole.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct AerobatController {
    /// Opaque.
    pub storage: [u64; AEROBAT_CONTROLLER_WORDS],
}

/// Storage for one single-precision controller (the law computes in `float`), owned by the
/// caller and initialized by `aerobat_controller_create_f32`. Its contents are private.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct AerobatControllerF32 {
    /// Opaque.
    pub storage: [u64; AEROBAT_CONTROLLER_F32_WORDS],
}

/// One pole, rad/s: `im == 0` is the real pole `re` (counts once), otherwise the conjugate pair
/// `re ± i·im` (counts twice).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatPole {
    /// Real part, rad/s (negative: stable).
    pub re: f64,
    /// Imaginary part, rad/s; 0 for a real pole.
    pub im: f64,
}

/// A pole list: the first `count` entries of `poles`. The poles of a subsystem of order N
/// (counting pairs twice) are N for the plain law or N + 1 to add the integral of the error.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatPoles {
    /// The poles.
    pub poles: [AerobatPole; AEROBAT_MAX_POLES],
    /// How many entries of `poles` are used.
    pub count: u32,
}

/// Limits of the integral action and the estimator (anti-windup), physical units.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AerobatAntiWindup {
    /// Largest acceleration the position integrals may command, m/s².
    pub acceleration: f64,
    /// Largest angular acceleration the twist integral may command, rad/s².
    pub angular_acceleration: f64,
    /// Bounds of the thrust scale estimate k̂ (min ≤ 1 ≤ max).
    pub thrust_scale_min: f64,
    /// See `thrust_scale_min`.
    pub thrust_scale_max: f64,
    /// Bound of each component of the disturbance estimate â, m/s².
    pub disturbance: f64,
    /// Thrust range (N) inside which integrals and estimates run (outside: frozen);
    /// −INFINITY/INFINITY for any thrust.
    pub thrust_min: f64,
    /// See `thrust_min`.
    pub thrust_max: f64,
}

/// How to build a controller. Start from `aerobat_config_default`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AerobatConfig {
    /// `AEROBAT_LAW_DYNAMIC` or `AEROBAT_LAW_QUASI_STATIC`.
    pub law: u32,
    /// The controller's model of the vehicle mass, kg.
    pub mass: f64,
    /// The controller's model of the inertia Θ, body coordinates, kg·m², row-major.
    pub inertia_body: [f64; 9],
    /// Dynamic law: the position error poles of every world axis (4, or 5 with the integral).
    /// Quasi-static law: the poles of both lateral error axes (4, or 5).
    pub position_poles: AerobatPoles,
    /// Quasi-static law: the poles of the error along the thrust axis (2, or 3). Unused by the
    /// dynamic law.
    pub along_poles: AerobatPoles,
    /// The twist error poles (2, or 3 with the integral).
    pub twist_poles: AerobatPoles,
    /// One of `AEROBAT_ESTIMATOR_*`.
    pub estimator: u32,
    /// The estimator's two poles (`count` 0: a double pole at −4 rad/s).
    pub estimator_poles: AerobatPoles,
    /// Anti-windup limits (used with an integral or an estimator).
    pub anti_windup: AerobatAntiWindup,
    /// Free-fall threshold on the specific thrust, m/s².
    pub free_fall_threshold: f64,
    /// Antipodal threshold on 1 + D_zᶻ.
    pub antipodal_threshold: f64,
    /// Orthogonal threshold on D_zᶻ (quasi-static law).
    pub orthogonal_threshold: f64,
}

/// The measured rigid-body state.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatState {
    /// r, world coordinates, m.
    pub position_world: [f64; 3],
    /// ṙ, world coordinates, m/s.
    pub velocity_world: [f64; 3],
    /// R (body → world), row-major; its columns are the body axes in world coordinates.
    pub world_from_body: [f64; 9],
    /// ω = vee(RᵀṘ), body coordinates, rad/s.
    pub omega_body: [f64; 3],
}

/// One sample of the reference at time `t` (what aerobat's flatness map produces).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatReference {
    /// Time, s.
    pub t: f64,
    /// r_R, ṙ_R, …, r_R⁽⁶⁾, world coordinates (m, m/s, …, m/s⁶); above `order`, zero.
    pub position_derivatives: [[f64; 3]; 7],
    /// R_R (reference → world), row-major; its last column is the reference thrust axis.
    pub world_from_reference: [f64; 9],
    /// ω̄_R = vee(R_RᵀṘ_R) and its first three derivatives, reference coordinates (rad/s, …);
    /// above `order`, zero.
    pub omega_derivatives: [[f64; 3]; 4],
    /// f_R/m = ‖r̈_R − g‖ and its first two derivatives (m/s², m/s³, m/s⁴).
    pub specific_thrust: [f64; 3],
    /// The gravity vector, world coordinates, m/s².
    pub gravity_world: [f64; 3],
    /// `AEROBAT_ORDER_SNAP` or `AEROBAT_ORDER_FULL`.
    pub order: u32,
}

/// Thrust and body torque.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatWrench {
    /// Collective thrust along body z, N.
    pub thrust: f64,
    /// Torque, body coordinates, N·m.
    pub torque_body: [f64; 3],
}

/// The rate-loop command: collective thrust, body-rate setpoint and its feed-forward.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatRateCommand {
    /// Collective thrust along body z, N.
    pub thrust: f64,
    /// ω_cmd, body coordinates, rad/s: the law's integral of its own ω̇ command, started at the
    /// measured ω by `aerobat_controller_reset`.
    pub omega_body: [f64; 3],
    /// The feed-forward ω̇ (the law's commanded angular acceleration), body coordinates, rad/s².
    pub omega_dot_body: [f64; 3],
}

/// A factored rotor allocation: rotor forces f = A⁻¹ (thrust, τ) for the 4 × 4 matrix A given
/// to `aerobat_allocation_create`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatAllocation {
    /// A⁻¹, row-major: rotor forces (N) from (thrust N, τₓ, τ_y, τ_z N·m).
    pub rotor_from_wrench: [f64; 16],
}

/// What the law reports on every evaluation.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatDiagnostics {
    /// Tilt error α ∈ [0, π], rad.
    pub tilt_angle: f64,
    /// Twist error δ ∈ (−π, π], rad.
    pub twist_angle: f64,
    /// D_zᶻ = ⟨ē_z, e_z⟩.
    pub thrust_axis_alignment: f64,
    /// The specific thrust the law uses, m/s² (signed).
    pub free_fall_margin: f64,
    /// Distance to the law's singular set (1 + D_zᶻ dynamic, D_zᶻ quasi-static).
    pub singularity_margin: f64,
    /// d̄ = R_Rᵀ (r − r_R), reference coordinates, m.
    pub position_error_reference: [f64; 3],
    /// On an `AEROBAT_STATUS_SINGULAR_*` status: the margin of the singular set met (see the
    /// status); NaN otherwise.
    pub error_margin: f64,
}

/// `AerobatState` in `float`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatStateF32 {
    /// r, world coordinates, m.
    pub position_world: [f32; 3],
    /// ṙ, world coordinates, m/s.
    pub velocity_world: [f32; 3],
    /// R (body → world), row-major; |RᵀR − I| ≤ 1e-5 per entry.
    pub world_from_body: [f32; 9],
    /// ω = vee(RᵀṘ), body coordinates, rad/s.
    pub omega_body: [f32; 3],
}

/// `AerobatReference` in `float`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatReferenceF32 {
    /// Time, s.
    pub t: f32,
    /// r_R, ṙ_R, …, r_R⁽⁶⁾, world coordinates (m, m/s, …, m/s⁶); above `order`, zero.
    pub position_derivatives: [[f32; 3]; 7],
    /// R_R (reference → world), row-major; |R_RᵀR_R − I| ≤ 1e-5 per entry.
    pub world_from_reference: [f32; 9],
    /// ω̄_R and its first three derivatives, reference coordinates; above `order`, zero.
    pub omega_derivatives: [[f32; 3]; 4],
    /// f_R/m = ‖r̈_R − g‖ and its first two derivatives (m/s², m/s³, m/s⁴).
    pub specific_thrust: [f32; 3],
    /// The gravity vector, world coordinates, m/s².
    pub gravity_world: [f32; 3],
    /// `AEROBAT_ORDER_SNAP` or `AEROBAT_ORDER_FULL`.
    pub order: u32,
}

/// `AerobatWrench` in `float`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatWrenchF32 {
    /// Collective thrust along body z, N.
    pub thrust: f32,
    /// Torque, body coordinates, N·m.
    pub torque_body: [f32; 3],
}

/// `AerobatRateCommand` in `float`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatRateCommandF32 {
    /// Collective thrust along body z, N.
    pub thrust: f32,
    /// ω_cmd, body coordinates, rad/s (started at the measured ω by
    /// `aerobat_controller_reset_f32`).
    pub omega_body: [f32; 3],
    /// The feed-forward ω̇, body coordinates, rad/s².
    pub omega_dot_body: [f32; 3],
}

/// `AerobatAllocation` in `float` (factored in double by `aerobat_allocation_create_f32`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatAllocationF32 {
    /// A⁻¹, row-major: rotor forces (N) from (thrust N, τₓ, τ_y, τ_z N·m).
    pub rotor_from_wrench: [f32; 16],
}

/// `AerobatDiagnostics` in `float`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AerobatDiagnosticsF32 {
    /// Tilt error α ∈ [0, π], rad.
    pub tilt_angle: f32,
    /// Twist error δ ∈ (−π, π], rad.
    pub twist_angle: f32,
    /// D_zᶻ = ⟨ē_z, e_z⟩.
    pub thrust_axis_alignment: f32,
    /// The specific thrust the law uses, m/s² (signed).
    pub free_fall_margin: f32,
    /// Distance to the law's singular set (1 + D_zᶻ dynamic, D_zᶻ quasi-static).
    pub singularity_margin: f32,
    /// d̄ = R_Rᵀ (r − r_R), reference coordinates, m.
    pub position_error_reference: [f32; 3],
    /// On an `AEROBAT_STATUS_SINGULAR_*` status: the margin of the singular set met; NaN
    /// otherwise.
    pub error_margin: f32,
}
