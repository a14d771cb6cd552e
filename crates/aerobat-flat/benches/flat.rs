//! Criterion benchmarks of flat planning: one reference sample (`flat/sample`: the flatness map
//! up to r⁽⁶⁾ and ω̄⃛ with the heading strategy; `flat/sample_snap`: up to ω̄̇, what the dynamic
//! feedback and the baselines ask for) for each primitive and for
//! minimum-snap paths through 10, 50 and 1000 waypoints (sampling must cost a binary search over
//! the knots, not more); and minimum-snap planning through 10, 100 and 1000 waypoints, to show
//! how planning grows (throughput in waypoints). Sample times are a seeded pool spread over each
//! trajectory's span, cycled between iterations; waypoints are a seeded random walk with 1–2 m
//! steps and speed/acceleration time allocation.

use std::hint::black_box;
use std::time::Duration;

use aerobat_core::{Reference, ReferenceOrder, ReferenceSample, standard_gravity};
use aerobat_flat::{
    BarrelRoll, Circle, FigureEight, FlatReference, Heading, Hover, Line, MinSnap, PaperCycloid,
    PiecewisePolynomial, PositionTrajectory, TimeAllocation, Waypoint,
};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Sample times per pool (a power of two, indexed with a mask).
const POOL: usize = 256;

/// A seeded random walk of `n` waypoints with steps of 1–2 m.
fn waypoints(n: usize, seed: u64) -> Vec<Waypoint> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut p = Vector3::new(0.0, 0.0, 1.0);
    (0..n)
        .map(|_| {
            let w = Waypoint::new(p);
            let direction = loop {
                let v = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-0.3..0.3),
                );
                if v.norm() > 0.1 {
                    break v.normalize();
                }
            };
            p += direction * rng.random_range(1.0..2.0);
            w
        })
        .collect()
}

fn min_snap(n: usize) -> MinSnap {
    MinSnap::new(
        waypoints(n, 13),
        TimeAllocation::Limits {
            max_speed: 2.0,
            max_acceleration: 3.0,
        },
    )
}

fn planned(n: usize) -> PiecewisePolynomial {
    min_snap(n)
        .plan()
        .expect("a random walk with 1-2 m steps is well conditioned")
}

/// Times the sampling of `reference` to `order` at a seeded pool of instants in its span.
fn bench_sample<T: PositionTrajectory>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    reference: &FlatReference<T>,
    order: ReferenceOrder,
) {
    let (start, end) = reference.time_span();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(17);
    let times: Vec<f64> = (0..POOL).map(|_| rng.random_range(start..end)).collect();
    let mut r = ReferenceSample::zeroed();
    for &t in &times {
        reference
            .sample_into(t, order, &mut r)
            .unwrap_or_else(|e| panic!("{name} is regular at t = {t}: {e}"));
        assert!(r.order >= order);
    }
    let mut i = 0usize;
    group.bench_function(name, |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let sampled = reference.sample_into(black_box(times[i]), order, &mut r);
            black_box(&r);
            sampled
        });
    });
}

fn bench_samples(c: &mut Criterion) {
    let g = standard_gravity();
    let fixed = Heading::Fixed {
        direction_world: Vector3::x(),
    };
    let hover =
        FlatReference::new(Hover::new(Vector3::new(0.0, 0.0, 1.0)), fixed, g).expect("valid hover");
    let line = Line::new(Vector3::zeros(), Vector3::new(3.0, 1.0, 1.0), 0.0, 4.0)
        .and_then(|l| FlatReference::new(l, fixed, g))
        .expect("valid line");
    let circle = Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), 1.0, 2.0)
        .and_then(|c| FlatReference::new(c, Heading::Velocity, g))
        .expect("valid circle");
    let vertical_loop = FlatReference::new(Circle::default_vertical_loop(), Heading::Velocity, g)
        .expect("valid loop");
    let roll =
        FlatReference::new(BarrelRoll::default(), Heading::Velocity, g).expect("valid barrel roll");
    let eight = FlatReference::new(FigureEight::default(), Heading::Velocity, g)
        .expect("valid figure-eight");
    let cycloid =
        FlatReference::new(PaperCycloid::default(), Heading::Velocity, g).expect("valid cycloid");
    let minimal = FlatReference::new(
        PaperCycloid::default(),
        Heading::MinimalRotation {
            initial_direction_world: Vector3::x(),
            span: None,
        },
        g,
    )
    .expect("valid cycloid with minimal-rotation heading");
    let min_snaps: Vec<(usize, FlatReference<PiecewisePolynomial>)> = [10, 50, 1000]
        .into_iter()
        .map(|n| {
            let reference = FlatReference::new(planned(n), fixed, g);
            (n, reference.expect("valid min-snap reference"))
        })
        .collect();
    for (group_name, order) in [
        ("flat/sample", ReferenceOrder::Full),
        ("flat/sample_snap", ReferenceOrder::Snap),
    ] {
        let mut group = c.benchmark_group(group_name);
        bench_sample(&mut group, "hover", &hover, order);
        bench_sample(&mut group, "line", &line, order);
        bench_sample(&mut group, "circle", &circle, order);
        bench_sample(&mut group, "vertical_loop", &vertical_loop, order);
        bench_sample(&mut group, "barrel_roll", &roll, order);
        bench_sample(&mut group, "figure_eight", &eight, order);
        bench_sample(&mut group, "paper_cycloid", &cycloid, order);
        if order == ReferenceOrder::Full {
            // At snap order the minimal-rotation heading costs what it does in full (its transport
            // needs ē_z to order 4), so it has one row.
            bench_sample(
                &mut group,
                "paper_cycloid_minimal_rotation",
                &minimal,
                order,
            );
        }
        for (n, reference) in &min_snaps {
            bench_sample(&mut group, &format!("min_snap_{n}"), reference, order);
        }
        group.finish();
    }
}

fn bench_plan(c: &mut Criterion) {
    let mut group = c.benchmark_group("flat/plan_min_snap");
    group.sample_size(20);
    for n in [10usize, 100, 1000] {
        let problem = min_snap(n);
        problem.plan().expect("well conditioned");
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &problem, |b, problem| {
            b.iter(|| problem.plan());
        });
    }
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_samples, bench_plan
}
criterion_main!(benches);
