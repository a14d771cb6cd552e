//! The `aerobat` command line: fly a scenario (built-in or TOML file) and write its trace,
//! summary and plots; list and show the built-in scenarios; compare controllers; run Monte
//! Carlo campaigns. Argument parsing and printing only — the work is in `aerobat::commands`.
//!
//! Exit status (`EXIT_CODES`, shown by `--help`): 0 on success, 1 when the scenario, an option
//! or an output is invalid (nothing half-done is written), 2 for a command-line usage error
//! (clap), 3 when `fly` ran but the flight failed (its trace up to the failure and its summary
//! are written) or when every flight of `compare` / every run of `campaign` failed, 130/143
//! when SIGINT/SIGTERM stopped a flight or a campaign (what completed is written).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use aerobat::commands::{self, CampaignOptions};
use aerobat::run::Overrides;
use aerobat::scenario::{ControllerKind, Scenario, builtin};
use clap::{Parser, Subcommand};

/// The exit statuses, shown by `--help` (and listed in the README).
const EXIT_CODES: &str = "\
Exit status:
  0    success (also when standard output is closed early, e.g. `aerobat list | head -1`)
  1    invalid scenario, option or output (a full disk or device, a busy output folder)
  2    command-line usage error
  3    a flight failed (`fly`: its trace and summary up to the failure are written), or
       every flight of `compare` or every run of `campaign` failed (all files written)
  130  `fly` or `campaign` stopped by SIGINT (Ctrl-C): `fly` finishes the current row and
       writes the trace so far, `campaign` the finished runs, with a summary marked
       \"interrupted\"
  143  `fly` or `campaign` stopped by SIGTERM (as for 130)";

/// Quadrotor tracking on SO(3) with the moving-frame controllers of Konz & Rudolph.
#[derive(Debug, Parser)]
#[command(name = "aerobat", version, about, long_about = None, after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Options shared by the commands that run a scenario.
#[derive(Debug, clap::Args)]
struct RunArgs {
    /// Integration step, s (overrides simulation.dt).
    #[arg(long, value_name = "S")]
    dt: Option<f64>,
    /// Simulated duration, s (overrides duration).
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Fly a scenario and write trace.csv, summary.json and plots (path, error, attitude, rotors, margins, pose).
    Fly {
        /// A built-in scenario name (see `aerobat list`) or a path to a .toml file.
        #[arg(default_value = "paper")]
        scenario: String,
        /// Controller: dynamic, quasi-static, or a baseline: lee, inertial, euler.
        #[arg(long, short, value_name = "KIND", value_parser = parse_kind)]
        controller: Option<ControllerKind>,
        /// Do not draw the SVG plots (pose.svg included).
        #[arg(long)]
        no_plots: bool,
        /// Also write replay.html, the flight animated in 3-D (one self-contained page).
        #[arg(long)]
        replay: bool,
        /// Write a trace larger than 2 GB (refused otherwise; the size is predicted from the
        /// steps and the decimation).
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        run: RunArgs,
    },
    /// List the built-in scenarios and the controllers.
    List,
    /// Print a built-in scenario's TOML file (copy it to start your own).
    Show {
        /// A built-in scenario name.
        scenario: String,
    },
    /// Run several controllers on one scenario and tabulate the results.
    Compare {
        /// A built-in scenario name or a path to a .toml file.
        scenario: String,
        /// Comma-separated controller kinds (default: every kind `aerobat list` shows whose options
        /// the scenario's [controller] table fits; the others are named on stderr).
        #[arg(long, value_name = "A,B,...", value_delimiter = ',', value_parser = parse_kind)]
        controllers: Option<Vec<ControllerKind>>,
        /// Also write replay.html, one vehicle per controller animated in 3-D.
        #[arg(long)]
        replay: bool,
        #[command(flatten)]
        run: RunArgs,
    },
    /// Monte Carlo over the perturbations of the scenario's [campaign] table.
    Campaign {
        /// A built-in scenario name or a path to a .toml file.
        scenario: String,
        /// Number of runs (default: campaign.runs of the scenario), at most 1000000 (the summary's
        /// exact percentiles keep 32 bytes per run).
        #[arg(long, short = 'n', value_name = "N")]
        runs: Option<usize>,
        /// Master seed (default: campaign.seed); runs are identical for a seed whatever the thread count.
        #[arg(long, value_name = "S")]
        seed: Option<u64>,
        /// Worker threads, 0 = one per core; at most 256 (each is an OS thread; more than the
        /// cores only adds switching, and tens of thousands take minutes to start).
        #[arg(long, value_name = "T", default_value_t = 0)]
        threads: usize,
        /// Controller (default: the scenario's).
        #[arg(long, short, value_name = "KIND", value_parser = parse_kind)]
        controller: Option<ControllerKind>,
        #[command(flatten)]
        run: RunArgs,
    },
}

