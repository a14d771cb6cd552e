//! Criterion benchmarks of the simulator: one RKMK4 step of the plant alone (through a closure,
//! and as the sampled-data loop steps it); one closed-loop step
//! in the sampled-data mode (controller once, RK4 of the plant under the held wrench, one
//! reference sample) and in the continuous-time mode (controller at every RK4 stage, reference
//! at each distinct stage time: two samples a step, as `Simulation` does); a full 10 s flight at dt = 1 ms in both modes without trace output; the same flight
//! end to end with the CSV trace written to a file (construction included: what the RotorPy
//! comparison of docs/performance.md times); and a 1000-run Monte Carlo campaign on 1 and 2
//! threads (throughput in drone-steps).
//!
//! The harness samples the reference to the law's `Controller::reference_order`, as
//! `Simulation` does. The scenario matches docs/peer/rotorpy_flight.py: the reference vehicle (0.8 kg, "+" layout,
//! unlimited rotors) tracking a horizontal circle of radius 1 m at 0.2 Hz about (0, 0, 1) m with a
//! fixed heading, starting at rest at the circle's first point. The harness is generic over the
//! controller: the moving-frame laws and the baselines (Lee, inertial, Euler; default gains) get
//! the same rows.

use std::convert::Infallible;
use std::hint::black_box;
use std::time::Duration;

use aerobat_control::{
    EulerCascade, EulerGains, InertialQuasiStatic, LeeController, LeeGains, QuasiStaticGains,
};
use aerobat_core::{Controller, Plant, RigidBodyState, Wrench};
use aerobat_plant::IdealQuadrotor;
use aerobat_sim::{Campaign, CsvTraceWriter, Integrator, SimConfig, Simulation, rk4_step};
use criterion::{
    BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group, criterion_main,
};
use nalgebra::Vector3;
use rand::RngExt;

#[path = "support/scenario.rs"]
mod scenario;

use scenario::{ContinuousLoop, DT, SampledLoop, circle, dynamic, quasi_static, start};

fn sampled(duration: f64) -> SimConfig {
    SimConfig::new(DT, duration).with_control_period(DT)
}

/// One RKMK4 step of the plant under a held wrench, from a fixed mid-flight state (the cost does
/// not depend on the state; advancing it under a constant torque would spin it up without end):
/// `rk4_step` with the plant derivative in a closure, and `rk4_step_held`, the
/// `Integrator::step_held` the sampled-data loop uses (the plant's nominal derivative inlined
/// into the stages).
fn bench_rk4(c: &mut Criterion) {
    let plant = IdealQuadrotor::reference();
    let wrench = Wrench::new(0.8 * 9.81, Vector3::new(1e-3, -2e-3, 5e-4));
    let x = RigidBodyState::new(
        Vector3::new(1.0, 0.0, 1.0),
        Vector3::new(0.0, 1.2, 0.0),
        aerobat_so3::exp(&Vector3::new(0.1, -0.05, 0.3)),
        Vector3::new(0.2, -0.1, 0.5),
    );
    let mut group = c.benchmark_group("sim");
    group.bench_function("rk4_step", |b| {
        b.iter(|| {
            rk4_step(black_box(&x), 0.0, DT, |t, s| {
                Ok::<_, Infallible>(plant.derivative(t, s, black_box(&wrench)))
            })
        });
    });
    group.bench_function("rk4_step_held", |b| {
        b.iter(|| Integrator::Rk4.step_held(&plant, black_box(&x), 0.0, DT, black_box(&wrench)));
    });
    group.finish();
}

