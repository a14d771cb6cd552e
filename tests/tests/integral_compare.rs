//! The compare table of the integral variants on every built-in scenario, through the same
//! scenario pipeline `aerobat compare` uses: the dynamic, quasi-static and Lee laws with the
//! scenario's own poles, and each with one pole more (the scenario's first pole repeated: the
//! integral of the error) — the moving-frame laws also with the thrust-scale estimate at its
//! default poles — flown nominal (the controller's model is the vehicle) and mismatched (the
//! model 1/1.2 of the vehicle's mass and 1/1.3 of its inertia, as in `disturbance.rs`). Each
//! cell is the last-third maximum of |d| and the final |d|, or where the flight stopped.
//! `cargo test -p aerobat-tests --release --test integral_compare -- --nocapture` prints the
//! table of docs/verification.md. `paper-integral` is `paper` with the integral variants and is
//! left out.

use aerobat::scenario::{BUILTIN, ModelSpec, Overrides, Prepared, Scenario, short};
use aerobat_control::{ControllerConfig, ControllerKind, EstimatorConfig, EstimatorKind};
use aerobat_core::ControlError;
use aerobat_sim::TraceRow;

/// A law as the table flies it.
#[derive(Clone, Copy, PartialEq)]
enum Variant {
    Plain,
    /// One pole more on every list the law reads, and (moving-frame laws) the thrust scale.
    Integral,
}

/// What one flight gave.
#[derive(Debug)]
enum Outcome {
    /// Last-third max |d| and final |d|, m.
    Completed { last_third: f64, last: f64 },
    /// Where and why it stopped.
    Stopped(String),
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Completed { last_third, last } => {
                write!(f, "{} · final {}", short(*last_third), short(*last))
            }
            Self::Stopped(why) => write!(f, "**{why}**"),
        }
    }
}

/// `poles` with its first pole repeated once more.
fn one_more(poles: &mut Vec<aerobat_control::Pole>) {
    let first = poles[0];
    poles.push(first);
}

/// The scenario's controller configuration for `kind` as `variant`.
fn configure(base: &ControllerConfig, kind: ControllerKind, variant: Variant) -> ControllerConfig {
    let mut config = base.clone();
    config.kind = kind;
    config.estimator = None;
    if variant == Variant::Integral {
        match kind {
            ControllerKind::Dynamic => one_more(&mut config.position_poles),
            ControllerKind::QuasiStatic => {
                one_more(&mut config.along_poles);
                one_more(&mut config.lateral_poles);
            }
            ControllerKind::Lee => one_more(&mut config.translation_poles),
            _ => unreachable!("the table flies dynamic, quasi-static and lee"),
        }
        if kind != ControllerKind::Lee {
            one_more(&mut config.delta_poles);
            config.estimator = Some(EstimatorConfig {
                kind: EstimatorKind::ThrustScale,
                poles: vec![
                    aerobat_control::Pole::Real(aerobat_control::DEFAULT_ESTIMATOR_POLE,);
                    2
                ],
            });
        }
    }
    config
}

/// Flies `scenario` with `kind` as `variant`, nominal or with the model mismatch.
fn fly(scenario: &Scenario, kind: ControllerKind, variant: Variant, mismatch: bool) -> Outcome {
    let mut scenario = scenario.clone();
    scenario.controller = configure(&scenario.controller, kind, variant);
    if mismatch {
        scenario.model = ModelSpec {
            mass: Some(scenario.vehicle.mass / 1.2),
            inertia: Some(scenario.vehicle.inertia / 1.3),
        };
    }
    let prepared = match Prepared::new(scenario, Overrides::default()) {
        Ok(prepared) => prepared,
        Err(e) => return Outcome::Stopped(format!("refused: {e}")),
    };
    let mut rows: Vec<TraceRow> = Vec::new();
    let report = prepared.run(&mut rows);
    let errors: Vec<f64> = rows.iter().map(|r| r.position_error_world.norm()).collect();
    match &report.result {
        Ok(()) => Outcome::Completed {
            last_third: errors[errors.len() - errors.len() / 3..]
                .iter()
                .fold(0.0, |a, &b| a.max(b)),
            last: *errors.last().expect("a completed flight has rows"),
        },
        Err(e) => {
            // The singular set the law met, or else the innermost cause.
            let mut cause: &dyn std::error::Error = e;
            let mut why = None;
            loop {
                if let Some(ControlError::Singular { singularity, .. }) = cause.downcast_ref() {
                    why = Some(singularity.to_string());
                }
                match cause.source() {
                    Some(source) => cause = source,
                    None => break,
                }
            }
            let why = why.unwrap_or_else(|| cause.to_string());
            Outcome::Stopped(format!("stops at {} s: {why}", short(report.t_end)))
        }
    }
}

#[test]
fn compare_table_of_the_integral_variants_on_every_built_in() {
    let laws = [
        ("dynamic", ControllerKind::Dynamic, Variant::Plain),
        (
            "dynamic + integral + thrust scale",
            ControllerKind::Dynamic,
            Variant::Integral,
        ),
        ("quasi-static", ControllerKind::QuasiStatic, Variant::Plain),
        (
            "quasi-static + integral + thrust scale",
            ControllerKind::QuasiStatic,
            Variant::Integral,
        ),
        ("lee", ControllerKind::Lee, Variant::Plain),
        ("lee + integral", ControllerKind::Lee, Variant::Integral),
    ];
    println!("| scenario | law | nominal: last-third max, final | mismatched |");
    println!("|---|---|---|---|");
    let mut checked = 0;
    for builtin in BUILTIN.iter().filter(|b| b.name != "paper-integral") {
        let scenario = builtin.scenario().expect("a built-in loads");
        let mut plain_mismatch = None;
        for (name, kind, variant) in laws {
            let nominal = fly(&scenario, kind, variant, false);
            let mismatched = fly(&scenario, kind, variant, true);
            println!("| `{}` | {name} | {nominal} | {mismatched} |", builtin.name);
            if variant == Variant::Plain {
                plain_mismatch = Some(mismatched);
                continue;
            }
            // Where the plain law completes the mismatched flight, the integral variant
            // completes it too and its last third is no worse.
            if let Some(Outcome::Completed { last_third, .. }) = plain_mismatch.take() {
                let Outcome::Completed {
                    last_third: rejected,
                    ..
                } = mismatched
                else {
                    panic!(
                        "{} {name}: the integral variant stops where the plain law completes: {mismatched}",
                        builtin.name
                    );
                };
                assert!(
                    rejected <= last_third.max(1e-9),
                    "{} {name}: last-third error {rejected} worse than the plain law's {last_third}",
                    builtin.name
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 12, "only {checked} comparisons");
}
