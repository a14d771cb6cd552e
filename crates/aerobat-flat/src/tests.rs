//! Unit tests of the primitives, the heading strategies, the flatness map, time scaling and the
//! feasibility scan: every derivative against eighth-order central differences of the level
//! below on seeded random parameters, the flatness identities, the loop and the barrel roll
//! upside down, free fall and undefined headings reported with their instant, and a counting
//! allocator showing that sampling allocates nothing.

use aerobat_core::{
    Reference, ReferenceError, ReferenceOrder, ReferenceSample, RigidBodyParams, Wrench,
    standard_gravity,
};
use aerobat_so3::hat;
use nalgebra::{Matrix3, Matrix4, Rotation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::*;

/// A global allocator that counts allocations per thread (tests only), so that a test can show
/// that sampling allocates nothing.
mod counting_allocator {
    #![allow(unsafe_code)]
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    thread_local! {
        static COUNT: Cell<usize> = const { Cell::new(0) };
    }

    /// Forwards to the system allocator and counts allocations on the calling thread.
    pub struct Counting;

    fn bump() {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
    }

    // SAFETY: every method forwards its arguments unchanged to `System`, which upholds the
    // `GlobalAlloc` contract; the counter is a plain thread-local `Cell` that never allocates.
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            bump();
            // SAFETY: forwarded from the caller's contract.
            unsafe { System.alloc(layout) }
        }
        unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
            bump();
            // SAFETY: forwarded from the caller's contract.
            unsafe { System.alloc_zeroed(layout) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            // SAFETY: forwarded from the caller's contract.
            unsafe { System.dealloc(ptr, layout) }
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            bump();
            // SAFETY: forwarded from the caller's contract.
            unsafe { System.realloc(ptr, layout, new_size) }
        }
    }

    #[global_allocator]
    static GLOBAL: Counting = Counting;

    /// Allocations made so far on this thread.
    pub fn allocations() -> usize {
        COUNT.try_with(Cell::get).unwrap_or(0)
    }
}

fn uniform<R: Rng>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
}

fn random_vector<R: Rng>(rng: &mut R, scale: f64) -> Vector3<f64> {
    Vector3::new(
        uniform(rng, -scale, scale),
        uniform(rng, -scale, scale),
        uniform(rng, -scale, scale),
    )
}

fn random_unit<R: Rng>(rng: &mut R) -> Vector3<f64> {
    loop {
        let v = random_vector(rng, 1.0);
        if v.norm() > 0.2 && v.norm() <= 1.0 {
            return v.normalize();
        }
    }
}

fn params() -> RigidBodyParams {
    RigidBodyParams::new(
        0.8,
        Matrix3::new(
            0.005, 0.0003, -0.0001, 0.0003, 0.006, 0.0002, -0.0001, 0.0002, 0.009,
        ),
    )
    .expect("valid inertia")
}

/// Eighth-order central difference of `f` at t with step h.
fn fd(f: &dyn Fn(f64) -> Vec<f64>, t: f64, h: f64) -> Vec<f64> {
    const C: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
    let mut out = vec![0.0; f(t).len()];
    for (k, c) in C.iter().enumerate() {
        let step = (k + 1) as f64 * h;
        let (p, m) = (f(t + step), f(t - step));
        for i in 0..out.len() {
            out[i] += c * (p[i] - m[i]) / h;
        }
    }
    out
}

fn flat_v(v: &Vector3<f64>) -> Vec<f64> {
    v.iter().copied().collect()
}

