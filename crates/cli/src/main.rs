//! `rotorlab` — model-based design of multirotors from the command line.
//!
//! Subcommands: `simulate`, `plot`, `check`, `vehicle show|list`, `bench`,
//! `linearize`, `design lqr|dlqr|lqi|place|dyninv`, `analyze`, `tune`, `campaign`,
//! `signal`, `identify freq|tf|step|stand|pendulum`, `serve`.
//! Every error is one line on stderr and a non-zero exit status.
#![deny(missing_docs)]

mod analyze_plots;
mod analyze_report;
mod cli_util;
mod cmd_analyze;
mod cmd_bench;
mod cmd_campaign;
mod cmd_check;
mod cmd_design;
mod cmd_design_dyninv;
mod cmd_discretize;
mod cmd_groundstation;
mod cmd_identify;
mod cmd_identify_acah;
mod cmd_identify_phys;
mod cmd_identify_ss;
mod cmd_linearize;
mod cmd_plot;
mod cmd_serve;
mod cmd_serve_mavlink;
mod cmd_serve_px4;
mod cmd_signal;
mod cmd_simulate;
mod cmd_tune;
mod cmd_vehicle;
mod design_print;
mod fmt_lti;
mod gains_io;
mod identify_plots;
mod identify_record;
mod json_out;
mod model_io;
mod run_output;
mod weights;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// rotorlab: stand data and flight logs → models → controllers → simulation → reports.
#[derive(Debug, Parser)]
#[command(name = "rotorlab", version, about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario file; writes DIR/log.csv and DIR/summary.json (and with --ulog DIR/flight.ulg).
    Simulate {
        /// Scenario file (TOML), e.g. scenarios/iris-step.toml.
        scenario: PathBuf,
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Also draw the figures into DIR (like `rotorlab plot DIR`).
        #[arg(long)]
        plot: bool,
        /// Refuse to run when the log would be larger than this [MB].
        #[arg(long, default_value_t = rotorlab_sim::limits::DEFAULT_MAX_LOG_MB)]
        max_log_mb: f64,
        /// Print the summary (the contents of summary.json) as one JSON document on
        /// stdout instead of the step table.
        #[arg(long)]
        json: bool,
        /// Also write DIR/flight.ulg, the run as a PX4 ULog (PX4 topic names and
        /// units; opens in Flight Review, PlotJuggler, pyulog; see docs/ulog.md).
        #[arg(long)]
        ulog: bool,
    },
    /// Draw PNG and SVG figures of a run directory's log.csv into that directory.
    Plot {
        /// A directory written by `rotorlab simulate`.
        dir: PathBuf,
        /// Figure width \[px\].
        #[arg(long, default_value_t = 1200)]
        width: u32,
        /// Figure height \[px\].
        #[arg(long, default_value_t = 900)]
        height: u32,
    },
    /// Validate vehicle, scenario, model and gains files and report every problem found.
    Check {
        /// Files to check (vehicle, scenario, model or gains TOML; the kind is read from
        /// the `format` key when present, else detected).
        #[arg(required_unless_present = "params")]
        files: Vec<PathBuf>,
        /// Print the parameter reference (key, unit, range, default, PX4 parameter,
        /// source of every vehicle and gains parameter) as Markdown.
        #[arg(long)]
        params: bool,
        /// Report a scenario whose log would be larger than this [MB].
        #[arg(long, default_value_t = rotorlab_sim::limits::DEFAULT_MAX_LOG_MB)]
        max_log_mb: f64,
    },
    /// Vehicles: show one, or list the built-in ones.
    Vehicle {
        #[command(subcommand)]
        action: VehicleAction,
    },
    /// Linearise a vehicle about hover and write the model file.
    Linearize(cmd_linearize::LinearizeArgs),
    /// Design a controller (lqr, dlqr, lqi, place, dyninv) on a model file; write a gains file.
    Design {
        #[command(subcommand)]
        method: cmd_design::DesignCommand,
    },
    /// Analyse a model file: TF, zpk, poles, zeros, damping, margins, step info; plots.
    Analyze(cmd_analyze::AnalyzeArgs),
    /// Design the cascade's gains for a vehicle to crossover and phase-margin targets.
    Tune(cmd_tune::TuneArgs),
    /// Discretise a continuous model file (zoh, foh, tustin, matched).
    Discretize(cmd_discretize::DiscretizeArgs),
    /// Convert a discrete model file to continuous time (inverse ZOH).
    D2c(cmd_discretize::D2cArgs),
    /// Run a campaign (scenarios × vehicles × controllers × seeds, Monte Carlo
    /// dispersions) in parallel; writes DIR/runs.csv and DIR/campaign.json.
    /// `campaign merge --out DIR SHARD_DIR...` joins the outputs of `--shard i/n` runs.
    Campaign(cmd_campaign::CampaignArgs),
    /// Write a test input (sweep, doublet, 3211, step, prbs, multisine) as CSV.
    Signal {
        #[command(subcommand)]
        kind: cmd_signal::SignalCommand,
    },
    /// System identification: frequency responses, transfer functions with delay, step
    /// fits (CSV tables or PX4 flight logs), stand coefficients, pendulum inertias.
    Identify {
        #[command(subcommand)]
        what: cmd_identify::IdentifyCommand,
    },
    /// Serve a scenario's vehicle: as a MAVLink vehicle for a ground station
    /// (`--mavlink`), or as the physics of an autopilot's SITL (ArduPilot's JSON
    /// backend with `--ardupilot-json`, PX4's simulator MAVLink API with `--px4`);
    /// `--log DIR` keeps log.csv.
    Serve(cmd_serve::ServeArgs),
    /// Fly a vehicle over MAVLink as seed 001's ground station: the scenario's `trc`
    /// or `dynamic_inversion` outer loop on motion capture, through RC overrides, with
    /// the scenario's setpoints and injected sweeps; `--log DIR` keeps log.csv.
    Groundstation(cmd_groundstation::GroundstationArgs),
    /// Measure simulation throughput (steps per second) on this machine.
    Bench {
        /// Minimum measuring time per benchmark \[s\].
        #[arg(long, default_value_t = 2.0)]
        seconds: f64,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Debug, Subcommand)]
