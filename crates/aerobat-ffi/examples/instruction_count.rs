//! A deterministic cost probe of one evaluation through the C ABI, for use under valgrind where
//! wall-clock benchmarks are too noisy: `instruction_count <path> <calls>` evaluates the dynamic
//! law `<calls>` times over a pool of 256 instants along the paper's cycloid (the `ffi` bench's
//! pool), either through `aerobat_controller_evaluate` (`ffi`, the C structs in and out with
//! every input check) or through the Rust law directly (`rust`, `DynamicFeedback::evaluate`).
//! The instructions per call are the difference of two runs divided by the difference of their
//! call counts, which cancels the setup:
//!
//! ```sh
//! cargo build --release -p aerobat-ffi --example instruction_count
//! for n in 1000 3000; do
//!   valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
//!     target/release/examples/instruction_count ffi $n 2>&1 | grep 'I *refs'
//! done   # (I(3000) − I(1000)) / 2000 = instructions per call
//! ```

// The C ABI is called as C calls it: through raw pointers to valid values.
#![allow(unsafe_code)]

use std::hint::black_box;
use std::process::ExitCode;

use aerobat_control::{DynamicFeedback, DynamicGains};
use aerobat_core::{Controller, RigidBodyParams};
use aerobat_ffi::*;

#[path = "../benches/support/pool.rs"]
mod pool;

use pool::{POOL, c_reference, c_state};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let (Some(path), Some(Ok(calls))) = (args.get(1), args.get(2).map(|n| n.parse::<usize>()))
    else {
        eprintln!("usage: instruction_count ffi|rust <calls>");
        return ExitCode::from(2);
    };
    let pool = pool::pool();
    match path.as_str() {
        "rust" => {
            let model = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009]).expect("valid");
            let law = DynamicFeedback::new(model, DynamicGains::default());
            let z = law.initial_state(pool[0].1.t, &pool[0].0, &pool[0].1);
            let mut sum = 0.0;
            for k in 0..calls {
                let (x, r) = &pool[k % POOL];
                let out = law
                    .evaluate(r.t, black_box(x), &z, black_box(r))
                    .expect("regular");
                sum += out.wrench.thrust;
            }
            black_box(sum);
        }
        "ffi" => {
            let c_pool: Vec<(AerobatState, AerobatReference)> = pool
                .iter()
                .map(|(x, r)| (c_state(x), c_reference(r)))
                .collect();
            let mut config = core::mem::MaybeUninit::<AerobatConfig>::uninit();
            let mut controller = Box::new(AerobatController {
                storage: [0; AEROBAT_CONTROLLER_WORDS],
            });
            let mut wrench = AerobatWrench::default();
            // SAFETY: valid pointers to live values.
            unsafe {
                assert_eq!(
                    aerobat_config_default(AEROBAT_LAW_DYNAMIC, config.as_mut_ptr()),
                    AEROBAT_STATUS_OK
                );
                let mut config = config.assume_init();
                config.mass = 0.8;
                assert_eq!(
                    aerobat_controller_create(&mut *controller, &config),
                    AEROBAT_STATUS_OK
                );
                assert_eq!(
                    aerobat_controller_reset(&mut *controller, &c_pool[0].0, &c_pool[0].1),
                    AEROBAT_STATUS_OK
                );
                let mut sum = 0.0;
                for k in 0..calls {
                    let (x, r) = &c_pool[k % POOL];
                    let status = aerobat_controller_evaluate(
                        &mut *controller,
                        black_box(x),
                        black_box(r),
                        &mut wrench,
                        core::ptr::null_mut(),
                    );
                    assert_eq!(status, AEROBAT_STATUS_OK);
                    sum += wrench.thrust;
                }
                black_box(sum);
            }
        }
        _ => {
            eprintln!("usage: instruction_count ffi|rust <calls>");
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}
