//! Unit tests of minimum snap: interpolation and continuity at the knots, the end conditions, fixed
//! knot derivatives, closed loops, optimality against an independent dense KKT formulation in a
//! higher-degree monomial basis (solved with faer's LU) and against perturbations inside its
//! constraint set, time allocation, validation errors, conditioning errors and large problems.

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas here

use faer::Mat;
use faer::linalg::solvers::Solve;
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use super::*;
use crate::heading::{GL_NODES, GL_WEIGHTS};
use crate::trajectory::PositionTrajectory;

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

fn random_waypoints<R: Rng>(rng: &mut R, n: usize) -> Vec<Waypoint> {
    let mut p = Vector3::new(0.0, 0.0, 1.0);
    (0..n)
        .map(|_| {
            p += random_vector(rng, 1.5);
            Waypoint::new(p)
        })
        .collect()
}

fn random_durations<R: Rng>(rng: &mut R, n: usize) -> Vec<f64> {
    (0..n).map(|_| uniform(rng, 0.5, 2.5)).collect()
}

/// The k-th time derivative of the physical trajectory of a τ-monomial segment.
fn eval(coefficients: &[Vector3<f64>], duration: f64, tau: f64, k: usize) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    for (i, c) in coefficients.iter().enumerate().skip(k) {
        v += c * (falling(i, k) * tau.powi((i - k) as i32));
    }
    v / duration.powi(k as i32)
}

/// ∫‖r⁽⁴⁾‖² dt by Gauss–Legendre quadrature (exact for the degrees used here).
fn quadrature_cost(segments: &[Vec<Vector3<f64>>], durations: &[f64]) -> f64 {
    let mut total = 0.0;
    for (c, &t) in segments.iter().zip(durations) {
        for (x, w) in GL_NODES.iter().zip(GL_WEIGHTS.iter()) {
            let tau = 0.5 * (1.0 + x);
            total += 0.5 * w * eval(c, t, tau, 4).norm_squared() * t;
        }
    }
    total
}

/// The independent formulation: per-segment monomial coefficients in τ of degree `degree`,
/// constraints = interpolation, C³ continuity (the least that makes the snap cost finite), the
/// end conditions and the fixed knot derivatives; returns (A, b) with A·c = b for every axis.
fn constraints(
    waypoints: &[Waypoint],
    durations: &[f64],
    closed: bool,
    degree: usize,
) -> (Mat<f64>, Mat<f64>) {
    let segments = durations.len();
    let nc = degree + 1;
    // (sparse row entries, right-hand side) per constraint.
    type Row = (Vec<(usize, f64)>, Vector3<f64>);
    let mut rows: Vec<Row> = Vec::new();
    // Coefficients of p_s⁽ʲ⁾(τ)/T_sʲ in c_s.
    let derivative_row = |s: usize, tau: f64, j: usize, sign: f64| -> Vec<(usize, f64)> {
        (j..nc)
            .map(|i| {
                (
                    s * nc + i,
                    sign * falling(i, j) * tau.powi((i - j) as i32) / durations[s].powi(j as i32),
                )
            })
            .collect()
    };
    let n = waypoints.len();
    for s in 0..segments {
        rows.push((derivative_row(s, 0.0, 0, 1.0), waypoints[s].position_world));
        rows.push((
            derivative_row(s, 1.0, 0, 1.0),
            waypoints[(s + 1) % n].position_world,
        ));
    }
    let interior: Vec<usize> = if closed {
        (0..segments).collect()
    } else {
        (1..segments).collect()
    };
    for &k in &interior {
        let left = (k + segments - 1) % segments;
        for j in 1..4 {
            let mut r = derivative_row(left, 1.0, j, 1.0);
            r.extend(derivative_row(k, 0.0, j, -1.0));
            rows.push((r, Vector3::zeros()));
        }
        let w = &waypoints[k % n];
        if let Some(v) = w.velocity_world {
            rows.push((derivative_row(k, 0.0, 1, 1.0), v));
        }
        if let Some(a) = w.acceleration_world {
            rows.push((derivative_row(k, 0.0, 2, 1.0), a));
        }
    }
    if !closed {
        let first = &waypoints[0];
        let last = &waypoints[n - 1];
        let ends = [
            (0, 0.0, first.velocity_world, first.acceleration_world),
            (
                segments - 1,
                1.0,
                last.velocity_world,
                last.acceleration_world,
            ),
        ];
        for (s, tau, v, a) in ends {
            rows.push((
                derivative_row(s, tau, 1, 1.0),
                v.unwrap_or_else(Vector3::zeros),
            ));
            rows.push((
                derivative_row(s, tau, 2, 1.0),
                a.unwrap_or_else(Vector3::zeros),
            ));
            rows.push((derivative_row(s, tau, 3, 1.0), Vector3::zeros()));
        }
    }
    let mut a = Mat::<f64>::zeros(rows.len(), segments * nc);
    let mut b = Mat::<f64>::zeros(rows.len(), 3);
    for (r, (entries, value)) in rows.iter().enumerate() {
        for (col, v) in entries {
            a[(r, *col)] += v;
        }
        for c in 0..3 {
            b[(r, c)] = value[c];
        }
    }
    (a, b)
}

