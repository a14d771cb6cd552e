//! Writes what the C client (`examples/c/client.c`) flies: the paper's scenario with the dynamic
//! and the quasi-static law and the vertical loop with the dynamic law, each as a binary table of the
//! reference sampled at 500 Hz over 15 s, the initial state, and the Rust simulator's final
//! position error for the same setup (sampled-data loop at 500 Hz, the reference vehicle's ideal
//! rigid body integrated by RKMK4 with one 2 ms step per period). `cargo xtask ffi` runs it,
//! then the client, which flies the same loop through the C ABI and compares.
//!
//! Usage: `cargo run -p aerobat-ffi --example reference_table -- <out-dir>`. The format (all
//! little-endian f64): a header of 8 values (format version 1, law 0 dynamic / 1 quasi-static,
//! sample count N, period s, mass kg, Θxx, Θyy, Θzz kg·m²), the initial state (r, v, R
//! row-major, ω: 18 values), the Rust simulator's final position error d(T) = r − r_R (3), then
//! N samples of 50 values each: t, r_R … r_R⁽⁶⁾ (21), R_R row-major (9), ω̄_R … ω̄⃛_R (12),
//! f_R/m and two derivatives (3), gravity (3), order (0 snap, 1 full).

use std::io::Write;
use std::path::{Path, PathBuf};

use aerobat_control::{DynamicFeedback, DynamicGains, Pole, QuasiStaticFeedback, QuasiStaticGains};
use aerobat_core::{Controller, Reference, ReferenceSample, RigidBodyState};
use aerobat_flat::{Circle, FlatReference, Heading, PaperCycloid};
use aerobat_plant::{IdealQuadrotor, Quadrotor};
use aerobat_sim::{SimConfig, Simulation};
use aerobat_so3::rot_z;
use nalgebra::Vector3;

const PERIOD: f64 = 0.002;
const DURATION: f64 = 15.0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .ok_or("usage: reference_table <out-dir>")?,
    );
    std::fs::create_dir_all(&out)?;
    let gravity = aerobat_core::standard_gravity();
    let paper = FlatReference::new(PaperCycloid::default(), Heading::Velocity, gravity)?;
    let vertical_loop =
        FlatReference::new(Circle::default_vertical_loop(), Heading::Velocity, gravity)?;
    let d0 = Vector3::new(1.0, 0.5, 0.0);
    let delta0 = 0.99 * core::f64::consts::PI;
    // The quasi-static law meets its orthogonal singular set on the loop from δ(0) = 0.99π, so
    // the loop is flown with the dynamic law only.
    let flights: [(&str, &dyn Reference, &[u32]); 2] =
        [("paper", &paper, &[0, 1]), ("loop", &vertical_loop, &[0])];
    for (name, reference, laws) in flights {
        for &law in laws {
            let path = out.join(format!(
                "{name}-{}.bin",
                ["dynamic", "quasi-static"][law as usize]
            ));
            write_table(&path, reference, law, d0, delta0)?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// The initial state of aerobat's scenarios: r_R + d(0), ṙ_R, R_R·Rz(δ₀), Rz(δ₀)ᵀ ω̄_R.
fn initial_state(r0: &ReferenceSample, d0: Vector3<f64>, delta0: f64) -> RigidBodyState {
    let twist = rot_z(delta0);
    RigidBodyState::new(
        r0.position() + d0,
        *r0.velocity(),
        r0.world_from_reference * twist,
        twist.inverse() * r0.omega_reference(),
    )
}

/// The Rust simulator's final state for `law` from `x0`.
fn simulate<C: Controller>(
    law: C,
    reference: &dyn Reference,
    x0: RigidBodyState,
) -> Result<RigidBodyState, String> {
    let config = SimConfig::new(PERIOD, DURATION).with_control_period(PERIOD);
    let sim = Simulation::new(IdealQuadrotor::reference(), law, reference, x0, config)
        .map_err(|e| e.to_string())?;
    let report = sim.run(&mut ());
    report.result.map_err(|e| e.to_string())?;
    Ok(report.final_rigid_body)
}

fn write_table(
    path: &Path,
    reference: &dyn Reference,
    law: u32,
    d0: Vector3<f64>,
    delta0: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let params = *Quadrotor::reference().params().rigid_body();
    let n = (DURATION / PERIOD).round() as usize + 1;
    let r0 = reference.sample(0.0)?;
    let x0 = initial_state(&r0, d0, delta0);
    let p = Pole::Real(aerobat_control::DEFAULT_POLE);
    let final_state = if law == 0 {
        simulate(
            DynamicFeedback::new(params, DynamicGains::from_poles(&[p; 4], &[p; 2])?),
            reference,
            x0,
        )?
    } else {
        let gains = QuasiStaticGains::from_poles(&[p; 2], &[p; 4], &[p; 2])?;
        simulate(QuasiStaticFeedback::new(params, gains), reference, x0)?
    };
    let d_end = final_state.position_world - reference.sample(time(n - 1, n))?.position();

    let mut values: Vec<f64> = Vec::with_capacity(8 + 18 + 3 + 50 * n);
    let inertia = params.inertia();
    values.extend([1.0, f64::from(law), n as f64, PERIOD, params.mass()]);
    values.extend([inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)]]);
    push_state(&mut values, &x0);
    values.extend(d_end.iter());
    for k in 0..n {
        let r = reference.sample(time(k, n))?;
        values.push(r.t);
        for d in &r.position_derivatives {
            values.extend(d.iter());
        }
        push_matrix(&mut values, r.world_from_reference.matrix());
        for w in &r.omega_derivatives {
            values.extend(w.iter());
        }
        values.extend(r.specific_thrust);
        values.extend(r.gravity_world.iter());
        values.push(f64::from(u8::from(
            r.order == aerobat_core::ReferenceOrder::Full,
        )));
    }
    let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
    for v in values {
        file.write_all(&v.to_le_bytes())?;
    }
    file.flush()?;
    Ok(())
}

/// The simulator's step times (`SimConfig`): k·dt, and the duration itself at the last step;
/// the client integrates over their differences.
fn time(k: usize, n: usize) -> f64 {
    if k + 1 >= n {
        DURATION
    } else {
        k as f64 * PERIOD
    }
}

fn push_matrix(values: &mut Vec<f64>, m: &nalgebra::Matrix3<f64>) {
    for i in 0..3 {
        for j in 0..3 {
            values.push(m[(i, j)]);
        }
    }
}

fn push_state(values: &mut Vec<f64>, x: &RigidBodyState) {
    values.extend(x.position_world.iter());
    values.extend(x.velocity_world.iter());
    push_matrix(values, x.world_from_body.matrix());
    values.extend(x.omega_body.iter());
}
