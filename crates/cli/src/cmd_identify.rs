//! `rotorlab identify freq|tf|step|stand|pendulum|n4sid|pem`: frequency responses, transfer
//! functions with delay, step fits, stand coefficients and pendulum inertias (the work is
//! [`rotorlab_sysid`]; this module reads, prints and writes).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::bail;
use rotorlab_lti::write_model_file;
use rotorlab_sysid::fit::{FitData, TfFitOptions, fit_tf};
use rotorlab_sysid::freq::{FrfEstimate, FrfOptions, Segment, estimate_frf};
use rotorlab_sysid::log_check::coherent_octave;

use crate::cli_util::write_text_atomic;
use crate::identify_plots;
use crate::identify_record::{Band, Record, RecordArgs, load, strip_log};

/// Frequency-domain flags of `identify freq` and `identify tf`.
#[derive(Debug, Clone, clap::Args)]
pub struct FreqArgs {
    #[command(flatten)]
    pub record: RecordArgs,
    /// Lowest frequency \[rad/s\] (default: four periods in the record or flight segment).
    #[arg(long, allow_negative_numbers = true)]
    pub omega_min: Option<f64>,
    /// Highest frequency \[rad/s\] (default: 20, or a fifth of the Nyquist frequency π/dt when lower).
    #[arg(long, allow_negative_numbers = true)]
    pub omega_max: Option<f64>,
    /// Window lengths \[s\], comma-separated (default: five from T/2 down to T/18).
    #[arg(long)]
    pub windows: Option<String>,
    /// Number of log-spaced frequencies.
    #[arg(long, default_value_t = 60)]
    pub points: usize,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// The kinds of `rotorlab identify`.
#[derive(Debug, clap::Subcommand)]
pub enum IdentifyCommand {
    /// Composite frequency response with coherence (seed 001 §3.5); writes DIR/frf.csv and
    /// DIR/bode.png|svg, prints the usable band.
    Freq(FreqArgs),
    /// Frequency response, then a transfer function with delay fitted by Tischler's cost J;
    /// writes DIR/model.toml, DIR/frf.csv and DIR/fit.png|svg.
    Tf {
        #[command(flatten)]
        freq: FreqArgs,
        /// Numerator degree m.
        #[arg(long)]
        num: usize,
        /// Denominator degree n (≥ m, ≥ 1).
        #[arg(long)]
        den: usize,
        /// Largest delay τ_max \[s\].
        #[arg(long, default_value_t = 0.2, allow_negative_numbers = true)]
        delay_max: f64,
        /// Model name in model.toml.
        #[arg(long, default_value = "identified")]
        name: String,
    },
    /// Transfer function with delay fitted to a step (or any) response in the time domain
    /// (seed 000 §VI); writes DIR/model.toml and DIR/step.png|svg.
    Step(crate::cmd_identify_phys::StepArgs),
    /// Thrust and torque coefficients from a stand table (seed 002 eq. 3.1, Table 3.1).
    Stand(crate::cmd_identify_phys::StandArgs),
    /// Moment of inertia from a bifilar or trifilar pendulum (seed 002 eq. 3.3, 3.6).
    Pendulum(crate::cmd_identify_phys::PendulumArgs),
    /// Subspace identification (N4SID) of a discrete state-space model; writes
    /// DIR/model.toml, prints the singular values, stability and fit.
    N4sid(crate::cmd_identify_ss::N4sidArgs),
    /// Prediction-error identification (seed 004 §3, eq. 8–9) of the free entries of a
    /// given state-space structure; writes DIR/model.toml, prints the estimates with
    /// their standard deviations.
    Pem(crate::cmd_identify_ss::PemArgs),
    /// Seed 001's structured attitude-command/attitude-hold longitudinal model (§3.2.1)
    /// fitted to the θ/θ_cmd and u/θ_cmd responses by Tischler's J, with Cramér–Rao
    /// bounds and insensitivities; writes DIR/model.toml and DIR/acah.csv.
    Acah(crate::cmd_identify_acah::AcahArgs),
}

/// Run `rotorlab identify`.
pub fn run(cmd: &IdentifyCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        IdentifyCommand::Freq(a) => run_freq(a),
        IdentifyCommand::Acah(a) => crate::cmd_identify_acah::run(a),
        IdentifyCommand::Tf {
            freq,
            num,
            den,
            delay_max,
            name,
        } => run_tf(freq, *num, *den, *delay_max, name),
        IdentifyCommand::Step(a) => crate::cmd_identify_phys::run_step(a),
        IdentifyCommand::Stand(a) => crate::cmd_identify_phys::run_stand(a),
        IdentifyCommand::Pendulum(a) => crate::cmd_identify_phys::run_pendulum(a),
        IdentifyCommand::N4sid(a) => crate::cmd_identify_ss::run_n4sid(a),
        IdentifyCommand::Pem(a) => crate::cmd_identify_ss::run_pem(a),
    }
}

fn band(a: &FreqArgs) -> Band {
    Band {
        min: a.omega_min,
        max: a.omega_max,
    }
}

/// Refuse, before any work, an `--out` that exists and is not a directory (a file, a
/// symbolic link); an absent one is created only when there is something to write.
pub fn check_out_dir(dir: &Path) -> anyhow::Result<()> {
    match std::fs::symlink_metadata(dir) {
        Ok(m) if m.file_type().is_dir() => Ok(()),
        Ok(_) => bail!("--out: {} exists and is not a directory", dir.display()),
        Err(_) => Ok(()),
    }
}

