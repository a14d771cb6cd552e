//! Tests of the allocation: the "+" matrix against the paper's A entry by entry and against
//! its geometric reading (torque p × F e_z, reaction torques ±b), the "x" layout as the "+"
//! layout turned by −45°, round trips A·(A⁻¹w) = w for "+", "x" and random geometries, and the
//! typed construction errors.

use aerobat_core::Wrench;
use approx::assert_relative_eq;
use nalgebra::{Matrix4, Rotation3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::{Allocation, Layout, PlantError, RotorGeometry, Spin};

const A: f64 = 0.17;
const B: f64 = 0.016;

/// A random valid four-rotor geometry: arms of 0.1–0.3 m at random angles (at least 30° apart),
/// hubs up to 5 cm above or below the center of mass, two clockwise and two counter-clockwise
/// rotors in random order, b in [0.005, 0.03] m.
pub(crate) fn random_geometry(rng: &mut Xoshiro256PlusPlus) -> RotorGeometry {
    loop {
        let angles: [f64; 4] =
            core::array::from_fn(|_| core::f64::consts::TAU * rng.random::<f64>());
        let separated = (0..4).all(|i| {
            (0..i).all(|j| {
                let d = (angles[i] - angles[j]).rem_euclid(core::f64::consts::TAU);
                d.min(core::f64::consts::TAU - d) > 0.5
            })
        });
        if !separated {
            continue;
        }
        let positions = angles.map(|phi| {
            let r = 0.1 + 0.2 * rng.random::<f64>();
            Vector3::new(
                r * phi.cos(),
                r * phi.sin(),
                0.1 * rng.random::<f64>() - 0.05,
            )
        });
        let mut spins = [
            Spin::Clockwise,
            Spin::Clockwise,
            Spin::CounterClockwise,
            Spin::CounterClockwise,
        ];
        for i in (1..4).rev() {
            let j = rng.random_range(0..=i);
            spins.swap(i, j);
        }
        let b = 0.005 + 0.025 * rng.random::<f64>();
        let g = RotorGeometry::from_spins(positions, spins, b).expect("b > 0");
        if Allocation::from_geometry(g).is_ok() {
            return g;
        }
    }
}

/// A seeded random wrench of the size a 1 kg quadrotor commands.
fn random_wrench(rng: &mut Xoshiro256PlusPlus) -> Wrench {
    let mut u = || 2.0 * rng.random::<f64>() - 1.0;
    Wrench::new(10.0 + 10.0 * u(), Vector3::new(u(), u(), 0.2 * u()))
}

fn paper_a(a: f64, b: f64) -> Matrix4<f64> {
    Matrix4::new(
        1.0, 1.0, 1.0, 1.0, //
        a, -a, 0.0, 0.0, //
        0.0, 0.0, a, -a, //
        b, b, -b, -b,
    )
}

#[test]
fn plus_matrix_is_the_papers_a_entry_by_entry() {
    for (a, b) in [(A, B), (0.25, 0.01), (1.0, 1.0)] {
        let alloc = Allocation::plus(a, b).expect("valid");
        assert_eq!(*alloc.matrix(), paper_a(a, b), "a = {a}, b = {b}");
        assert_relative_eq!(
            alloc.matrix().determinant(),
            8.0 * a * a * b,
            max_relative = 1e-12
        );
    }
}

#[test]
fn geometric_reading_of_a_holds() {
    // docs/conventions.md: rotor 1 at +a e_y, 2 at −a e_y, 3 at −a e_x, 4 at +a e_x, factors +b, +b, −b, −b.
    let positions = [
        Vector3::new(0.0, A, 0.0),
        Vector3::new(0.0, -A, 0.0),
        Vector3::new(-A, 0.0, 0.0),
        Vector3::new(A, 0.0, 0.0),
    ];
    let factors = [B, B, -B, -B];
    let paper = paper_a(A, B);
    for i in 0..4 {
        // Independently of `allocation_matrix`: the wrench of a unit force on rotor i alone.
        let torque = aerobat_so3::hat(&positions[i]) * Vector3::z() + Vector3::z() * factors[i];
        assert_eq!(paper[(0, i)], 1.0);
        assert_eq!(
            torque,
            Vector3::new(paper[(1, i)], paper[(2, i)], paper[(3, i)]),
            "rotor {}",
            i + 1
        );
    }
    let spins = [
        Spin::Clockwise,
        Spin::Clockwise,
        Spin::CounterClockwise,
        Spin::CounterClockwise,
    ];
    let g = RotorGeometry::from_spins(positions, spins, B).expect("valid");
    assert_eq!(g.allocation_matrix(), paper);
    assert_eq!(g, RotorGeometry::layout(Layout::Plus, A, B).expect("valid"));
    // A hub height changes nothing (e_z × e_z = 0).
    let lifted = RotorGeometry {
        positions_body: positions.map(|p| p + Vector3::z() * 0.04),
        ..g
    };
    assert_eq!(lifted.allocation_matrix(), paper);
}

#[test]
fn plus_inverse_matches_the_closed_form() {
    let alloc = Allocation::plus(A, B).expect("valid");
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    for _ in 0..100 {
        let w = random_wrench(&mut rng);
        let (f, t) = (w.thrust, w.torque_body);
        let expected = [
            f / 4.0 + t.x / (2.0 * A) + t.z / (4.0 * B),
            f / 4.0 - t.x / (2.0 * A) + t.z / (4.0 * B),
            f / 4.0 + t.y / (2.0 * A) - t.z / (4.0 * B),
            f / 4.0 - t.y / (2.0 * A) - t.z / (4.0 * B),
        ];
        let got = alloc.forces_from_wrench(&w);
        for i in 0..4 {
            assert_relative_eq!(got[i], expected[i], epsilon = 1e-12);
        }
    }
}

#[test]
fn x_layout_is_the_plus_layout_turned_by_minus_45_degrees() {
    let plus = Allocation::plus(A, B).expect("valid");
    let x = Allocation::x(A, B).expect("valid");
    let p = x.geometry().positions_body;
    // Numbering: 1 front-left, 2 rear-right, 3 rear-left, 4 front-right (body x forward, y left).
    let quadrant = |v: &Vector3<f64>| (v.x.signum(), v.y.signum());
    assert_eq!(quadrant(&p[0]), (1.0, 1.0));
    assert_eq!(quadrant(&p[1]), (-1.0, -1.0));
    assert_eq!(quadrant(&p[2]), (-1.0, 1.0));
    assert_eq!(quadrant(&p[3]), (1.0, -1.0));
    assert_eq!(x.geometry().torque_factors, [B, B, -B, -B]);
    let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), -core::f64::consts::FRAC_PI_4);
    for (px, pp) in p.iter().zip(plus.geometry().positions_body.iter()) {
        assert_relative_eq!(*px, turn * pp, epsilon = 1e-15);
        assert_relative_eq!(px.norm(), A, epsilon = 1e-15);
    }
    // The same forces make the same thrust and yaw torque, and the roll/pitch torque turns too.
    let forces = [1.0, 2.5, 0.7, 3.1];
    let (wx, wp) = (
        x.wrench_from_forces(&forces),
        plus.wrench_from_forces(&forces),
    );
    assert_relative_eq!(wx.thrust, wp.thrust, epsilon = 1e-15);
    assert_relative_eq!(wx.torque_body, turn * wp.torque_body, epsilon = 1e-15);
    assert_relative_eq!(
        x.matrix().determinant(),
        8.0 * A * A * B,
        max_relative = 1e-12
    );
}