fn parse_kind(s: &str) -> Result<ControllerKind, String> {
    s.parse()
}

fn load(scenario: &str) -> anyhow::Result<Scenario> {
    Scenario::resolve(scenario).map_err(|e| anyhow::anyhow!("scenario {scenario}: {e}"))
}

/// SIGINT and SIGTERM as flags: the campaign polls `stop` between runs, finishes the runs under
/// way, writes what completed and exits 130 (SIGINT) or 143 (SIGTERM); `fly`'s recorder polls it
/// after every row, so the flight stops after the current one with its trace and summary. A second signal while
/// stopping ends the process at once with the same status.
struct Signals {
    stop: Arc<AtomicBool>,
    terminated: Arc<AtomicBool>,
}

impl Signals {
    fn register() -> anyhow::Result<Self> {
        use signal_hook::consts::{SIGINT, SIGTERM};
        use signal_hook::flag;
        let stop = Arc::new(AtomicBool::new(false));
        let terminated = Arc::new(AtomicBool::new(false));
        let register = || -> std::io::Result<()> {
            // Registered first, so it sees the flag as it was before this signal set it.
            flag::register_conditional_shutdown(SIGINT, 130, Arc::clone(&stop))?;
            flag::register_conditional_shutdown(SIGTERM, 143, Arc::clone(&stop))?;
            flag::register(SIGINT, Arc::clone(&stop))?;
            flag::register(SIGTERM, Arc::clone(&stop))?;
            flag::register(SIGTERM, Arc::clone(&terminated))?;
            Ok(())
        };
        register().map_err(|e| anyhow::anyhow!("cannot install the signal handlers: {e}"))?;
        Ok(Self { stop, terminated })
    }

    /// 143 after SIGTERM, 130 after SIGINT (128 + the signal number, as shells report).
    fn exit_code(&self) -> ExitCode {
        if self.terminated.load(Ordering::Relaxed) {
            ExitCode::from(143)
        } else {
            ExitCode::from(130)
        }
    }
}

/// Standard output was closed by its reader (`aerobat list | head -1`): nothing more to say.
#[derive(Debug, thiserror::Error)]
#[error("standard output closed")]
struct StdoutClosed;

/// Writes `text` to standard output and flushes it. A closed pipe is [`StdoutClosed`] (the
/// command then ends quietly with status 0, as other Unix tools do); any other failure, e.g. a
/// full device, is an error.
fn emit(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(StdoutClosed.into()),
        Err(e) => Err(anyhow::anyhow!("cannot write to standard output: {e}")),
    }
}