/// Load, check and estimate; for a flight log the estimate must hold a coherent octave.
pub(crate) fn estimate(a: &FreqArgs) -> anyhow::Result<(Record, FrfEstimate)> {
    check_out_dir(&a.out)?;
    if a.points < 2 {
        bail!("--points: at least 2, found {}", a.points);
    }
    let (rec, w_min, w_max) = load(&a.record, Some(band(a)))?;
    let mut opts = FrfOptions::for_record(rec.len_s())?;
    if let Some(w) = &a.windows {
        let list = crate::cli_util::parse_f64_list("--windows", w)?;
        if let Some(bad) = list.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
            bail!("--windows: every length must be finite and > 0, found {bad}");
        }
        if let Some(long) = list.iter().find(|w| **w > rec.len_s()) {
            bail!(
                "--windows: {long} s is longer than the record ({:.3} s)",
                rec.len_s()
            );
        }
        opts.windows_s = list;
    }
    opts.omega_min_rad_s = w_min;
    opts.omega_max_rad_s = w_max;
    opts.n_points = a.points;
    let seg = [Segment {
        input: &rec.input,
        output: &rec.output,
    }];
    let est =
        estimate_frf(&seg, rec.dt_s, &opts).map_err(|e| anyhow::anyhow!("{}: {e}", rec.source))?;
    eprintln!(
        "frequency response: {} points over {w_min:.3}–{w_max:.3} rad/s, windows {} s",
        est.omega_rad_s.len(),
        opts.windows_s
            .iter()
            .map(|w| format!("{w:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok((rec, est))
}

pub(crate) fn print_band(est: &FrfEstimate) {
    match est.usable_band_rad_s {
        Some((lo, hi)) => println!(
            "usable band: {lo:.4}–{hi:.4} rad/s ({:.2} octaves, γ² ≥ 0.6)",
            (hi / lo).log2()
        ),
        None => println!("usable band: none (no frequency reaches γ² ≥ 0.6)"),
    }
}

fn write_frf(dir: &Path, est: &FrfEstimate) -> anyhow::Result<()> {
    rotorlab_data::output::prepare_dir(dir)?;
    let path = dir.join("frf.csv");
    write_text_atomic(&path, &est.to_table()?.to_csv_string())?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

fn run_freq(a: &FreqArgs) -> anyhow::Result<ExitCode> {
    let (rec, est) = estimate(a)?;
    if rec.from_log {
        coherent_octave(&est).map_err(|e| anyhow::anyhow!("{}: {}", rec.source, strip_log(&e)))?;
    }
    print_band(&est);
    write_frf(&a.out, &est)?;
    let title = format!("{} → {} ({})", a.record.input, a.record.output, rec.source);
    for f in identify_plots::bode(&a.out.join("bode"), &title, &est, None)? {
        eprintln!("wrote {}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// A model-file label from a column or `topic.field` (characters outside `[A-Za-z0-9_]`
/// become `_`).
pub fn label(s: &str) -> String {
    let l: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    l.trim_matches('_').to_string()
}

fn run_tf(
    a: &FreqArgs,
    num: usize,
    den: usize,
    delay_max: f64,
    name: &str,
) -> anyhow::Result<ExitCode> {
    if den == 0 || num > den {
        bail!("--num/--den: need 1 ≤ den and num ≤ den, found num {num}, den {den}");
    }
    if !(delay_max.is_finite() && delay_max >= 0.0) {
        bail!("--delay-max: must be finite and ≥ 0, found {delay_max}");
    }
    crate::cli_util::parse_name(name).map_err(|e| anyhow::anyhow!("--name: {e}"))?;
    let (rec, est) = estimate(a)?;
    let (lo, hi) =
        coherent_octave(&est).map_err(|e| anyhow::anyhow!("{}: {}", rec.source, strip_log(&e)))?;
    print_band(&est);
    let data =
        FitData::from_estimate(&est, lo, hi).map_err(|e| anyhow::anyhow!("{}: {e}", rec.source))?;
    let opts = TfFitOptions {
        num_degree: num,
        den_degree: den,
        tau_max_s: delay_max,
        ..TfFitOptions::default()
    };
    let fit = fit_tf(&data, &opts).map_err(|e| anyhow::anyhow!("{}: {e}", rec.source))?;
    let tf = &fit.tf;
    println!(
        "transfer function: {}",
        crate::fmt_lti::tf_line(tf.num(), tf.den(), tf.delay_s(), tf.domain(), 6)
    );
    println!(
        "J = {:.3} over {} frequencies ({})",
        fit.cost_j,
        fit.n_omega,
        if fit.is_good() {
            "good: J ≤ 100"
        } else {
            "poor: J > 100"
        }
    );
    write_frf(&a.out, &est)?;
    let source = format!(
        "{}: {} → {}, identified by rotorlab identify tf over {lo:.4}–{hi:.4} rad/s",
        rec.source, a.record.input, a.record.output
    );
    let file = fit.to_model_file(
        name,
        &label(&a.record.input),
        &label(&a.record.output),
        &source,
    );
    let path = a.out.join("model.toml");
    write_text_atomic(&path, &write_model_file(&file)?)?;
    eprintln!("wrote {}", path.display());
    let title = format!(
        "{} → {} ({}), J = {:.2}",
        a.record.input, a.record.output, rec.source, fit.cost_j
    );
    for f in identify_plots::bode(&a.out.join("fit"), &title, &est, Some(&fit.tf))? {
        eprintln!("wrote {}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}
