//! `rotorlab signal sweep|doublet|3211|step|prbs|multisine [params] --dt S --duration S
//! --out FILE.csv`: a test input from [`rotorlab_sysid::signal`] as a two-column CSV
//! (`t_s` and the signal's name), written atomically.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use rotorlab_sysid::SysidError;
use rotorlab_sysid::signal::{
    Multisine, Prbs, Pulse, PulseShape, Signal, SweepParams, TischlerSweep,
};

use crate::cli_util::{check_out, write_text_atomic};

/// Flags every signal takes.
#[derive(Debug, clap::Args)]
pub struct Common {
    /// Sample time \[s\].
    #[arg(long, allow_negative_numbers = true)]
    pub dt: f64,
    /// Length of the signal \[s\] (for the sweep, its record length T_rec).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: f64,
    /// Amplitude A (unit of the channel it drives).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub amplitude: f64,
    /// Column name of the signal (default: the kind, `pulse_3211` for 3211).
    #[arg(long, value_parser = crate::cli_util::parse_name)]
    pub name: Option<String>,
    /// Output CSV file (columns `t_s` and the signal), written atomically.
    #[arg(long)]
    pub out: PathBuf,
}

/// Flags of a step, doublet or 3-2-1-1.
#[derive(Debug, clap::Args)]
pub struct PulseArgs {
    /// Pulse width Δt \[s\] (the unit of a 3-2-1-1; ignored by the step but checked).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub width: f64,
    /// Start time t₀ \[s\].
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub start: f64,
    #[command(flatten)]
    pub common: Common,
}

/// The kinds of `rotorlab signal`.
#[derive(Debug, clap::Subcommand)]
pub enum SignalCommand {
    /// Tischler frequency sweep (seed 001 §3.3): δ = A(t) sin θ(t), exponential frequency
    /// law with C₁ = 4, C₂ = 0.0187, linear fade-in.
    Sweep {
        /// Lowest frequency ω_min \[rad/s\].
        #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
        omega_min: f64,
        /// Highest frequency ω_max \[rad/s\].
        #[arg(long, default_value_t = 12.0, allow_negative_numbers = true)]
        omega_max: f64,
        /// Length of the linear amplitude fade-in \[s\] (0: none).
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        fade_in: f64,
        #[command(flatten)]
        common: Common,
    },
    /// +A for Δt then −A for Δt, from t₀.
    Doublet(PulseArgs),
    /// 3-2-1-1: +A 3Δt, −A 2Δt, +A Δt, −A Δt, from t₀.
    #[command(name = "3211")]
    ThreeTwoOneOne(PulseArgs),
    /// +A from t₀ on (seed 000 §VI).
    Step(PulseArgs),
    /// Maximal-length pseudo-random binary sequence, ±A held for the clock period.
    Prbs {
        /// Register length n (2–24); period (2ⁿ − 1) clocks.
        #[arg(long, default_value_t = 9)]
        bits: u32,
        /// Clock period \[s\].
        #[arg(long, allow_negative_numbers = true)]
        clock: f64,
        #[command(flatten)]
        common: Common,
    },
    /// Schroeder-phased multisine: harmonics k_min…k_max of 1/T, each of amplitude A,
    /// phases −πj(j−1)/N.
    Multisine {
        /// Period T \[s\] (default: --duration).
        #[arg(long, allow_negative_numbers = true)]
        period: Option<f64>,
        /// Lowest harmonic k_min (≥ 1).
        #[arg(long, default_value_t = 1)]
        k_min: usize,
        /// Highest harmonic k_max.
        #[arg(long, default_value_t = 30)]
        k_max: usize,
        #[command(flatten)]
        common: Common,
    },
}

/// A sysid error whose field is one of `map`'s names, told with the flag instead.
fn flag_error(e: SysidError, map: &[(&str, &str)]) -> anyhow::Error {
    if let SysidError::Invalid { field, message } = &e
        && let Some((_, flag)) = map.iter().find(|(f, _)| f == field)
    {
        return anyhow::anyhow!("{flag}: {message}");
    }
    anyhow::anyhow!("{e}")
}

const COMMON_FLAGS: &[(&str, &str)] = &[
    ("dt_s", "--dt"),
    ("duration_s", "--duration"),
    ("t_rec_s", "--duration"),
    ("amplitude", "--amplitude"),
];