/// The block-diagonal snap Hessian in the same coefficients (∫ (p⁽⁴⁾)² dτ / T⁷ per segment).
fn snap_hessian(durations: &[f64], degree: usize) -> Mat<f64> {
    let nc = degree + 1;
    let mut q = Mat::<f64>::zeros(durations.len() * nc, durations.len() * nc);
    for (s, &t) in durations.iter().enumerate() {
        for i in 4..nc {
            for j in 4..nc {
                q[(s * nc + i, s * nc + j)] =
                    falling(i, 4) * falling(j, 4) / (i + j - 7) as f64 / t.powi(7);
            }
        }
    }
    q
}

/// Minimizes the snap cost subject to `constraints` through the dense KKT system.
fn kkt_solve(
    waypoints: &[Waypoint],
    durations: &[f64],
    closed: bool,
    degree: usize,
) -> Vec<Vec<Vector3<f64>>> {
    let (a, b) = constraints(waypoints, durations, closed, degree);
    let q = snap_hessian(durations, degree);
    let (m, n) = (a.nrows(), a.ncols());
    let mut kkt = Mat::<f64>::zeros(n + m, n + m);
    let mut rhs = Mat::<f64>::zeros(n + m, 3);
    for i in 0..n {
        for j in 0..n {
            kkt[(i, j)] = 2.0 * q[(i, j)];
        }
    }
    for r in 0..m {
        for c in 0..n {
            kkt[(n + r, c)] = a[(r, c)];
            kkt[(c, n + r)] = a[(r, c)];
        }
        for k in 0..3 {
            rhs[(n + r, k)] = b[(r, k)];
        }
    }
    // LU with partial pivoting and two steps of iterative refinement.
    let lu = kkt.partial_piv_lu();
    let mut x = lu.solve(&rhs);
    for _ in 0..2 {
        let r = &rhs - &kkt * &x;
        x += lu.solve(&r);
    }
    let nc = degree + 1;
    (0..durations.len())
        .map(|s| {
            (0..nc)
                .map(|i| Vector3::new(x[(s * nc + i, 0)], x[(s * nc + i, 1)], x[(s * nc + i, 2)]))
                .collect()
        })
        .collect()
}

/// The planned coefficients padded to `degree`.
fn planned_coefficients(p: &PiecewisePolynomial, degree: usize) -> Vec<Vec<Vector3<f64>>> {
    (0..p.segment_count())
        .map(|s| {
            let mut c = p.segment_coefficients(s).expect("segment exists").to_vec();
            c.resize(degree + 1, Vector3::zeros());
            c
        })
        .collect()
}

fn extent(waypoints: &[Waypoint]) -> f64 {
    let mut e: f64 = 0.0;
    for a in waypoints {
        for b in waypoints {
            e = e.max((a.position_world - b.position_world).norm());
        }
    }
    e
}

/// Largest scaled jump ‖Δr⁽ᵏ⁾‖·h̄ᵏ/L at the knots listed, for each order k.
fn jumps(p: &PiecewisePolynomial, knots: &[usize], closed: bool, length: f64) -> [f64; 7] {
    let segments = p.segment_count();
    let mut worst = [0.0f64; 7];
    for &k in knots {
        let left = if k == 0 && closed {
            segments - 1
        } else {
            k - 1
        };
        let l = p.segment_jet(left, 1.0);
        let r = p.segment_jet(k % segments, 0.0);
        let kn = p.knots();
        let h = 0.5 * ((kn[left + 1] - kn[left]) + (kn[k % segments + 1] - kn[k % segments]));
        for j in 0..7 {
            worst[j] = worst[j].max((l[j] - r[j]).norm() * h.powi(j as i32) / length);
        }
    }
    worst
}