fn flat_m(m: &Matrix3<f64>) -> Vec<f64> {
    m.iter().copied().collect()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn diff_norm(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Comparisons of one quantity collected over the test times: (exact, approximation).
#[derive(Default)]
struct Collected {
    pairs: Vec<(&'static str, Vec<f64>, Vec<f64>)>,
}

impl Collected {
    fn push(&mut self, name: &'static str, exact: Vec<f64>, approx: Vec<f64>) {
        self.pairs.push((name, exact, approx));
    }

    /// Relative error ‖approx − exact‖ / max(‖exact‖, 1% of the largest ‖exact‖ of the same
    /// quantity) must stay below `tol`.
    fn assert_below(&self, case: &str, tol: f64) -> f64 {
        let mut worst: f64 = 0.0;
        let names: Vec<&str> = {
            let mut n: Vec<&str> = self.pairs.iter().map(|p| p.0).collect();
            n.dedup();
            n.sort_unstable();
            n.dedup();
            n
        };
        for name in names {
            let scale = self
                .pairs
                .iter()
                .filter(|p| p.0 == name)
                .map(|p| norm(&p.1))
                .fold(0.0, f64::max);
            for (_, exact, approx) in self.pairs.iter().filter(|p| p.0 == name) {
                let denom = norm(exact).max(0.01 * scale).max(1e-300);
                let e = diff_norm(exact, approx) / denom;
                worst = worst.max(e);
                assert!(
                    e < tol,
                    "{case}: {name} relative error {e:e} (|exact| {:e}, scale {scale:e})",
                    norm(exact)
                );
            }
        }
        worst
    }
}

/// Checks every derivative of `reference` at `times` against central differences of the level
/// below, plus the flatness identities. Returns the number of instants checked.
fn check_reference<T: PositionTrajectory>(
    case: &str,
    reference: &FlatReference<T>,
    times: &[f64],
    h: f64,
) -> usize {
    let p = params();
    let theta = *p.inertia();
    let mut collected = Collected::default();
    let mut checked = 0;
    let g = *reference.gravity_world();
    for &t in times {
        let Ok(s) = reference.sample_with_margins(t) else {
            continue;
        };
        if s.free_fall_margin < 1.0 || s.heading_margin.is_some_and(|m| m < 0.3) {
            continue;
        }
        if (1..=4).any(|k| {
            reference.sample(t + k as f64 * h).is_err()
                || reference.sample(t - k as f64 * h).is_err()
        }) {
            continue;
        }
        checked += 1;
        let sample = |t: f64| reference.sample(t).expect("checked above");
        let r = s.reference;
        for k in 0..6 {
            let approx = fd(&|t| flat_v(&sample(t).position_derivatives[k]), t, h);
            collected.push(
                ["r1", "r2", "r3", "r4", "r5", "r6"][k],
                flat_v(&r.position_derivatives[k + 1]),
                approx,
            );
        }
        let rot = *r.world_from_reference.matrix();
        let approx = fd(&|t| flat_m(sample(t).world_from_reference.matrix()), t, h);
        collected.push("R'", flat_m(&(rot * hat(&r.omega_derivatives[0]))), approx);
        for k in 0..3 {
            let approx = fd(&|t| flat_v(&sample(t).omega_derivatives[k]), t, h);
            collected.push(
                ["w1", "w2", "w3"][k],
                flat_v(&r.omega_derivatives[k + 1]),
                approx,
            );
        }
        for k in 0..2 {
            let approx = fd(&|t| vec![sample(t).specific_thrust[k]], t, h);
            collected.push(["f1", "f2"][k], vec![r.specific_thrust[k + 1]], approx);
        }
        // Euler's equation in the world frame: d/dt (R Θ ω̄) = R τ.
        let torque = r.nominal_wrench(&p).torque_body;
        let approx = fd(
            &|t| {
                let q = sample(t);
                flat_v(&(q.world_from_reference.matrix() * theta * q.omega_derivatives[0]))
            },
            t,
            h,
        );
        collected.push("tau", flat_v(&(rot * torque)), approx);
        // The flatness identities (exact; docs/derivation.md, "The inversion both laws share").
        let e3 = Vector3::z();
        let (w, wd) = (r.omega_derivatives[0], r.omega_derivatives[1]);
        let [f0, f1, f2] = r.specific_thrust;
        let id2 = rot * e3 * f0 + g;
        let id3 = rot * (w.cross(&e3) * f0 + e3 * f1);
        let id4 = rot
            * (w.cross(&w.cross(&e3)) * f0
                + wd.cross(&e3) * f0
                + w.cross(&e3) * (2.0 * f1)
                + e3 * f2);
        collected.push("id r2", flat_v(&r.position_derivatives[2]), flat_v(&id2));
        collected.push("id r3", flat_v(&r.position_derivatives[3]), flat_v(&id3));
        collected.push("id r4", flat_v(&r.position_derivatives[4]), flat_v(&id4));
        if matches!(reference.heading(), Heading::MinimalRotation { .. }) {
            for k in 0..4 {
                assert!(
                    r.omega_derivatives[k].z.abs() <= 1e-9 * (1.0 + r.omega_derivatives[k].norm()),
                    "{case}: minimal rotation has ω̄ᶻ⁽{k}⁾ = {}",
                    r.omega_derivatives[k].z
                );
            }
        }
        let rr = rot.transpose() * rot;
        assert!(
            (rr - Matrix3::identity()).amax() < 1e-13,
            "{case}: R_R not orthonormal"
        );
        assert!((rot.determinant() - 1.0).abs() < 1e-13);
    }
    collected.assert_below(case, 1e-6);
    checked
}

/// `count` random times in [a, b] at least `gap` away from each of `breaks`.
fn random_times<R: Rng>(
    rng: &mut R,
    a: f64,
    b: f64,
    count: usize,
    breaks: &[f64],
    gap: f64,
) -> Vec<f64> {
    let mut out = Vec::new();
    while out.len() < count {
        let t = uniform(rng, a, b);
        if breaks.iter().all(|k| (t - k).abs() > gap) {
            out.push(t);
        }
    }
    out
}

/// Runs `check_reference` for the three strategies on `trajectory` and asserts that enough
/// instants were checked for each strategy that is defined on it.
fn check_all_strategies<R: Rng>(
    rng: &mut R,
    case: &str,
    trajectory: DynTrajectory,
    breaks: &[f64],
    velocity_defined: bool,
) {
    check_strategies_in(
        rng,
        case,
        trajectory,
        breaks,
        velocity_defined,
        (0.05, 0.95),
    );
}

/// As [`check_all_strategies`] with the test instants drawn from the fractions `window` of the
/// trajectory's span.
fn check_strategies_in<R: Rng>(
    rng: &mut R,
    case: &str,
    trajectory: DynTrajectory,
    breaks: &[f64],
    velocity_defined: bool,
    window: (f64, f64),
) {
    let (a, b) = trajectory.time_span();
    let h = 2e-3;
    let times = random_times(
        rng,
        a + window.0 * (b - a),
        a + window.1 * (b - a),
        10,
        breaks,
        6.0 * h,
    );
    // The fixed direction: the best of 20 random ones (largest smallest angle to ē_z along the
    // test instants), so that the check is not dominated by a nearby singular set.
    let axes: Vec<Vector3<f64>> = times
        .iter()
        .map(|t| (trajectory.position_jet(*t)[2] - standard_gravity()).normalize())
        .collect();
    let fixed = (0..20)
        .map(|_| random_unit(rng))
        .max_by(|a, b| {
            let margin =
                |h: &Vector3<f64>| axes.iter().map(|u| u.cross(h).norm()).fold(1.0, f64::min);
            margin(a).total_cmp(&margin(b))
        })
        .expect("candidates");
    let shared: std::sync::Arc<DynTrajectory> = std::sync::Arc::new(trajectory);
    let mut strategies = vec![
        (
            "fixed",
            Heading::Fixed {
                direction_world: fixed,
            },
        ),
        (
            "minimal-rotation",
            Heading::MinimalRotation {
                initial_direction_world: random_unit(rng),
                span: None,
            },
        ),
    ];
    if velocity_defined {
        strategies.push(("velocity", Heading::Velocity));
    }
    for (name, heading) in strategies {
        let reference = FlatReference::new(shared.clone(), heading, standard_gravity())
            .unwrap_or_else(|e| panic!("{case}/{name}: {e}"));
        let checked = check_reference(&format!("{case}/{name}"), &reference, &times, h);
        assert!(
            checked >= 7,
            "{case}/{name}: only {checked} of {} instants checked",
            times.len()
        );
    }
}

#[test]
fn circles_loops_and_rolls_match_finite_differences() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    check_all_strategies(
        &mut rng,
        "vertical loop",
        Box::new(Circle::default_vertical_loop()),
        &[],
        true,
    );
    check_all_strategies(
        &mut rng,
        "barrel roll",
        Box::new(BarrelRoll::default()),
        &[],
        true,
    );
    for i in 0..4 {
        let radius = uniform(&mut rng, 0.5, 3.0);
        let accel = if i % 2 == 0 {
            uniform(&mut rng, 0.5, 4.0)
        } else {
            uniform(&mut rng, 15.0, 30.0)
        };
        let c = Circle::new(
            random_vector(&mut rng, 3.0),
            random_unit(&mut rng),
            radius,
            (accel * radius).sqrt(),
        )
        .expect("valid circle")
        .with_phase(uniform(&mut rng, -3.0, 3.0));
        // Tilted circles can have ṙ ∥ ē_z somewhere: the check skips such instants.
        check_all_strategies(&mut rng, "circle", Box::new(c), &[], true);
        let l = Circle::vertical_loop(
            random_vector(&mut rng, 3.0),
            uniform(&mut rng, 1.0, 3.0),
            uniform(&mut rng, 1.5, 3.0) * 9.81,
        )
        .expect("valid loop");
        check_all_strategies(&mut rng, "random loop", Box::new(l), &[], true);
        let radius = uniform(&mut rng, 1.0, 2.0);
        let dir = Vector3::new(
            uniform(&mut rng, -1.0, 1.0),
            uniform(&mut rng, -1.0, 1.0),
            uniform(&mut rng, -0.3, 0.3),
        );
        let roll = BarrelRoll::new(
            random_vector(&mut rng, 2.0),
            dir,
            radius,
            uniform(&mut rng, 1.0, 5.0),
            (uniform(&mut rng, 1.5, 3.0) * 9.81 / radius).sqrt(),
        )
        .expect("valid roll");
        check_all_strategies(&mut rng, "random barrel roll", Box::new(roll), &[], true);
    }
}

#[test]
fn lines_eights_and_cycloids_match_finite_differences() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
    check_all_strategies(
        &mut rng,
        "paper cycloid",
        Box::new(PaperCycloid::default()),
        &[0.0, 10.0],
        true,
    );
    check_all_strategies(
        &mut rng,
        "figure eight",
        Box::new(FigureEight::default()),
        &[],
        true,
    );
    for _ in 0..3 {
        let t0 = uniform(&mut rng, 0.0, 1.0);
        let duration = uniform(&mut rng, 2.0, 6.0);
        let start = random_vector(&mut rng, 2.0);
        let line = Line::new(
            start,
            start + random_unit(&mut rng) * uniform(&mut rng, 1.0, 5.0),
            t0,
            duration,
        )
        .expect("valid line");
        // Inside the line's middle half the speed stays large enough for the velocity heading.
        check_strategies_in(
            &mut rng,
            "line",
            Box::new(line),
            &[t0, t0 + duration],
            true,
            (0.25, 0.75),
        );
        let eight = FigureEight::new(
            random_vector(&mut rng, 2.0),
            uniform(&mut rng, 1.0, 3.0),
            uniform(&mut rng, 4.0, 10.0),
        )
        .expect("valid figure eight");
        check_all_strategies(&mut rng, "figure eight", Box::new(eight), &[], true);
        let rolling = uniform(&mut rng, 0.5, 1.5);
        let (c0, cd) = (uniform(&mut rng, 0.0, 2.0), uniform(&mut rng, 3.0, 10.0));
        let cycloid = PaperCycloid::new(
            rolling,
            uniform(&mut rng, 0.1, 0.8) * rolling,
            uniform(&mut rng, 3.0, 8.0),
            uniform(&mut rng, -2.0, 2.0),
            c0,
            cd,
        )
        .expect("valid cycloid")
        .with_origin(random_vector(&mut rng, 1.0));
        check_all_strategies(&mut rng, "cycloid", Box::new(cycloid), &[c0, c0 + cd], true);
    }
    // Hover: the velocity heading is undefined everywhere (tested below); the others work.
    let hover = Hover::new(random_vector(&mut rng, 2.0));
    check_all_strategies(&mut rng, "hover", Box::new(hover), &[], false);
}

#[test]
fn polynomials_min_snap_and_time_scaling_match_finite_differences() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    for _ in 0..2 {
        // A random degree-9 polynomial (multi-segment polynomials: the min-snap case below).
        let mut coefficients: Vec<Vector3<f64>> =
            (0..10).map(|_| random_vector(&mut rng, 0.5)).collect();
        coefficients[1] += Vector3::new(6.0, 3.0, 0.0); // a drift of ≈ 1.3 m/s

        let pp = PiecewisePolynomial::new(vec![0.0, 5.0], 9, coefficients, Extrapolation::Extend)
            .expect("valid polynomial");
        check_all_strategies(&mut rng, "polynomial", Box::new(pp), &[], true);
        let waypoints: Vec<Waypoint> = (0..8)
            .map(|_| Waypoint::new(random_vector(&mut rng, 2.0)))
            .collect();
        let ms = MinSnap::new(
            waypoints,
            TimeAllocation::Limits {
                max_speed: 2.0,
                max_acceleration: 2.0,
            },
        )
        .plan()
        .expect("plans");
        let knots = ms.knots().to_vec();
        check_all_strategies(&mut rng, "min snap", Box::new(ms), &knots, true);
        let cycloid = PaperCycloid::default();
        let map = TimeMap::SmoothRate {
            t_start: 2.0,
            t_end: 6.0,
            s_start: 2.0,
            rate_start: 1.0,
            rate_end: uniform(&mut rng, 0.3, 0.8),
        };
        let scaled = TimeScaled::new(cycloid, map).expect("valid map");
        // The climb ends at s = 10: find its time for the break list.
        let span = scaled.time_span();
        let climb_end = (0..200_000)
            .map(|i| span.0 + i as f64 * 1e-4)
            .find(|t| scaled.time_jet(*t)[0] >= 10.0)
            .expect("the climb ends inside the span");
        check_all_strategies(
            &mut rng,
            "time scaled",
            Box::new(scaled),
            &[0.0, 2.0, 6.0, climb_end],
            true,
        );
        let slowed =
            TimeScaled::slowed(Circle::default_vertical_loop(), uniform(&mut rng, 1.0, 2.0))
                .expect("valid");
        check_all_strategies(&mut rng, "slowed loop", Box::new(slowed), &[], true);
    }
}