enum VehicleAction {
    /// Mass, hover rotor speeds, thrust-to-weight ratio, allocation matrix and its pseudo-inverse.
    Show {
        /// Built-in name (see `rotorlab vehicle list`) or path to a vehicle file.
        vehicle: String,
        /// Print one JSON document (docs/json-output.md) instead of text.
        #[arg(long)]
        json: bool,
    },
    /// The built-in vehicles.
    List,
}

fn run(cli: Cli) -> anyhow::Result<std::process::ExitCode> {
    match cli.command {
        Command::Simulate {
            scenario,
            out,
            plot,
            max_log_mb,
            json,
            ulog,
        } => cmd_simulate::run(&scenario, &out, plot, max_log_mb, json, ulog),
        Command::Plot { dir, width, height } => cmd_plot::run(&dir, width, height),
        Command::Check {
            files,
            max_log_mb,
            params,
        } => cmd_check::run(&files, max_log_mb, params),
        Command::Vehicle {
            action: VehicleAction::Show { vehicle, json },
        } => cmd_vehicle::show(&vehicle, json),
        Command::Vehicle {
            action: VehicleAction::List,
        } => cmd_vehicle::list(),
        Command::Bench { seconds, json } => cmd_bench::run(seconds, json),
        Command::Campaign(args) => {
            cmd_campaign::run(&args).map(|()| std::process::ExitCode::SUCCESS)
        }
        Command::Linearize(args) => cmd_linearize::run(&args),
        Command::Design { method } => cmd_design::run(&method),
        Command::Analyze(args) => cmd_analyze::run(&args),
        Command::Tune(args) => cmd_tune::run(&args),
        Command::Serve(args) => cmd_serve::run(&args),
        Command::Groundstation(args) => cmd_groundstation::run(&args),
        Command::Discretize(args) => cmd_discretize::run(&args),
        Command::D2c(args) => cmd_discretize::run_d2c(&args),
        Command::Signal { kind } => cmd_signal::run(&kind),
        Command::Identify { what } => cmd_identify::run(&what),
    }
}

fn main() -> std::process::ExitCode {
    // A closed stdout (`rotorlab ... | head`) ends the program quietly, as other CLI tools do.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let msg = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.contains("Broken pipe") {
            std::process::exit(141);
        }
        default_hook(info);
    }));
    // Usage errors as one line (`error: ...` plus the usage), like every other error;
    // --help and --version print as clap formats them.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            let text = e.render().to_string();
            let first: Vec<&str> = text
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            let first = first.join(" ");
            let usage = text
                .lines()
                .find_map(|l| l.trim().strip_prefix("Usage: "))
                .map(|u| format!(" (usage: {u}; see --help)"))
                .unwrap_or_default();
            eprintln!("{first}{usage}");
            return std::process::ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