#[test]
fn open_path_interpolates_is_c6_and_rests_at_both_ends() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    for _ in 0..5 {
        let n = 3 + (rng.next_u64() % 10) as usize;
        let w = random_waypoints(&mut rng, n);
        let d = random_durations(&mut rng, n - 1);
        let p = MinSnap::new(w.clone(), TimeAllocation::Durations(d.clone()))
            .with_start_time(1.5)
            .plan()
            .expect("plans");
        let knots = p.knots().to_vec();
        assert_eq!(knots.len(), n);
        for (k, wp) in w.iter().enumerate() {
            let r = p.position_jet(knots[k])[0];
            assert!((r - wp.position_world).norm() < 1e-9, "waypoint {k}");
            // Also approached from the left segment.
            if k > 0 {
                assert!((p.segment_jet(k - 1, 1.0)[0] - wp.position_world).norm() < 1e-9);
            }
        }
        let worst = jumps(&p, &(1..n - 1).collect::<Vec<_>>(), false, extent(&w));
        for (j, v) in worst.iter().enumerate() {
            assert!(*v < 1e-7, "order {j} jumps by {v:e}");
        }
        for end in [p.segment_jet(0, 0.0), p.segment_jet(n - 2, 1.0)] {
            for j in 1..4 {
                assert!(
                    end[j].norm() < 1e-9,
                    "end derivative {j} = {}",
                    end[j].norm()
                );
            }
        }
        // Hold outside.
        assert_eq!(p.position_jet(knots[0] - 1.0)[1], Vector3::zeros());
        assert!((p.position_jet(knots[n - 1] + 3.0)[0] - w[n - 1].position_world).norm() < 1e-9);
    }
}

#[test]
fn matches_the_independent_kkt_formulation_in_a_degree_9_basis() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(12);
    for case in 0..6 {
        let closed = case % 2 == 1;
        let n = 3 + (rng.next_u64() % 5) as usize;
        let mut w = random_waypoints(&mut rng, n);
        if case >= 2 {
            // Fixed velocities and accelerations at some waypoints (ends included when open).
            w[1] = w[1].with_velocity(random_vector(&mut rng, 1.0));
            w[n - 1] = w[n - 1].with_acceleration(random_vector(&mut rng, 1.0));
            if case >= 4 {
                w[0] = w[0]
                    .with_velocity(random_vector(&mut rng, 1.0))
                    .with_acceleration(random_vector(&mut rng, 1.0));
            }
        }
        let segments = if closed { n } else { n - 1 };
        let d = random_durations(&mut rng, segments);
        let mut problem = MinSnap::new(w.clone(), TimeAllocation::Durations(d.clone()));
        if closed {
            problem = problem.closed();
        }
        let p = problem.plan().expect("plans");
        let length = extent(&w);
        // Degree 7 (the same space): every derivative 0..6 agrees. Degree 9 (a larger space):
        // the optimum is still the septic spline, so the extra coefficients vanish; its
        // monomial derivatives of order 5, 6 carry ~1e-7 of rounding, so compare 0..4 there.
        for (degree, orders) in [(7usize, 7usize), (9, 5)] {
            let reference = kkt_solve(&w, &d, closed, degree);
            let planned = planned_coefficients(&p, degree);
            let mut worst: f64 = 0.0;
            for s in 0..segments {
                for tau in [0.0, 0.13, 0.5, 0.77, 1.0] {
                    for k in 0..orders {
                        let scale = d[s].powi(k as i32) / length;
                        let diff =
                            eval(&planned[s], d[s], tau, k) - eval(&reference[s], d[s], tau, k);
                        worst = worst.max(diff.norm() * scale);
                    }
                }
                for c in &reference[s][8..] {
                    assert!(c.norm() < 1e-7 * length, "case {case}: degree-9 term {c}");
                }
            }
            assert!(
                worst < 1e-7,
                "case {case}, degree {degree}: KKT mismatch {worst:e}"
            );
        }
        let reference = kkt_solve(&w, &d, closed, 9);
        let cost_kkt = quadrature_cost(&reference, &d);
        assert!((p.snap_cost() - cost_kkt).abs() <= 1e-8 * cost_kkt);
    }
}