#[test]
fn position_jets_of_time_scaling_follow_the_chain_rule() {
    let c = Circle::horizontal(Vector3::zeros(), 1.5, 3.0).expect("valid");
    let f = 2.5;
    let slow = TimeScaled::slowed(c, f).expect("valid");
    for t in [0.0, 0.7, 3.1] {
        let a = c.position_jet(t / f);
        let b = slow.position_jet(t);
        for k in 0..7 {
            assert!((b[k] - a[k] / f.powi(k as i32)).norm() < 1e-12 * (1.0 + a[k].norm()));
        }
    }
    assert!((slow.time_span().1 - f * c.period()).abs() < 1e-9);
    // The smooth map is continuous with its affine pieces at both ends of the blend.
    let map = TimeMap::SmoothRate {
        t_start: 1.0,
        t_end: 3.0,
        s_start: 1.0,
        rate_start: 1.0,
        rate_end: 0.5,
    };
    let scaled = TimeScaled::new(c, map).expect("valid");
    for t in [1.0, 3.0] {
        let (l, r) = (scaled.time_jet(t - 1e-12), scaled.time_jet(t + 1e-12));
        for k in 0..7 {
            assert!((l[k] - r[k]).abs() < 1e-9, "order {k} at {t}");
        }
    }
    assert!((scaled.time_jet(3.0)[0] - (1.0 + 2.0 * 0.75)).abs() < 1e-14);
    assert!(matches!(
        TimeScaled::new(
            c,
            TimeMap::Affine {
                t0: 0.0,
                s0: 0.0,
                rate: 0.0
            }
        ),
        Err(PlanError::NonPositive { .. })
    ));
}

#[test]
fn gauss_legendre_rule_is_exact_to_degree_15() {
    use crate::heading::{GL_NODES, GL_WEIGHTS};
    for degree in 0..16 {
        let q: f64 = GL_NODES
            .iter()
            .zip(GL_WEIGHTS.iter())
            .map(|(x, w)| w * x.powi(degree))
            .sum();
        let exact = if degree % 2 == 0 {
            2.0 / (degree + 1) as f64
        } else {
            0.0
        };
        assert!((q - exact).abs() < 1e-15, "degree {degree}: {q} vs {exact}");
    }
}