/// Writes a line to standard error; a failure there has nowhere left to be reported.
fn warn(text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) if e.is::<StdoutClosed>() => ExitCode::SUCCESS,
        Err(e) => {
            warn(&format!("error: {e:#}"));
            ExitCode::from(1)
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Fly {
            scenario,
            controller,
            no_plots,
            replay,
            force,
            run,
        } => {
            let s = load(&scenario)?;
            let overrides = Overrides {
                controller,
                dt: run.dt,
                duration: run.duration,
            };
            // A bar on a terminal (indicatif draws nothing otherwise); `fly` reports progress
            // only for long flights.
            let bar = indicatif::ProgressBar::new(1000);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {msg} · {elapsed_precise} (eta {eta})",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            let ticker = bar.clone();
            let signals = Signals::register()?;
            let options = commands::FlyOptions {
                plots: !no_plots,
                replay,
                force,
                stop: Some(Arc::clone(&signals.stop)),
                progress: Some(Box::new(move |t: f64, duration: f64| {
                    ticker.set_position((1000.0 * t / duration).clamp(0.0, 1000.0) as u64);
                    ticker.set_message(format!("t = {t:.1} of {duration} s"));
                })),
            };
            let result = commands::fly(s, overrides, run.out.as_deref(), options);
            bar.finish_and_clear();
            let flight = result.map_err(|e| anyhow::anyhow!("{scenario}: {e}"))?;
            let names: Vec<String> = flight
                .files
                .iter()
                .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().into_owned()))
                .collect();
            let printed = emit(&format!(
                "{}  wrote           {}/{{{}}}\n",
                flight.summary.human(),
                flight.dir.display(),
                names.join(", ")
            ));
            if let Err(e) = printed
                && !e.is::<StdoutClosed>()
            {
                return Err(e);
            }
            if flight.summary.interrupted {
                warn(&format!(
                    "interrupted at t = {} s; the trace so far is in {} and summary.json says \"interrupted\"",
                    flight.summary.t_end,
                    flight.dir.join("trace.csv").display()
                ));
                return Ok(signals.exit_code());
            }
            if let Some(f) = &flight.summary.failure {
                warn(&format!(
                    "error: the flight failed at t = {} s: {}; the trace up to that instant is in {}",
                    f.stage_t
                        .or(f.t)
                        .map_or("?".to_string(), |t| format!("{t}")),
                    f.cause,
                    flight.dir.join("trace.csv").display()
                ));
                return Ok(ExitCode::from(3));
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::List => {
            emit(&commands::list())?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Show { scenario } => match builtin(&scenario) {
            Some(b) => {
                emit(b.toml)?;
                Ok(ExitCode::SUCCESS)
            }
            None => Err(anyhow::anyhow!(
                "`{scenario}` is not a built-in scenario (see `aerobat list`)"
            )),
        },
        Command::Compare {
            scenario,
            controllers,
            replay,
            run,
        } => {
            let s = load(&scenario)?;
            let overrides = Overrides {
                controller: None,
                dt: run.dt,
                duration: run.duration,
            };
            // By default every kind whose options the scenario's [controller] table fits (an
            // integral pole count or an estimator exists only for some laws); the others are
            // named on stderr. Kinds asked for by name must all fit.
            let kinds = controllers.unwrap_or_else(|| {
                ControllerKind::ALL
                    .iter()
                    .copied()
                    .filter(|&kind| match s.controller.check_options(kind) {
                        Ok(()) => true,
                        Err(e) => {
                            warn(&format!(
                                "compare: skipping {}: controller.{}: {}",
                                kind.name(),
                                e.key,
                                e.source
                            ));
                            false
                        }
                    })
                    .collect()
            });
            let c = commands::compare(s, &kinds, overrides, run.out.as_deref(), replay)
                .map_err(|e| anyhow::anyhow!("{scenario}: {e}"))?;
            emit(&format!(
                "{}wrote {}/{{compare.csv, compare.md, compare.svg,{} <controller>/…}}\n",
                aerobat::output::compare_text(&c.rows),
                c.dir.display(),
                if replay { " replay.html," } else { "" }
            ))?;
            if c.rows.iter().all(|r| r.status != "completed") {
                warn(&format!(
                    "error: every flight failed ({} controllers); see compare.csv in {}",
                    c.rows.len(),
                    c.dir.display()
                ));
                return Ok(ExitCode::from(3));
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Campaign {
            scenario,
            runs,
            seed,
            threads,
            controller,
            run,
        } => {
            let s = load(&scenario)?;
            let total = runs.unwrap_or(s.campaign.runs) as u64;
            let bar = indicatif::ProgressBar::new(total);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} runs · {elapsed_precise} (eta {eta})",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            let progress = |done: usize, _total: usize| bar.set_position(done as u64);
            let overrides = Overrides {
                controller,
                dt: run.dt,
                duration: run.duration,
            };
            let signals = Signals::register()?;
            let options = CampaignOptions {
                runs,
                seed,
                threads,
                stop: Some(Arc::clone(&signals.stop)),
            };
            let result =
                commands::campaign(s, overrides, options, run.out.as_deref(), Some(&progress));
            bar.finish_and_clear();
            let (summary, dir) = result.map_err(|e| anyhow::anyhow!("{scenario}: {e}"))?;
            let printed = emit(&format!(
                "{}  wrote           {}/{{runs.csv, campaign.json}}\n",
                summary.human(),
                dir.display()
            ));
            if summary.interrupted {
                warn(&format!(
                    "interrupted after {} of {} runs; runs.csv and campaign.json hold those",
                    summary.runs, summary.runs_requested
                ));
                return Ok(signals.exit_code());
            }
            printed?;
            if summary.completed == 0 {
                warn(&format!(
                    "error: every run failed ({} runs); see runs.csv in {}",
                    summary.runs,
                    dir.display()
                ));
                return Ok(ExitCode::from(3));
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}