#[test]
fn perturbations_inside_the_constraint_set_never_lower_the_snap_cost() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(13);
    for closed in [false, true] {
        let n = 6;
        let mut w = random_waypoints(&mut rng, n);
        w[2] = w[2].with_velocity(random_vector(&mut rng, 1.0));
        let segments = if closed { n } else { n - 1 };
        let d = random_durations(&mut rng, segments);
        let mut problem = MinSnap::new(w.clone(), TimeAllocation::Durations(d.clone()));
        if closed {
            problem = problem.closed();
        }
        let p = problem.plan().expect("plans");
        let degree = 8;
        let c0 = planned_coefficients(&p, degree);
        let base = quadrature_cost(&c0, &d);
        // Null space projector of A: δ = v − Aᵀ (A Aᵀ)⁻¹ A v.
        let (a, _) = constraints(&w, &d, closed, degree);
        let aat = &a * a.transpose();
        let lu = aat.partial_piv_lu();
        let ncols = a.ncols();
        for _ in 0..20 {
            let mut v = Mat::<f64>::zeros(ncols, 3);
            for i in 0..ncols {
                for c in 0..3 {
                    v[(i, c)] = uniform(&mut rng, -1.0, 1.0);
                }
            }
            let av = &a * &v;
            let correction = a.transpose() * lu.solve(&av);
            let delta = &v - correction;
            let residual = (&a * &delta).norm_max();
            assert!(
                residual < 1e-9,
                "projected direction violates constraints by {residual:e}"
            );
            let nc = degree + 1;
            let perturbed = |eps: f64| -> Vec<Vec<Vector3<f64>>> {
                c0.iter()
                    .enumerate()
                    .map(|(s, seg)| {
                        seg.iter()
                            .enumerate()
                            .map(|(i, c)| {
                                let k = s * nc + i;
                                c + Vector3::new(delta[(k, 0)], delta[(k, 1)], delta[(k, 2)]) * eps
                            })
                            .collect()
                    })
                    .collect()
            };
            for eps in [1e-3, 1e-2, 0.1, 1.0] {
                let plus = quadrature_cost(&perturbed(eps), &d);
                let minus = quadrature_cost(&perturbed(-eps), &d);
                assert!(
                    plus >= base * (1.0 - 1e-12),
                    "cost fell from {base} to {plus}"
                );
                assert!(
                    minus >= base * (1.0 - 1e-12),
                    "cost fell from {base} to {minus}"
                );
                // cost(c ± εδ) = base ± 2εg + ε²q with g = ⟨Qc, δ⟩ and q = δᵀQδ,
                // plus − minus = 4εg and (plus + minus)/2 − base = ε²q. Optimality: g ≈ 0
                // relative to its Cauchy–Schwarz bound √(base·q).
                let q = (0.5 * (plus + minus) - base) / (eps * eps);
                let g = (plus - minus) / (4.0 * eps);
                assert!(q > 0.0);
                assert!(
                    g.abs() <= 1e-6 * (base * q).sqrt(),
                    "gradient {g:e} vs {:e}",
                    (base * q).sqrt()
                );
            }
        }
    }
}

#[test]
fn fixed_derivatives_hold_and_relax_exactly_the_predicted_orders() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(14);
    let n = 6;
    let mut w = random_waypoints(&mut rng, n);
    let v2 = random_vector(&mut rng, 1.0);
    let a3 = random_vector(&mut rng, 1.0);
    let (v4, a4) = (random_vector(&mut rng, 1.0), random_vector(&mut rng, 1.0));
    w[2] = w[2].with_velocity(v2);
    w[3] = w[3].with_acceleration(a3);
    w[4] = w[4].with_velocity(v4).with_acceleration(a4);
    let d = random_durations(&mut rng, n - 1);
    let p = MinSnap::new(w.clone(), TimeAllocation::Durations(d))
        .plan()
        .expect("plans");
    let knots = p.knots().to_vec();
    assert!((p.position_jet(knots[2])[1] - v2).norm() < 1e-9);
    assert!((p.position_jet(knots[3])[2] - a3).norm() < 1e-9);
    assert!((p.position_jet(knots[4])[1] - v4).norm() < 1e-9);
    assert!((p.position_jet(knots[4])[2] - a4).norm() < 1e-9);
    let length = extent(&w);
    let j1 = jumps(&p, &[1], false, length);
    let j2 = jumps(&p, &[2], false, length);
    let j3 = jumps(&p, &[3], false, length);
    let j4 = jumps(&p, &[4], false, length);
    for k in 0..7 {
        assert!(j1[k] < 1e-7, "free knot, order {k}");
    }
    for k in 0..6 {
        assert!(j2[k] < 1e-7, "fixed velocity, order {k}");
    }
    for k in [0, 1, 2, 3, 4, 6] {
        assert!(j3[k] < 1e-7, "fixed acceleration, order {k}");
    }
    for k in 0..5 {
        assert!(j4[k] < 1e-7, "fixed velocity and acceleration, order {k}");
    }
    // The relaxed orders do jump (the constraints are active).
    assert!(j2[6] > 1e-6 && j3[5] > 1e-6 && j4[5] > 1e-6 && j4[6] > 1e-6);
}