#[test]
fn smoothstep_is_c6_at_both_ends_and_matches_its_monomial_form() {
    let s = crate::bernstein::smoothstep();
    for tau in [0.0, 1.0] {
        let j = s.jet(tau);
        assert_eq!(j[0], tau);
        for (k, v) in j.iter().enumerate().skip(1) {
            assert!(v.abs() < 1e-9, "order {k} at {tau}: {v}");
        }
    }
    // S(τ) = τ⁷ Σ_{k=0}^{6} C(6+k, k) (1 − τ)ᵏ (the regularized incomplete beta function).
    let binom = |n: u64, k: u64| (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64);
    for tau in [0.1, 0.37, 0.5, 0.81] {
        let closed: f64 = (0..7)
            .map(|k| binom(6 + k, k) * (1.0f64 - tau).powi(k as i32))
            .sum::<f64>()
            * tau.powi(7);
        let j = s.jet(tau);
        assert!((j[0] - closed).abs() < 1e-14);
        assert!((j[0] + s.jet(1.0 - tau)[0] - 1.0).abs() < 1e-15);
        let d = fd(&|x| vec![s.jet(x)[0]], tau, 1e-3);
        assert!((d[0] - j[1]).abs() < 1e-9);
    }
    let i = s.integral();
    assert!((i.jet(1.0)[0] - 0.5).abs() < 1e-15);
    assert!((i.jet(0.3)[1] - s.jet(0.3)[0]).abs() < 1e-14);
}

#[test]
fn vertical_loop_is_upside_down_at_the_top_with_smooth_rates() {
    let l = Circle::default_vertical_loop();
    let period = l.period();
    let headings = [
        Heading::Velocity,
        Heading::MinimalRotation {
            initial_direction_world: Vector3::x(),
            span: Some((0.0, 2.0 * period)),
        },
        Heading::Fixed {
            direction_world: Vector3::y(),
        },
    ];
    for heading in headings {
        let r = FlatReference::new(l, heading, standard_gravity()).expect("valid");
        let top = r.sample(0.5 * period).expect("defined at the top");
        assert!(
            top.thrust_axis_world().dot(&Vector3::z()) < -0.999,
            "{heading:?}"
        );
        assert!((top.specific_thrust[0] - 9.81).abs() < 1e-9);
        // Smooth: consecutive samples differ by at most max|ω̄̇|·δ.
        let dt = 1e-3;
        let mut prev = r.sample(0.0).expect("defined");
        let mut max_rate_jump: f64 = 0.0;
        let mut max_accel: f64 = 0.0;
        for i in 1..=((2.0 * period / dt) as usize) {
            let s = r.sample(i as f64 * dt).expect("defined along the loop");
            assert!(s.is_finite());
            max_rate_jump =
                max_rate_jump.max((s.omega_derivatives[0] - prev.omega_derivatives[0]).norm());
            max_accel = max_accel.max(s.omega_derivatives[1].norm());
            // The attitude moves continuously: ‖ΔR‖ ≤ ‖ω̄‖·δ.
            let dr = (s.world_from_reference.matrix() - prev.world_from_reference.matrix()).norm();
            assert!(
                dr <= 2.0
                    * s.omega_derivatives[0]
                        .norm()
                        .max(prev.omega_derivatives[0].norm())
                    * dt
                    + 1e-9
            );
            prev = s;
        }
        assert!(
            max_rate_jump <= 1.01 * max_accel * dt + 1e-12,
            "{heading:?}"
        );
        let report = scan(&r, 0.0, period, 1e-3, &params(), None).expect("scans");
        assert!(
            report.first_failure.is_none(),
            "{heading:?}: {:?}",
            report.first_failure
        );
        assert!(
            report.min_specific_thrust.value > 9.8,
            "{:?}",
            report.min_specific_thrust
        );
        assert!((report.min_specific_thrust.t - 0.5 * period).abs() < 1e-3);
        assert!((report.max_specific_thrust.value - 3.0 * 9.81).abs() < 1e-6);
    }
    // The velocity heading on the loop pitches about ±e_y only, at the loop's rate.
    let r = FlatReference::new(l, Heading::Velocity, standard_gravity()).expect("valid");
    let s = r.sample(0.3).expect("defined");
    let w = s.omega_derivatives[0];
    assert!(w.x.abs() < 1e-12 && w.z.abs() < 1e-12);
}

#[test]
fn barrel_roll_is_upside_down_at_the_top_for_velocity_and_minimal_rotation() {
    let roll = BarrelRoll::default();
    let period = roll.period();
    for heading in [
        Heading::Velocity,
        Heading::MinimalRotation {
            initial_direction_world: Vector3::x(),
            span: None,
        },
    ] {
        let r = FlatReference::new(roll, heading, standard_gravity()).expect("valid");
        let top = r.sample(0.5 * period).expect("defined");
        assert!(top.thrust_axis_world().z < -0.999);
        let report = scan(&r, 0.0, period, 2e-3, &params(), None).expect("scans");
        assert!(report.first_failure.is_none(), "{heading:?}");
        assert!((report.min_specific_thrust.value - 9.81).abs() < 1e-6);
        assert!(report.max_body_rate.expect("samples succeeded").value < 10.0);
    }
}

#[test]
fn minimal_rotation_starts_at_the_given_heading_and_stays_inside_its_span() {
    let l = Circle::default_vertical_loop();
    let h = Vector3::new(1.0, 0.3, 0.0);
    let mr = FlatReference::new(
        l,
        Heading::MinimalRotation {
            initial_direction_world: h,
            span: Some((0.0, 3.0)),
        },
        standard_gravity(),
    )
    .expect("valid");
    let fixed = FlatReference::new(l, Heading::Fixed { direction_world: h }, standard_gravity())
        .expect("valid");
    let (a, b) = (
        mr.sample(0.0).expect("defined"),
        fixed.sample(0.0).expect("defined"),
    );
    assert!((a.world_from_reference.matrix() - b.world_from_reference.matrix()).amax() < 1e-13);
    assert_eq!(mr.time_span(), (-1.0, 4.0));
    assert!(mr.sample(3.9).is_ok() && mr.sample(-0.9).is_ok());
    assert!(matches!(
        mr.sample(4.5),
        Err(ReferenceError::HeadingUndefined {
            strategy: "minimal-rotation",
            ..
        })
    ));
    // Initial direction along the thrust axis: typed error at construction.
    let bad = FlatReference::new(
        Hover::new(Vector3::zeros()),
        Heading::MinimalRotation {
            initial_direction_world: Vector3::z(),
            span: None,
        },
        standard_gravity(),
    );
    assert!(matches!(
        bad,
        Err(PlanError::Reference(ReferenceError::HeadingUndefined { t, .. })) if t == 0.0
    ));
}

/// z̈ = −g + k(t − t*)², x = y = 0: r̈ − g = (0, 0, k(t − t*)²) vanishes only at t*.
fn touches_free_fall(t_star: f64, k: f64) -> PiecewisePolynomial {
    let g = 9.81;
    // z = −g t²/2 + k (t − t*)⁴/12 in powers of t.
    let c = [
        k * t_star.powi(4) / 12.0,
        -k * 4.0 * t_star.powi(3) / 12.0,
        -g / 2.0 + k * 6.0 * t_star * t_star / 12.0,
        -k * 4.0 * t_star / 12.0,
        k / 12.0,
    ];
    PiecewisePolynomial::from_local_power_basis(
        vec![0.0, 4.0],
        4,
        c.iter().map(|z| Vector3::new(0.0, 0.0, *z)).collect(),
        Extrapolation::Extend,
    )
    .expect("valid")
}

