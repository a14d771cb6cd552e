//! The `aerobat` command line: fly a scenario (built-in or TOML file) and write its trace,
//! summary and plots; list and show the built-in scenarios; compare controllers; run Monte
//! Carlo campaigns. Argument parsing and printing only — the work is in `aerobat::commands`.
//!
//! Exit status: 0 on success, 1 when the scenario, an option or an output is invalid (nothing
//! half-done is written), 2 for a command-line usage error (clap), 3 when `fly` ran but the
//! flight failed (its trace up to the failure and its summary are written).

use std::path::PathBuf;
use std::process::ExitCode;

use aerobat::commands::{self, CampaignOptions};
use aerobat::run::Overrides;
use aerobat::scenario::{ControllerKind, Scenario, builtin};
use clap::{Parser, Subcommand};

/// Quadrotor tracking on SO(3) with the moving-frame controllers of Konz & Rudolph.
#[derive(Debug, Parser)]
#[command(name = "aerobat", version, about, long_about = None)]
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
    /// Fly a scenario and write trace.csv, summary.json and plots (path, error, attitude, rotors, margins).
    Fly {
        /// A built-in scenario name (see `aerobat list`) or a path to a .toml file.
        #[arg(default_value = "paper")]
        scenario: String,
        /// Controller: dynamic, quasi-static, or a baseline: lee, inertial, euler.
        #[arg(long, short, value_name = "KIND", value_parser = parse_kind)]
        controller: Option<ControllerKind>,
        /// Do not draw the SVG plots.
        #[arg(long)]
        no_plots: bool,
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
        /// Comma-separated controller kinds (default: every kind `aerobat list` shows).
        #[arg(long, value_name = "A,B,...", value_delimiter = ',', value_parser = parse_kind)]
        controllers: Option<Vec<ControllerKind>>,
        #[command(flatten)]
        run: RunArgs,
    },
    /// Monte Carlo over the perturbations of the scenario's [campaign] table.
    Campaign {
        /// A built-in scenario name or a path to a .toml file.
        scenario: String,
        /// Number of runs (default: campaign.runs of the scenario).
        #[arg(long, short = 'n', value_name = "N")]
        runs: Option<usize>,
        /// Master seed (default: campaign.seed); runs are identical for a seed whatever the thread count.
        #[arg(long, value_name = "S")]
        seed: Option<u64>,
        /// Worker threads (0 = one per core).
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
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
            run,
        } => {
            let s = load(&scenario)?;
            let overrides = Overrides {
                controller,
                dt: run.dt,
                duration: run.duration,
            };
            let flight = commands::fly(s, overrides, run.out.as_deref(), !no_plots)
                .map_err(|e| anyhow::anyhow!("{scenario}: {e}"))?;
            print!("{}", flight.summary.human());
            let names: Vec<String> = flight
                .files
                .iter()
                .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().into_owned()))
                .collect();
            println!(
                "  wrote           {}/{{{}}}",
                flight.dir.display(),
                names.join(", ")
            );
            if let Some(f) = &flight.summary.failure {
                eprintln!(
                    "error: the flight failed at t = {} s: {}; the trace up to that instant is in {}",
                    f.stage_t
                        .or(f.t)
                        .map_or("?".to_string(), |t| format!("{t}")),
                    f.cause,
                    flight.dir.join("trace.csv").display()
                );
                return Ok(ExitCode::from(3));
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::List => {
            print!("{}", commands::list());
            Ok(ExitCode::SUCCESS)
        }
        Command::Show { scenario } => match builtin(&scenario) {
            Some(b) => {
                print!("{}", b.toml);
                Ok(ExitCode::SUCCESS)
            }
            None => Err(anyhow::anyhow!(
                "`{scenario}` is not a built-in scenario (see `aerobat list`)"
            )),
        },
        Command::Compare {
            scenario,
            controllers,
            run,
        } => {
            let s = load(&scenario)?;
            let overrides = Overrides {
                controller: None,
                dt: run.dt,
                duration: run.duration,
            };
            let kinds = controllers.unwrap_or_else(|| ControllerKind::ALL.to_vec());
            let c = commands::compare(s, &kinds, overrides, run.out.as_deref())
                .map_err(|e| anyhow::anyhow!("{scenario}: {e}"))?;
            print!("{}", aerobat::output::compare_text(&c.rows));
            println!(
                "wrote {}/{{compare.csv, compare.md, compare.svg, <controller>/…}}",
                c.dir.display()
            );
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
            let options = CampaignOptions {
                runs,
                seed,
                threads,
            };
            let result =
                commands::campaign(s, overrides, options, run.out.as_deref(), Some(&progress));
            bar.finish_and_clear();
            let (summary, _, dir) = result.map_err(|e| anyhow::anyhow!("{scenario}: {e}"))?;
            print!("{}", summary.human());
            println!(
                "  wrote           {}/{{runs.csv, campaign.json}}",
                dir.display()
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}
