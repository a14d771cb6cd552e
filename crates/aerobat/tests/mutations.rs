//! Robustness of the loader and the simulator: 10⁴ seeded random mutations of the built-in
//! scenario files — keys deleted, values swapped for other types, numbers replaced by extreme
//! and non-finite values, arrays shortened or lengthened, unknown keys added — are fed to the
//! loader and the planner (`Scenario::from_toml_str`, `Prepared::new`). Nothing may panic:
//! each case is a typed error naming a key path, or a prepared scenario. Every 25th prepared
//! scenario is also simulated (0.2 s at dt = 0.01 s) and summarized: a completed or failed run,
//! never a panic, and the summary serializes.

use aerobat::output::Summary;
use aerobat::run::{Overrides, Prepared};
use aerobat::scenario::{BUILTIN, Scenario, ScenarioError};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use toml::Value;

/// A tiny deterministic generator driven by the proptest-drawn seed.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// One step down a TOML document.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every path to a value in the document.
fn paths(value: &Value, prefix: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        Value::Table(t) => {
            for (k, v) in t {
                prefix.push(Step::Key(k.clone()));
                out.push(prefix.clone());
                paths(v, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                prefix.push(Step::Index(i));
                out.push(prefix.clone());
                paths(v, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

/// The container of the last step of `path` and that step.
fn parent<'a>(root: &'a mut Value, path: &[Step]) -> Option<(&'a mut Value, Step)> {
    let (last, init) = path.split_last()?;
    let mut v = root;
    for step in init {
        v = match (step, v) {
            (Step::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Step::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some((v, last.clone()))
}

/// A replacement for `old`: mostly an extreme or non-finite number where a number was (so that
/// the physical validation is exercised, not only the type check), else any type or shape.
fn replacement_for(old: Option<&Value>, rng: &mut SplitMix) -> Value {
    if matches!(old, Some(Value::Float(_) | Value::Integer(_))) && rng.below(3) > 0 {
        return Value::Float(NUMBERS[rng.below(NUMBERS.len())]);
    }
    replacement(rng)
}

const NUMBERS: [f64; 18] = [
    0.0,
    -0.0,
    -1.0,
    1.0,
    1e300,
    -1e300,
    1e-300,
    -1e-300,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e-9,
    1e9,
    3.0,
    0.5,
    -1.5,
    std::f64::consts::PI,
    1e15,
];

/// Extreme and non-finite numbers, other types, and odd shapes.
fn replacement(rng: &mut SplitMix) -> Value {
    let numbers = [
        0.0,
        -0.0,
        -1.0,
        1.0,
        1e300,
        -1e300,
        1e-300,
        -1e-300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e-9,
        1e9,
        3.0,
        0.5,
        -1.5,
        std::f64::consts::PI,
        1e15,
    ];
    match rng.below(10) {
        0..=3 => Value::Float(numbers[rng.below(numbers.len())]),
        4 => Value::Integer([0, -1, 1, 7, i64::MAX, i64::MIN, 100_000][rng.below(7)]),
        5 => Value::String(["", "x", "dynamic", "hover", "fixed", "nan"][rng.below(6)].to_string()),
        6 => Value::Boolean(rng.below(2) == 0),
        7 => Value::Array(
            (0..rng.below(5))
                .map(|_| Value::Float(numbers[rng.below(numbers.len())]))
                .collect(),
        ),
        8 => Value::Array(vec![Value::Array(vec![Value::Float(1.0); 3]); 3]),
        _ => Value::Table(toml::Table::new()),
    }
}

/// Applies 1–3 random mutations to `doc`.
fn mutate(doc: &mut Value, rng: &mut SplitMix) {
    for _ in 0..1 + rng.below(3) {
        let mut all = Vec::new();
        paths(doc, &mut Vec::new(), &mut all);
        if all.is_empty() {
            return;
        }
        let path = all[rng.below(all.len())].clone();
        let op = rng.below(5);
        let Some((container, last)) = parent(doc, &path) else {
            continue;
        };
        match (container, last) {
            (Value::Table(t), Step::Key(k)) => match op {
                0 => {
                    t.remove(&k);
                }
                1 => {
                    t.insert(format!("{k}_typo"), replacement(rng));
                }
                _ => {
                    let new = replacement_for(t.get(&k), rng);
                    t.insert(k, new);
                }
            },
            (Value::Array(a), Step::Index(i)) => match op {
                0 => {
                    a.remove(i);
                }
                1 => a.push(replacement(rng)),
                _ => a[i] = replacement_for(a.get(i), rng),
            },
            _ => {}
        }
    }
}

/// What one mutated file did.
#[derive(Debug, Default)]
struct Tally {
    syntax_or_key: usize,
    invalid: usize,
    prepared: usize,
    simulated: usize,
}

fn exercise(index: usize, seed: u64, tally: &mut Tally) -> Result<(), TestCaseError> {
    let builtin = &BUILTIN[index % BUILTIN.len()];
    let mut doc: Value = toml::from_str(builtin.toml).expect("built-ins parse");
    let mut rng = SplitMix(seed);
    mutate(&mut doc, &mut rng);
    let Ok(text) = toml::to_string(&doc) else {
        return Ok(()); // not representable as TOML (e.g. an array of tables at the top)
    };
    let scenario = match Scenario::from_toml_str(&text) {
        Ok(s) => s,
        Err(e) => {
            prop_assert!(!e.to_string().is_empty());
            match &e {
                ScenarioError::Key { path, .. } | ScenarioError::Invalid { path, .. } => {
                    prop_assert!(!path.is_empty());
                    if matches!(e, ScenarioError::Key { .. }) {
                        tally.syntax_or_key += 1;
                    } else {
                        tally.invalid += 1;
                    }
                }
                _ => tally.syntax_or_key += 1,
            }
            return Ok(());
        }
    };
    // Keep the planner's reference scan short; the mutated dt and duration were validated above.
    let overrides = Overrides {
        controller: None,
        dt: Some(0.01),
        duration: Some(0.2),
    };
    let prepared = match Prepared::new(scenario, overrides) {
        Ok(p) => p,
        Err(e) => {
            prop_assert!(e.path().is_some_and(|p| !p.is_empty()), "{e}");
            tally.invalid += 1;
            return Ok(());
        }
    };
    tally.prepared += 1;
    if tally.prepared.is_multiple_of(25) {
        let mut rows = Vec::new();
        let report = prepared.run(&mut rows);
        let summary = Summary::new(&prepared, &report, 0.0);
        prop_assert!(serde_json::to_string(&summary).is_ok());
        prop_assert_eq!(summary.is_completed(), report.is_completed());
        if let Some(err) = report.error() {
            prop_assert!(!err.to_string().is_empty());
        }
        tally.simulated += 1;
    }
    Ok(())
}

#[test]
fn eleven_thousand_mutations_never_panic() {
    let mut config = Config::with_cases(11_000);
    config.rng_seed = RngSeed::Fixed(20_240_807);
    config.failure_persistence = None;
    let mut runner = proptest::test_runner::TestRunner::new(config);
    let tally = std::cell::RefCell::new(Tally::default());
    runner
        .run(&(0..BUILTIN.len(), any::<u64>()), |(index, seed)| {
            exercise(index, seed, &mut tally.borrow_mut())
        })
        .expect("no mutation panics or breaks an invariant");
    let t = tally.into_inner();
    eprintln!("{t:?}");
    // The mix must exercise every outcome, or the test proves little.
    assert!(t.syntax_or_key > 1000, "{t:?}");
    assert!(t.invalid > 1000, "{t:?}");
    assert!(t.prepared > 1000, "{t:?}");
    assert!(t.simulated > 40, "{t:?}");
}