#[test]
fn free_fall_is_reported_with_its_instant() {
    let t_star = 2.345_678;
    let traj = touches_free_fall(t_star, 3.0);
    let r = FlatReference::new(
        traj.clone(),
        Heading::Fixed {
            direction_world: Vector3::x(),
        },
        standard_gravity(),
    )
    .expect("valid");
    match r.sample(t_star) {
        Err(ReferenceError::FreeFall { t, margin }) => {
            assert_eq!(t, t_star);
            assert!(margin < 1e-6);
        }
        other => panic!("expected free fall, got {other:?}"),
    }
    assert!(r.sample(t_star + 0.1).is_ok());
    // The grid (dt = 0.05) misses t*; the refined minimum finds it.
    let report = scan(&r, 0.0, 4.0, 0.05, &params(), None).expect("scans");
    assert!(
        (report.min_specific_thrust.t - t_star).abs() < 1e-5,
        "{:?}",
        report.min_specific_thrust
    );
    assert!(report.min_specific_thrust.value < 1e-6);
    match report.first_failure {
        Some(ReferenceError::FreeFall { t, .. }) => assert!((t - t_star).abs() < 1e-5),
        other => panic!("expected free fall, got {other:?}"),
    }
    assert!(!report.is_feasible());
    // Here ē_z = e_z on both sides of t*, so the minimal-rotation heading integrates through
    // it; the flatness map still reports the instant itself.
    let mr = FlatReference::new(
        traj,
        Heading::MinimalRotation {
            initial_direction_world: Vector3::x(),
            span: None,
        },
        standard_gravity(),
    )
    .expect("removable singularity");
    assert!(matches!(
        mr.sample(t_star),
        Err(ReferenceError::FreeFall { .. })
    ));
    // Crossing free fall (ē_z flips from −e_z to e_z) cannot be integrated: a typed error at
    // construction, at the instant.
    let g = 9.81;
    let k = 2.0;
    // z = −g t²/2 + k (t − t*)³/6.
    let c = [
        -k * t_star.powi(3) / 6.0,
        k * 3.0 * t_star * t_star / 6.0,
        -g / 2.0 - k * 3.0 * t_star / 6.0,
        k / 6.0,
    ];
    let crossing = PiecewisePolynomial::from_local_power_basis(
        vec![0.0, 4.0],
        3,
        c.iter().map(|z| Vector3::new(0.0, 0.0, *z)).collect(),
        Extrapolation::Extend,
    )
    .expect("valid");
    let mr = FlatReference::new(
        crossing,
        Heading::MinimalRotation {
            initial_direction_world: Vector3::x(),
            span: None,
        },
        standard_gravity(),
    );
    match mr {
        Err(PlanError::Reference(ReferenceError::FreeFall { t, margin })) => {
            assert!((t - t_star).abs() < 1e-6, "t = {t}");
            assert!(margin < 1e-5);
        }
        other => panic!("expected free fall, got {other:?}"),
    }
}

#[test]
fn undefined_headings_are_reported_with_their_instant() {
    // The common cycloid (tracing radius = rolling radius) stops at its cusps t = 5k s (the
    // climb ends at 4 s, so the velocity vanishes there in all three coordinates).
    let cusps = PaperCycloid::new(1.0, 1.0, 5.0, 1.0, 0.0, 4.0).expect("valid");
    let r = FlatReference::new(cusps, Heading::Velocity, standard_gravity()).expect("valid");
    assert!(matches!(
        r.sample(5.0),
        Err(ReferenceError::HeadingUndefined { t, strategy: "velocity", margin }) if t == 5.0 && margin < 1e-6
    ));
    let report = scan(&r, 0.3, 9.7, 0.07, &params(), None).expect("scans");
    match report.first_failure {
        Some(ReferenceError::HeadingUndefined { t, strategy, .. }) => {
            assert_eq!(strategy, "velocity");
            assert!((t - 5.0).abs() < 1e-6, "t = {t}");
        }
        other => panic!("expected an undefined heading, got {other:?}"),
    }
    let m = report
        .min_heading_margin
        .expect("velocity heading has a margin");
    assert!((m.t - 5.0).abs() < 1e-6 && m.value < 1e-6);
    // The paper's curtate cycloid keeps the velocity heading defined throughout.
    let paper = FlatReference::new(
        PaperCycloid::default(),
        Heading::Velocity,
        standard_gravity(),
    )
    .expect("valid");
    let report = scan(&paper, 0.0, 15.0, 0.01, &params(), None).expect("scans");
    assert!(report.is_feasible());
    assert!(report.min_heading_margin.expect("margin").value > 0.6);
    // Hover: no velocity; a fixed heading along the thrust axis; a vertical climb.
    let hover = Hover::new(Vector3::zeros());
    let v = FlatReference::new(hover, Heading::Velocity, standard_gravity()).expect("valid");
    assert!(
        matches!(v.sample(1.0), Err(ReferenceError::HeadingUndefined { margin, .. }) if margin == 0.0)
    );
    let up = FlatReference::new(
        hover,
        Heading::Fixed {
            direction_world: Vector3::z(),
        },
        standard_gravity(),
    )
    .expect("valid");
    assert!(matches!(
        up.sample(1.0),
        Err(ReferenceError::HeadingUndefined {
            strategy: "fixed",
            ..
        })
    ));
    let climb = Line::new(Vector3::zeros(), Vector3::new(0.0, 0.0, 3.0), 0.0, 3.0).expect("valid");
    let v = FlatReference::new(climb, Heading::Velocity, standard_gravity()).expect("valid");
    assert!(matches!(
        v.sample(1.5),
        Err(ReferenceError::HeadingUndefined { .. })
    ));
    // The minimal-rotation heading flies all three.
    for traj in [
        Box::new(hover) as DynTrajectory,
        Box::new(climb),
        Box::new(cusps),
    ] {
        let mr = FlatReference::new(
            traj,
            Heading::MinimalRotation {
                initial_direction_world: Vector3::x(),
                span: Some((0.0, 6.0)),
            },
            standard_gravity(),
        )
        .expect("valid");
        let report = scan(&mr, 0.0, 6.0, 0.01, &params(), None).expect("scans");
        assert!(report.is_feasible() && report.min_heading_margin.is_none());
    }
}