#[test]
fn closed_loops_are_periodic_and_c6_at_the_wrap() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(15);
    for n in [2, 3, 7] {
        let w = random_waypoints(&mut rng, n);
        let d = random_durations(&mut rng, n);
        let p = MinSnap::new(w.clone(), TimeAllocation::Durations(d.clone()))
            .closed()
            .plan()
            .expect("plans");
        assert_eq!(p.segment_count(), n);
        let length = extent(&w);
        let worst = jumps(&p, &(0..n).collect::<Vec<_>>(), true, length);
        for (j, v) in worst.iter().enumerate() {
            assert!(*v < 1e-7, "n = {n}: order {j} jumps by {v:e}");
        }
        let period: f64 = d.iter().sum();
        for t in [0.3, 1.7, 2.9] {
            let a = p.position_jet(t);
            let b = p.position_jet(t + 3.0 * period);
            let c = p.position_jet(t - period);
            for k in 0..7 {
                assert!((a[k] - b[k]).norm() <= 1e-9 * (1.0 + a[k].norm()));
                assert!((a[k] - c[k]).norm() <= 1e-9 * (1.0 + a[k].norm()));
            }
        }
    }
}

#[test]
fn time_allocation_from_limits_and_total_duration() {
    let w = vec![
        Waypoint::new(Vector3::zeros()),
        Waypoint::new(Vector3::new(4.0, 0.0, 0.0)),
        Waypoint::new(Vector3::new(4.0, 1.0, 0.0)),
    ];
    let limits = TimeAllocation::Limits {
        max_speed: 2.0,
        max_acceleration: 1.0,
    };
    let p = MinSnap::new(w.clone(), limits.clone());
    let d = p.durations().expect("allocates");
    // 4 m ≥ v²/a = 4 m: L/v + v/a = 4 s; 1 m < 4 m: 2√(L/a) = 2 s.
    assert!((d[0] - 4.0).abs() < 1e-15 && (d[1] - 2.0).abs() < 1e-15);
    let closed = MinSnap::new(w.clone(), limits.clone())
        .closed()
        .durations()
        .expect("allocates");
    assert_eq!(closed.len(), 3);
    assert!((closed[2] - (17f64.sqrt() / 2.0 + 2.0)).abs() < 1e-12);
    let scaled = MinSnap::new(w.clone(), limits).with_total_duration(12.0);
    let ds = scaled.durations().expect("allocates");
    assert!((ds.iter().sum::<f64>() - 12.0).abs() < 1e-12);
    assert!((ds[0] / ds[1] - 2.0).abs() < 1e-12);
    let plan = scaled.plan().expect("plans");
    assert!((plan.time_span().1 - 12.0).abs() < 1e-12);
}