#[test]
fn round_trips_hold_for_plus_x_and_random_geometries() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let mut allocations = vec![
        Allocation::plus(A, B).expect("valid"),
        Allocation::x(A, B).expect("valid"),
    ];
    for _ in 0..20 {
        allocations.push(
            Allocation::from_geometry(random_geometry(&mut rng)).expect("random geometry is valid"),
        );
    }
    for alloc in &allocations {
        assert_relative_eq!(
            alloc.matrix() * alloc.inverse(),
            Matrix4::identity(),
            epsilon = 1e-12
        );
        for _ in 0..200 {
            let w = random_wrench(&mut rng);
            let back = alloc.wrench_from_forces(&alloc.forces_from_wrench(&w));
            assert_relative_eq!(back.thrust, w.thrust, epsilon = 1e-12, max_relative = 1e-12);
            assert_relative_eq!(
                back.torque_body,
                w.torque_body,
                epsilon = 1e-12,
                max_relative = 1e-12
            );
            let forces: [f64; 4] = core::array::from_fn(|_| 8.0 * rng.random::<f64>());
            let again = alloc.forces_from_wrench(&alloc.wrench_from_forces(&forces));
            for i in 0..4 {
                assert_relative_eq!(again[i], forces[i], epsilon = 1e-12);
            }
        }
    }
}

#[test]
fn zero_arm_length_is_a_typed_error() {
    assert!(matches!(
        Allocation::plus(0.0, B),
        Err(PlantError::NonPositive { name: "arm_length", value }) if value == 0.0
    ));
    assert!(matches!(
        Allocation::x(f64::NAN, B),
        Err(PlantError::NonFinite { name: "arm_length" })
    ));
}

#[test]
fn zero_torque_coefficient_is_a_typed_error() {
    assert!(matches!(
        Allocation::plus(A, 0.0),
        Err(PlantError::NonPositive {
            name: "torque_coefficient",
            ..
        })
    ));
    assert!(matches!(
        Allocation::x(A, -0.01),
        Err(PlantError::NonPositive {
            name: "torque_coefficient",
            ..
        })
    ));
}

#[test]
fn singular_geometries_are_typed_errors() {
    let plus = RotorGeometry::layout(Layout::Plus, A, B).expect("valid");
    // All rotors spinning the same way: no yaw authority.
    let same_spin = RotorGeometry {
        torque_factors: [B; 4],
        ..plus
    };
    // All rotors on the body x axis: no roll authority.
    let collinear = RotorGeometry {
        positions_body: [
            Vector3::new(0.1, 0.0, 0.0),
            Vector3::new(-0.1, 0.0, 0.0),
            Vector3::new(0.2, 0.0, 0.0),
            Vector3::new(-0.2, 0.0, 0.0),
        ],
        ..plus
    };
    // Zero reaction torque on every rotor.
    let no_reaction = RotorGeometry {
        torque_factors: [0.0; 4],
        ..plus
    };
    for g in [same_spin, collinear, no_reaction] {
        match Allocation::from_geometry(g) {
            Err(PlantError::SingularGeometry {
                reciprocal_condition,
            }) => assert!(reciprocal_condition < 1e-9),
            other => panic!("expected a singular geometry, got {other:?}"),
        }
    }
    let nan = RotorGeometry {
        torque_factors: [B, f64::NAN, -B, -B],
        ..plus
    };
    assert!(matches!(
        Allocation::from_geometry(nan),
        Err(PlantError::NonFinite { .. })
    ));
}