#[test]
fn rotor_forces_reproduce_the_nominal_wrench_and_report_violations() {
    let (a, b) = (0.17, 0.016);
    let alloc = Matrix4::new(
        1.0, 1.0, 1.0, 1.0, a, -a, 0.0, 0.0, 0.0, 0.0, a, -a, b, b, -b, -b,
    );
    let limits = RotorEnvelope::new(alloc, 0.0, 5.0).expect("valid");
    let p = params();
    let hover = FlatReference::new(
        Hover::new(Vector3::zeros()),
        Heading::Fixed {
            direction_world: Vector3::x(),
        },
        standard_gravity(),
    )
    .expect("valid");
    let report = scan(&hover, 0.0, 1.0, 0.1, &p, Some(&limits)).expect("scans");
    let rotors = report.rotors.expect("limits given");
    assert!((rotors.min.force - 0.8 * 9.81 / 4.0).abs() < 1e-12);
    assert!((rotors.max.force - 0.8 * 9.81 / 4.0).abs() < 1e-12);
    assert!(rotors.first_violation.is_none() && report.is_feasible());
    assert_eq!(report.samples, 11);
    let l = FlatReference::new(
        Circle::default_vertical_loop(),
        Heading::Velocity,
        standard_gravity(),
    )
    .expect("valid");
    let s = l.sample(0.4).expect("defined");
    let w = s.nominal_wrench(&p);
    let f = limits.forces(&w);
    let back = alloc * f;
    assert!(
        (back
            - nalgebra::Vector4::new(w.thrust, w.torque_body.x, w.torque_body.y, w.torque_body.z))
        .norm()
            < 1e-12
    );
    // 3g at the bottom needs 23.5 N: above 4 × 5 N.
    let report = scan(&l, 0.0, 1.0, 0.01, &p, Some(&limits)).expect("scans");
    let v = report
        .rotors
        .expect("limits given")
        .first_violation
        .expect("violated");
    assert_eq!(v.t, 0.0);
    assert!(v.force > 5.0);
    assert!(!report.is_feasible());
    assert!(matches!(
        RotorEnvelope::new(Matrix4::zeros(), 0.0, 1.0),
        Err(PlanError::SingularAllocation)
    ));
    assert!(matches!(
        RotorEnvelope::new(alloc, 2.0, 1.0),
        Err(PlanError::InvalidInterval { .. })
    ));
    let _ = Wrench::thrust_only(1.0);
}

#[test]
fn sampling_allocates_nothing() {
    let l = Circle::default_vertical_loop();
    let waypoints: Vec<Waypoint> = (0..50)
        .map(|i| Waypoint::new(Vector3::new(i as f64, (i % 3) as f64, 1.0 + (i % 2) as f64)))
        .collect();
    let ms = MinSnap::new(waypoints, TimeAllocation::Durations(vec![1.0; 49]))
        .plan()
        .expect("plans");
    let refs: Vec<FlatReference<DynTrajectory>> = vec![
        FlatReference::new(
            Box::new(l) as DynTrajectory,
            Heading::Velocity,
            standard_gravity(),
        )
        .expect("valid"),
        FlatReference::new(
            Box::new(ms) as DynTrajectory,
            Heading::MinimalRotation {
                initial_direction_world: Vector3::x(),
                span: None,
            },
            standard_gravity(),
        )
        .expect("valid"),
        FlatReference::new(
            Box::new(TimeScaled::slowed(PaperCycloid::default(), 1.5).expect("valid"))
                as DynTrajectory,
            Heading::Fixed {
                direction_world: Vector3::x(),
            },
            standard_gravity(),
        )
        .expect("valid"),
    ];
    for r in &refs {
        let _ = r.sample(0.1);
        let before = counting_allocator::allocations();
        let mut acc = 0.0;
        for i in 0..500 {
            let s = r.sample(0.01 * i as f64).expect("defined");
            acc += s.omega_derivatives[3].norm();
        }
        let after = counting_allocator::allocations();
        assert_eq!(after, before, "sampling allocated");
        assert!(acc.is_finite());
    }
    // The counter does count.
    let before = counting_allocator::allocations();
    let v: Vec<u8> = std::iter::repeat_n(1u8, 16).collect();
    assert!(counting_allocator::allocations() > before && v.len() == 16);
}

#[test]
fn piecewise_polynomials_search_knots_and_extrapolate_as_told() {
    let knots = vec![0.0, 1.0, 3.0];
    // Segment 0: τ; segment 1: 1 + 2τ (continuous position, different slopes).
    let c = vec![
        Vector3::zeros(),
        Vector3::x(),
        Vector3::x(),
        Vector3::x() * 2.0,
    ];
    for (mode, before, after) in [
        (Extrapolation::Hold, 0.0, 3.0),
        (Extrapolation::Extend, -1.0, 4.0),
        (Extrapolation::Periodic, 2.0, 1.0),
    ] {
        let p = PiecewisePolynomial::new(knots.clone(), 1, c.clone(), mode).expect("valid");
        assert!(
            (p.position_jet(-1.0)[0].x - before).abs() < 1e-14,
            "{mode:?}"
        );
        assert!((p.position_jet(4.0)[0].x - after).abs() < 1e-14, "{mode:?}");
        // At a knot the later segment is used: slope 1 m/s (2 per 2 s).
        assert!((p.position_jet(1.0)[1].x - 1.0).abs() < 1e-14);
        assert!((p.position_jet(0.999)[1].x - 1.0).abs() < 1e-14);
        assert!((p.position_jet(3.0)[0].x - 3.0).abs() < 1e-14);
    }
    assert!(matches!(
        PiecewisePolynomial::new(vec![0.0, 1.0, 1.0], 1, c.clone(), Extrapolation::Hold),
        Err(PlanError::NonIncreasingKnots { index: 2 })
    ));
    assert!(matches!(
        PiecewisePolynomial::new(knots, 2, c, Extrapolation::Hold),
        Err(PlanError::CountMismatch {
            expected: 6,
            got: 4,
            ..
        })
    ));
}

#[test]
fn primitives_have_their_documented_values() {
    let p = PaperCycloid::default();
    let mut speeds = (f64::INFINITY, 0.0f64);
    for i in 0..1500 {
        let v = p.position_jet(i as f64 * 0.01)[1].norm();
        speeds = (speeds.0.min(v), speeds.1.max(v));
    }
    let w = core::f64::consts::TAU / 5.0;
    assert!(
        (speeds.0 - 0.5 * w).abs() < 1e-3 && (speeds.1 - 1.5 * w).abs() < 1e-3,
        "{speeds:?}"
    );
    assert_eq!(p.time_span(), (0.0, 15.0));
    assert!((p.position_jet(5.0)[0].z - 0.5).abs() < 1e-15);
    let l = Circle::default_vertical_loop();
    assert!((l.speed() - (2.0f64 * 9.81 * 1.5).sqrt()).abs() < 1e-12);
    assert!((l.normal_world() + Vector3::y()).norm() < 1e-15);
    let roll = BarrelRoll::default();
    let jet = roll.position_jet(0.3);
    assert!((jet[1].x - 3.0).abs() < 1e-12);
    assert!(((jet[0] - Vector3::new(0.9, 0.0, 2.0)).norm() - 1.5).abs() < 1e-12);
    let line = Line::new(Vector3::zeros(), Vector3::x(), 0.0, 2.0).expect("valid");
    assert!((line.position_jet(1.0)[0].x - 0.5).abs() < 1e-15);
    assert_eq!(line.time_span(), (0.0, 2.0));
}