/// The step, flight and campaign rows of one controller.
fn bench_closed_loop<C>(c: &mut Criterion, name: &str, controller: &C)
where
    C: Controller + Clone + Sync,
    C::State: Send,
{
    let plant = IdealQuadrotor::reference();
    let reference = circle();

    // Sampled-data step: the state advances along the flight from one iteration to the next.
    {
        let mut sampled_loop = SampledLoop::new(controller, &reference);
        let mut group = c.benchmark_group("sim/step_sampled");
        group.bench_function(name, |b| {
            b.iter(|| sampled_loop.step(&plant, controller, &reference));
        });
        group.finish();
    }
    // Continuous-time step: the controller at every stage, the reference at every distinct
    // stage time, as `Simulation` samples it (the two midpoint stages share t + h/2 and the
    // last stage is the next step's first, so two samples a step).
    {
        let mut continuous_loop = ContinuousLoop::new(controller, &reference);
        let mut group = c.benchmark_group("sim/step_continuous");
        group.bench_function(name, |b| {
            b.iter(|| continuous_loop.step(&plant, controller, &reference));
        });
        group.finish();
    }
    // Full 10 s flights without trace output (`()` sink; rows and metrics are still computed).
    for (group_name, config) in [
        ("sim/flight_10s_sampled", sampled(10.0)),
        ("sim/flight_10s_continuous", SimConfig::new(DT, 10.0)),
    ] {
        let sim = Simulation::new(
            plant.clone(),
            controller.clone(),
            reference.clone(),
            start(),
            config,
        )
        .expect("valid simulation");
        let report = sim.run(&mut ());
        assert!(
            report.is_completed(),
            "{group_name}/{name}: {:?}",
            report.result
        );
        assert_eq!(report.steps, 10_000);
        let mut group = c.benchmark_group(group_name);
        flight_settings(&mut group);
        group.bench_function(name, |b| b.iter(|| sim.run(&mut ())));
        group.finish();
    }
    // End to end: build everything, simulate 10 s, write the CSV trace to a file.
    {
        let path =
            std::env::temp_dir().join(format!("aerobat-bench-{name}-{}.csv", std::process::id()));
        let flight = || {
            let sim = Simulation::new(
                IdealQuadrotor::reference(),
                controller.clone(),
                circle(),
                start(),
                sampled(10.0),
            )
            .expect("valid simulation");
            let file = std::fs::File::create(&path).expect("temp dir is writable");
            let mut writer = CsvTraceWriter::new(file).expect("header written");
            let report = sim.run(&mut writer);
            writer.into_inner().expect("trace flushed");
            report
        };
        assert!(flight().is_completed());
        let rows = std::fs::read_to_string(&path).map_or(0, |s| s.lines().count());
        assert_eq!(rows, 10_002, "header + 10 001 rows");
        let mut group = c.benchmark_group("sim/flight_10s_csv");
        flight_settings(&mut group);
        group.bench_function(name, |b| b.iter(flight));
        group.finish();
        let _ = std::fs::remove_file(&path);
    }
}

/// Flights take milliseconds: 10 flat samples (equal iteration counts) keep a row near 2 s.
/// Flights: 20 samples over 4 s, so that the median rides out the bursts of a shared VM.
fn flight_settings(group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(20)
        .measurement_time(Duration::from_secs(4))
        .throughput(Throughput::Elements(10_000));
}

/// 1000 runs of 1 s at 1 kHz (sampled-data, dynamic feedback), each from its own seeded
/// initial position error.
fn bench_campaign<C>(c: &mut Criterion, controller: &C)
where
    C: Controller + Clone + Sync,
    C::State: Send,
{
    const RUNS: usize = 1000;
    let plant = IdealQuadrotor::reference();
    let reference = circle();
    let run = |_: usize, rng: &mut rand_xoshiro::Xoshiro256PlusPlus| {
        let offset = Vector3::new(
            rng.random_range(-0.3..0.3),
            rng.random_range(-0.3..0.3),
            rng.random_range(-0.3..0.3),
        );
        let x0 = RigidBodyState::at_rest(start().position_world + offset);
        Simulation::new(
            plant.clone(),
            controller.clone(),
            reference.clone(),
            x0,
            sampled(1.0),
        )
        .expect("valid simulation")
        .run(&mut ())
    };
    let check = Campaign::new(RUNS, 11)
        .with_threads(1)
        .run(run, None)
        .expect("thread pool");
    assert_eq!(
        check.aggregate.completed, RUNS,
        "every campaign run completes"
    );
    let mut group = c.benchmark_group(format!("sim/campaign_{RUNS}"));
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4))
        .throughput(Throughput::Elements((RUNS * 1000) as u64));
    for threads in [1usize, 2] {
        let campaign = Campaign::new(RUNS, 11).with_threads(threads);
        group.bench_with_input(
            BenchmarkId::from_parameter(threads),
            &campaign,
            |b, campaign| {
                b.iter(|| campaign.run(run, None).expect("thread pool"));
            },
        );
    }
    group.finish();
}

fn bench_controllers(c: &mut Criterion) {
    bench_closed_loop(c, "dynamic", &dynamic());
    bench_closed_loop(c, "quasi_static", &quasi_static());
    let params = *IdealQuadrotor::reference().rigid_body();
    bench_closed_loop(c, "lee", &LeeController::new(params, LeeGains::default()));
    bench_closed_loop(
        c,
        "inertial",
        &InertialQuasiStatic::new(params, QuasiStaticGains::default()),
    );
    bench_closed_loop(
        c,
        "euler",
        &EulerCascade::new(params, EulerGains::default()),
    );
}

/// The campaign rows first: the CSV flights leave megabytes of dirty pages whose write-back
/// takes the second core for a while, which a 2-thread run measured after them would pay.
fn bench_campaigns(c: &mut Criterion) {
    bench_campaign(c, &dynamic());
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_campaigns, bench_rk4, bench_controllers
}
criterion_main!(benches);
