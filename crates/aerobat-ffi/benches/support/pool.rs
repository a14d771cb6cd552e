//! The evaluation pool shared by the `ffi` bench and `examples/instruction_count`: 256 instants
//! along the paper's cycloid with the vehicle displaced from the reference (up to 0.3 m, 0.2 m/s,
//! 0.3 rad of twist, 0.2 rad/s), as Rust values and as the C structs of the ABI.

use aerobat_core::{Reference, ReferenceSample, RigidBodyState};
use aerobat_ffi::{AEROBAT_ORDER_SNAP, AerobatReference, AerobatState};
use aerobat_flat::{FlatReference, Heading, PaperCycloid};
use nalgebra::Vector3;

/// Entries in the pool (a power of two, so a cycling index is a mask).
pub const POOL: usize = 256;

fn row_major(m: &nalgebra::Matrix3<f64>) -> [f64; 9] {
    core::array::from_fn(|k| m[(k / 3, k % 3)])
}

/// `x` as the ABI's state.
pub fn c_state(x: &RigidBodyState) -> AerobatState {
    AerobatState {
        position_world: x.position_world.into(),
        velocity_world: x.velocity_world.into(),
        world_from_body: row_major(x.world_from_body.matrix()),
        omega_body: x.omega_body.into(),
    }
}

/// `r` as the ABI's reference sample.
pub fn c_reference(r: &ReferenceSample) -> AerobatReference {
    AerobatReference {
        t: r.t,
        position_derivatives: r.position_derivatives.map(Into::into),
        world_from_reference: row_major(r.world_from_reference.matrix()),
        omega_derivatives: r.omega_derivatives.map(Into::into),
        specific_thrust: r.specific_thrust,
        gravity_world: r.gravity_world.into(),
        order: AEROBAT_ORDER_SNAP,
    }
}

/// The pool's states and reference samples.
pub fn pool() -> Vec<(RigidBodyState, ReferenceSample)> {
    let reference = FlatReference::new(
        PaperCycloid::default(),
        Heading::Velocity,
        aerobat_core::standard_gravity(),
    )
    .expect("the paper's reference plans");
    (0..POOL)
        .map(|k| {
            let s = k as f64;
            let r = reference.sample(15.0 * s / POOL as f64).expect("regular");
            let twist = aerobat_so3::rot_z(0.3 * (0.7 * s).sin());
            let x = RigidBodyState::new(
                r.position() + Vector3::new(0.3 * (0.3 * s).sin(), 0.2 * (0.5 * s).cos(), 0.1),
                r.velocity() + Vector3::new(0.2 * (1.1 * s).sin(), 0.1, -0.1),
                r.world_from_reference * twist,
                twist.inverse() * r.omega_reference() + Vector3::new(0.2, -0.1, 0.1 * s.cos()),
            );
            (x, r)
        })
        .collect()
}