#[test]
fn invalid_parameters_are_typed_errors() {
    let z = Vector3::zeros();
    assert!(matches!(
        Circle::new(z, z, 1.0, 1.0),
        Err(PlanError::Degenerate { .. })
    ));
    assert!(matches!(
        Circle::new(z, Vector3::z(), -1.0, 1.0),
        Err(PlanError::NonPositive { .. })
    ));
    assert!(matches!(
        Circle::new(z, Vector3::z(), f64::NAN, 1.0),
        Err(PlanError::NonFinite { .. })
    ));
    assert!(matches!(
        Circle::from_axes(z, Vector3::x(), Vector3::x(), 1.0, 1.0),
        Err(PlanError::Degenerate { .. })
    ));
    assert!(matches!(
        BarrelRoll::new(z, Vector3::z(), 1.0, 1.0, 1.0),
        Err(PlanError::Degenerate { .. })
    ));
    assert!(matches!(
        Line::new(z, z, 0.0, 0.0),
        Err(PlanError::NonPositive { .. })
    ));
    assert!(matches!(
        FigureEight::new(z, 1.0, 0.0),
        Err(PlanError::NonPositive { .. })
    ));
    assert!(matches!(
        PaperCycloid::new(1.0, -0.1, 5.0, 1.0, 0.0, 1.0),
        Err(PlanError::NonPositive { .. })
    ));
    let h = Hover::new(z);
    assert!(matches!(
        FlatReference::new(h, Heading::Fixed { direction_world: z }, standard_gravity()),
        Err(PlanError::Degenerate { .. })
    ));
    assert!(matches!(
        FlatReference::new(h, Heading::Velocity, Vector3::new(f64::NAN, 0.0, 0.0)),
        Err(PlanError::NonFinite { .. })
    ));
    let r = FlatReference::new(
        h,
        Heading::Fixed {
            direction_world: Vector3::x(),
        },
        standard_gravity(),
    )
    .expect("valid");
    assert!(matches!(
        r.sample(f64::NAN),
        Err(ReferenceError::NonFinite { .. })
    ));
    assert!(matches!(
        r.sample(f64::INFINITY),
        Err(ReferenceError::NonFinite { .. })
    ));
    assert!(matches!(
        scan(&r, 1.0, 0.0, 0.1, &params(), None),
        Err(PlanError::InvalidInterval { .. })
    ));
    assert!(matches!(
        scan(&r, 0.0, 1.0, 0.0, &params(), None),
        Err(PlanError::NonPositive { .. })
    ));
}

#[test]
fn minimal_rotation_holonomy_on_a_circle_is_the_enclosed_solid_angle() {
    // On a level circle ē_z precesses on a cone of half-angle α = atan(a_c/g); parallel
    // transport around it turns the frame about ē_z by the enclosed solid angle 2π(1 − cos α).
    for (radius, speed) in [(2.0, 3.0), (1.0, 4.0), (3.0, 1.0)] {
        let c = Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), radius, speed).expect("valid");
        let period = c.period();
        let r = FlatReference::new(
            c,
            Heading::MinimalRotation {
                initial_direction_world: Vector3::new(0.3, 1.0, 0.0),
                span: Some((0.0, 2.0 * period)),
            },
            standard_gravity(),
        )
        .expect("valid");
        let alpha = (speed * speed / radius / 9.81f64).atan();
        let expected = core::f64::consts::TAU * (1.0 - alpha.cos());
        for laps in [1.0, 2.0] {
            let (a, b) = (
                r.sample(0.0).expect("defined"),
                r.sample(laps * period).expect("defined"),
            );
            let m = a.world_from_reference.matrix().transpose() * b.world_from_reference.matrix();
            assert!(m[(2, 2)] > 1.0 - 1e-12, "ē_z returns after a lap");
            let phi = m[(1, 0)].atan2(m[(0, 0)]).abs();
            let want = (laps * expected).rem_euclid(core::f64::consts::TAU);
            let want = want.min(core::f64::consts::TAU - want);
            assert!((phi - want).abs() < 1e-12, "holonomy {phi} vs {want}");
        }
    }
}

#[test]
fn closed_form_smoothstep_matches_the_bernstein_form() {
    let s = crate::bernstein::smoothstep();
    let grid: Vec<f64> = (0..=2000).map(|i| f64::from(i) / 2000.0).collect();
    // Scale of each order: its largest magnitude on [0, 1].
    let mut scale = [0.0f64; 7];
    for &tau in &grid {
        for (sc, v) in scale.iter_mut().zip(s.jet(tau)) {
            *sc = sc.max(v.abs());
        }
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(41);
    let random = (0..2000).map(|_| uniform(&mut rng, 0.0, 1.0));
    for tau in grid.iter().copied().chain(random) {
        let fast = crate::bernstein::smoothstep_jet(tau);
        let reference = s.jet(tau);
        for k in 0..7 {
            assert!(
                (fast[k] - reference[k]).abs() <= 1e-14 * scale[k],
                "order {k} at {tau}: {} vs {}",
                fast[k],
                reference[k]
            );
        }
    }
}

/// The flatness map as first written (kept as the oracle of the optimized one): full Leibniz
/// cross products against the padded direction jet, the rotation jet as 3×3 matrices and ω̄ by
/// the matrix recurrence hat(ω⁽ᵏ⁾) = Rᵀ(R⁽ᵏ⁺¹⁾ − Σ C(k,i) R⁽ⁱ⁾ hat(ω⁽ᵏ⁻ⁱ⁾)).
fn oracle_sample<T: PositionTrajectory>(
    trajectory: &T,
    direction: Option<Vector3<f64>>,
    t: f64,
) -> aerobat_core::ReferenceSample {
    let g = standard_gravity();
    let jet = trajectory.position_jet(t);
    let (axis, norm) = crate::flat::thrust_axis::<5>(&jet, &g, 1e-6, t).expect("no free fall");
    let mut c = [Vector3::zeros(); 5];
    match direction {
        Some(h) => c[0] = h.normalize(),
        None => c.copy_from_slice(&jet[1..6]),
    }
    let (frame, _) = crate::heading::frame_from_direction(&axis, &c, 1e-6).expect("regular");
    let w = crate::jet::angular_velocity(&frame);
    aerobat_core::ReferenceSample {
        t,
        position_derivatives: jet,
        world_from_reference: nalgebra::Rotation3::from_matrix_unchecked(frame[0]),
        omega_derivatives: [w[0], w[1], w[2], w[3]],
        specific_thrust: [norm[0], norm[1], norm[2]],
        gravity_world: g,
        order: ReferenceOrder::Full,
    }
}

/// Compares the optimized sampling, full and snap order, with [`oracle_sample`] (relative to
/// each quantity's scale); the snap sample has the orders it promises and zeros above.
fn check_against_oracle<T: PositionTrajectory + Clone>(
    name: &str,
    trajectory: &T,
    direction: Option<Vector3<f64>>,
) {
    let heading = match direction {
        Some(direction_world) => Heading::Fixed { direction_world },
        None => Heading::Velocity,
    };
    let reference = FlatReference::new(trajectory.clone(), heading, standard_gravity())
        .expect("valid reference");
    let (t0, t1) = trajectory.time_span();
    let close = |a: &Vector3<f64>, b: &Vector3<f64>, what: &str, t: f64| {
        assert!(
            (a - b).norm() <= 1e-13 * (1.0 + b.norm()),
            "{name} {what} at {t}: {a:?} vs {b:?}"
        );
    };
    for i in 0..=200 {
        let t = t0 + (t1 - t0) * f64::from(i) / 200.0;
        let fast = reference.sample(t).expect("regular");
        let slow = oracle_sample(trajectory, direction, t);
        assert_eq!(fast.position_derivatives, slow.position_derivatives);
        let dr = fast.world_from_reference.matrix() - slow.world_from_reference.matrix();
        assert!(dr.norm() <= 1e-14, "{name} R at {t}: {dr}");
        for k in 0..4 {
            let scale = slow.omega_derivatives[k].norm();
            let err = (fast.omega_derivatives[k] - slow.omega_derivatives[k]).norm();
            assert!(
                err <= 1e-13 * (1.0 + scale),
                "{name} omega order {k} at {t}: {err}"
            );
        }
        close(
            &Vector3::from(fast.specific_thrust),
            &Vector3::from(slow.specific_thrust),
            "specific thrust",
            t,
        );
        let snap = sample_to(&reference, t, ReferenceOrder::Snap).expect("regular");
        assert_eq!(
            (fast.order, snap.order),
            (ReferenceOrder::Full, ReferenceOrder::Snap)
        );
        assert_eq!(snap.position_derivatives, slow.position_derivatives);
        let dr = snap.world_from_reference.matrix() - slow.world_from_reference.matrix();
        assert!(dr.norm() <= 1e-14, "{name} snap R at {t}: {dr}");
        for k in 0..2 {
            let scale = slow.omega_derivatives[k].norm();
            let err = (snap.omega_derivatives[k] - slow.omega_derivatives[k]).norm();
            assert!(
                err <= 1e-13 * (1.0 + scale),
                "{name} snap omega order {k} at {t}: {err}"
            );
        }
        assert_eq!(snap.omega_derivatives[2..], [Vector3::zeros(); 2]);
        close(
            &Vector3::from(snap.specific_thrust),
            &Vector3::from(slow.specific_thrust),
            "snap specific thrust",
            t,
        );
    }
}

#[test]
fn optimized_sampling_matches_the_matrix_oracle() {
    let x = Some(Vector3::x());
    let circle = Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), 1.0, 2.0).expect("valid");
    check_against_oracle("circle", &circle, None);
    check_against_oracle("circle fixed", &circle, Some(Vector3::new(1.0, 2.0, 0.5)));
    check_against_oracle("vertical loop", &Circle::default_vertical_loop(), None);
    check_against_oracle("barrel roll", &BarrelRoll::default(), None);
    check_against_oracle("figure-eight", &FigureEight::default(), None);
    check_against_oracle("paper cycloid", &PaperCycloid::default(), None);
    check_against_oracle("paper cycloid fixed", &PaperCycloid::default(), x);
    let line = Line::new(Vector3::zeros(), Vector3::new(3.0, 1.0, 1.0), 0.0, 4.0).expect("valid");
    check_against_oracle("line", &line, x);
    check_against_oracle("hover", &Hover::new(Vector3::new(0.0, 0.0, 1.0)), x);
}