#[test]
fn invalid_problems_are_typed_errors() {
    let p = |v: Vec<Waypoint>, a: TimeAllocation| MinSnap::new(v, a).plan();
    let w2 = vec![Waypoint::new(Vector3::zeros()), Waypoint::new(Vector3::x())];
    assert_eq!(
        p(
            vec![Waypoint::new(Vector3::zeros())],
            TimeAllocation::Durations(vec![])
        ),
        Err(PlanError::TooFewWaypoints {
            count: 1,
            required: 2
        })
    );
    assert!(matches!(
        p(w2.clone(), TimeAllocation::Durations(vec![1.0, 2.0])),
        Err(PlanError::CountMismatch {
            expected: 1,
            got: 2,
            ..
        })
    ));
    assert!(matches!(
        p(w2.clone(), TimeAllocation::Durations(vec![0.0])),
        Err(PlanError::NonPositive { .. })
    ));
    assert!(matches!(
        p(w2.clone(), TimeAllocation::Durations(vec![f64::NAN])),
        Err(PlanError::NonFinite { .. })
    ));
    let nan = vec![
        Waypoint::new(Vector3::zeros()),
        Waypoint::new(Vector3::new(f64::NAN, 0.0, 0.0)),
    ];
    assert!(matches!(
        p(nan, TimeAllocation::Durations(vec![1.0])),
        Err(PlanError::NonFinite {
            what: "waypoint position"
        })
    ));
    let repeated = vec![
        Waypoint::new(Vector3::zeros()),
        Waypoint::new(Vector3::x()),
        Waypoint::new(Vector3::x()),
    ];
    let limits = TimeAllocation::Limits {
        max_speed: 1.0,
        max_acceleration: 1.0,
    };
    assert_eq!(
        p(repeated.clone(), limits),
        Err(PlanError::ZeroLengthSegment { index: 1 })
    );
    // With explicit durations a repeated waypoint is a legitimate stop-and-go.
    assert!(p(repeated, TimeAllocation::Durations(vec![1.0, 1.0])).is_ok());
    assert!(matches!(
        p(
            w2.clone(),
            TimeAllocation::Limits {
                max_speed: -1.0,
                max_acceleration: 1.0
            }
        ),
        Err(PlanError::NonPositive { .. })
    ));
    // Two waypoints: no free unknowns, the septic rest-to-rest polynomial.
    let two = p(w2, TimeAllocation::Durations(vec![2.0])).expect("plans");
    assert!((two.position_jet(1.0)[0] - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-14);
}

#[test]
fn extreme_duration_ratios_are_reported_as_ill_conditioned() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(16);
    let w = random_waypoints(&mut rng, 5);
    let ok = MinSnap::new(
        w.clone(),
        TimeAllocation::Durations(vec![1.0, 1.0, 1.0, 1.0]),
    )
    .plan_with_diagnostics()
    .expect("plans");
    assert!(ok.1.condition_estimate < 1e3, "{:?}", ok.1);
    assert!(ok.1.relative_residual < 1e-14);
    let bad = MinSnap::new(w, TimeAllocation::Durations(vec![1.0, 1e-4, 1.0, 1.0])).plan();
    assert!(
        matches!(bad, Err(PlanError::IllConditioned { condition_estimate, .. }) if condition_estimate > 1e10),
        "{bad:?}"
    );
}

#[test]
fn thousands_of_waypoints_solve_with_bounded_conditioning() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(17);
    for closed in [false, true] {
        let n = 2000;
        let w = random_waypoints(&mut rng, n);
        let segments = if closed { n } else { n - 1 };
        let d = random_durations(&mut rng, segments);
        let mut problem = MinSnap::new(w.clone(), TimeAllocation::Durations(d));
        if closed {
            problem = problem.closed();
        }
        let (p, diag) = problem.plan_with_diagnostics().expect("plans");
        assert!(diag.unknowns >= 3 * (n - 2));
        assert!(diag.condition_estimate < 1e6, "{diag:?}");
        let knots = p.knots().to_vec();
        for k in (0..n).step_by(97) {
            assert!((p.position_jet(knots[k])[0] - w[k].position_world).norm() < 1e-9);
        }
        let worst = jumps(&p, &(1..n - 1).collect::<Vec<_>>(), false, 3.0);
        for (j, v) in worst.iter().enumerate() {
            assert!(*v < 1e-7, "order {j} jumps by {v:e}");
        }
    }
}

#[test]
fn hermite_basis_reproduces_end_derivatives() {
    let m = hermite_to_monomial();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(18);
    let x: Vec<f64> = (0..8).map(|_| uniform(&mut rng, -2.0, 2.0)).collect();
    let c: Vec<Vector3<f64>> = (0..8)
        .map(|i| Vector3::repeat((0..8).map(|l| m[(i, l)] * x[l]).sum::<f64>()))
        .collect();
    for j in 0..4 {
        assert!((eval(&c, 1.0, 0.0, j).x - x[j]).abs() < 1e-12);
        assert!((eval(&c, 1.0, 1.0, j).x - x[4 + j]).abs() < 1e-11);
    }
}