fn positive(flag: &str, v: f64) -> anyhow::Result<()> {
    if !(v.is_finite() && v > 0.0) {
        bail!("{flag}: must be finite and > 0, found {v}");
    }
    Ok(())
}

fn check_common(c: &Common) -> anyhow::Result<()> {
    positive("--dt", c.dt)?;
    positive("--duration", c.duration)?;
    if c.dt > c.duration {
        bail!(
            "--dt: {} s is longer than --duration {} s",
            c.dt,
            c.duration
        );
    }
    if !c.amplitude.is_finite() {
        bail!("--amplitude: must be finite, found {}", c.amplitude);
    }
    check_out(Some(&c.out))
}

fn pulse(shape: PulseShape, a: &PulseArgs) -> anyhow::Result<Signal> {
    check_common(&a.common)?;
    let map = [("width_s", "--width"), ("start_s", "--start")];
    let p = Pulse::new(shape, a.common.amplitude, a.width, a.start)
        .map_err(|e| flag_error(e, &[map.as_slice(), COMMON_FLAGS].concat()))?;
    p.generate(a.common.duration, a.common.dt)
        .map_err(|e| flag_error(e, COMMON_FLAGS))
}

/// Run `rotorlab signal`.
pub fn run(cmd: &SignalCommand) -> anyhow::Result<ExitCode> {
    let (signal, common, kind) = match cmd {
        SignalCommand::Sweep {
            omega_min,
            omega_max,
            fade_in,
            common,
        } => {
            check_common(common)?;
            let p = SweepParams {
                omega_min_rad_s: *omega_min,
                omega_max_rad_s: *omega_max,
                t_rec_s: common.duration,
                t_fade_s: *fade_in,
                amplitude: common.amplitude,
                ..SweepParams::default()
            };
            let map = [
                ("omega_min_rad_s", "--omega-min"),
                ("omega_max_rad_s", "--omega-max"),
                ("t_fade_s", "--fade-in"),
            ];
            let all = [map.as_slice(), COMMON_FLAGS].concat();
            let s = TischlerSweep::new(p).map_err(|e| flag_error(e, &all))?;
            (
                s.generate(common.dt).map_err(|e| flag_error(e, &all))?,
                common,
                "sweep",
            )
        }
        SignalCommand::Doublet(a) => (pulse(PulseShape::Doublet, a)?, &a.common, "doublet"),
        SignalCommand::ThreeTwoOneOne(a) => (
            pulse(PulseShape::ThreeTwoOneOne, a)?,
            &a.common,
            "pulse_3211",
        ),
        SignalCommand::Step(a) => (pulse(PulseShape::Step, a)?, &a.common, "step"),
        SignalCommand::Prbs {
            bits,
            clock,
            common,
        } => {
            check_common(common)?;
            let map = [("clock_period_s", "--clock"), ("register_len", "--bits")];
            let all = [map.as_slice(), COMMON_FLAGS].concat();
            let p = Prbs::new(*bits, *clock, common.amplitude).map_err(|e| flag_error(e, &all))?;
            let s = p
                .generate(common.duration, common.dt)
                .map_err(|e| flag_error(e, &all))?;
            (s, common, "prbs")
        }
        SignalCommand::Multisine {
            period,
            k_min,
            k_max,
            common,
        } => {
            check_common(common)?;
            let map = [
                ("period_s", "--period"),
                ("k_min", "--k-min"),
                ("phases_rad", "--k-max"),
            ];
            let all = [map.as_slice(), COMMON_FLAGS].concat();
            let m = Multisine::schroeder(
                period.unwrap_or(common.duration),
                *k_min,
                *k_max,
                common.amplitude,
            )
            .map_err(|e| flag_error(e, &all))?;
            let s = m
                .generate(common.duration, common.dt)
                .map_err(|e| flag_error(e, &all))?;
            (s, common, "multisine")
        }
    };
    let name = common.name.as_deref().unwrap_or(kind);
    if name == "t_s" {
        bail!("--name: `t_s` is the time column");
    }
    let table = signal.to_table(name, "")?;
    write_text_atomic(&common.out, &table.to_csv_string())?;
    eprintln!(
        "wrote {} ({} samples, {name}: RMS {:.4}, crest factor {:.3})",
        common.out.display(),
        signal.len(),
        signal.rms(),
        signal.crest_factor()
    );
    Ok(ExitCode::SUCCESS)
}