/// The minimal-rotation heading at snap order: the same attitude, ω̄_R, ω̄̇_R and specific thrust
/// as the full sample, bit for bit (the transport always runs on ē_z to order 4), zeros above.
#[test]
fn minimal_rotation_snap_samples_agree_with_full_ones() {
    let reference = FlatReference::new(
        PaperCycloid::default(),
        Heading::MinimalRotation {
            initial_direction_world: Vector3::x(),
            span: None,
        },
        standard_gravity(),
    )
    .expect("valid");
    let (t0, t1) = PaperCycloid::default().time_span();
    for i in 0..=50 {
        let t = t0 + (t1 - t0) * f64::from(i) / 50.0;
        let full = reference.sample(t).expect("regular");
        let snap = sample_to(&reference, t, ReferenceOrder::Snap).expect("regular");
        assert_eq!(snap.order, ReferenceOrder::Snap);
        assert_eq!(snap.position_derivatives, full.position_derivatives);
        assert_eq!(
            snap.world_from_reference, full.world_from_reference,
            "t = {t}"
        );
        assert_eq!(
            snap.omega_derivatives[..2],
            full.omega_derivatives[..2],
            "t = {t}"
        );
        assert_eq!(snap.omega_derivatives[2..], [Vector3::zeros(); 2]);
        assert_eq!(snap.specific_thrust, full.specific_thrust);
    }
}

/// `sample_into` writes every field: into a buffer full of NaN it gives the same sample as
/// into a zeroed buffer, bit for bit, for each heading strategy and order; a non-finite time is
/// the typed error.
#[test]
fn sample_into_fills_every_field_in_place() {
    let headings = [
        Heading::Velocity,
        Heading::Fixed {
            direction_world: Vector3::x(),
        },
        Heading::MinimalRotation {
            initial_direction_world: Vector3::x(),
            span: None,
        },
    ];
    let poisoned = || {
        let mut r = ReferenceSample::hover(f64::NAN, Vector3::zeros(), 0.0, standard_gravity());
        r.position_derivatives = [Vector3::repeat(f64::NAN); 7];
        r.world_from_reference = Rotation3::from_matrix_unchecked(Matrix3::repeat(f64::NAN));
        r.omega_derivatives = [Vector3::repeat(f64::NAN); 4];
        r.specific_thrust = [f64::NAN; 3];
        r.gravity_world = Vector3::repeat(f64::NAN);
        r
    };
    for heading in headings {
        let reference = FlatReference::new(PaperCycloid::default(), heading, standard_gravity())
            .expect("valid");
        let (t0, t1) = PaperCycloid::default().time_span();
        for order in [ReferenceOrder::Snap, ReferenceOrder::Full] {
            for i in 0..=20 {
                let t = t0 + (t1 - t0) * f64::from(i) / 20.0;
                let expected = sample_to(&reference, t, order).expect("regular");
                let mut out = poisoned();
                reference.sample_into(t, order, &mut out).expect("regular");
                assert!(out.is_finite(), "{heading:?} {order:?} t = {t}");
                assert_eq!(out, expected, "{heading:?} {order:?} t = {t}");
                // Behind `Box` and `&` (the forwarding impls), the override is what runs.
                let boxed: Box<dyn Reference> = Box::new(reference.clone());
                let mut through_box = poisoned();
                <&Box<dyn Reference> as Reference>::sample_into(
                    &&boxed,
                    t,
                    order,
                    &mut through_box,
                )
                .expect("regular");
                assert_eq!(through_box, expected, "{heading:?} {order:?} t = {t}");
            }
            let mut out = poisoned();
            assert!(matches!(
                reference.sample_into(f64::NAN, order, &mut out),
                Err(ReferenceError::NonFinite { .. })
            ));
        }
    }
}

/// The sample at `t` to `order`, by value: [`Reference::sample_into`] into a zeroed buffer.
fn sample_to(
    reference: &impl Reference,
    t: f64,
    order: ReferenceOrder,
) -> Result<ReferenceSample, ReferenceError> {
    let mut out = ReferenceSample::zeroed();
    reference.sample_into(t, order, &mut out)?;
    Ok(out)
}
