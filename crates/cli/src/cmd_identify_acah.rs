//! `rotorlab identify acah`: seed 001's structured longitudinal ACAH model (§3.2.1,
//! [`rotorlab_sysid::fit::fit_acah`]) from a record of the attitude command, the pitch
//! attitude and the forward speed.
//!
//! Both frequency responses (θ/θ_cmd and u/θ_cmd) are estimated as `identify freq` does;
//! the fit runs over the θ response's coherent band; the parameters are printed with
//! their Cramér–Rao bounds and insensitivities (CR% > 20 or I% > 10 flagged, Tischler &
//! Remple ch. 12) and written to DIR/acah.csv; the model (states `u, θ, x₂, x₃`, the
//! input delay τ) to DIR/model.toml.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use nalgebra::DMatrix;
use rotorlab_lti::{Domain, Model, ModelFile, StateSpace, write_model_file};
use rotorlab_sysid::fit::{ACAH_NAMES, AcahLongitudinal, FitData, LmOptions, fit_acah};
use rotorlab_sysid::log_check::coherent_octave;

use crate::cli_util::write_text_atomic;
use crate::cmd_identify::{FreqArgs, estimate, print_band};
use crate::identify_record::strip_log;

/// `identify acah` flags.
#[derive(Debug, clap::Args)]
pub struct AcahArgs {
    /// The record (`--input` the attitude command θ_cmd, `--output` the pitch attitude θ
    /// in rad) and the frequency-response options.
    #[command(flatten)]
    pub freq: FreqArgs,
    /// The forward-speed column u (the unit of `--g` per second).
    #[arg(long)]
    pub speed: String,
    /// Gravity in the unit of u per second² (9.80665 for m/s; seed 001's model: 32.513
    /// ft/s²).
    #[arg(long, default_value_t = 9.80665)]
    pub g: f64,
    /// Largest input delay τ \[s\].
    #[arg(long, default_value_t = 0.5)]
    pub delay_max: f64,
    /// Starting values: X_u,K_D,K_P,K_I,K_D_in,K_P_in,K_I_in,tau_s (default: seed 001's
    /// identified IRIS+, Table 3.1 / models/iris-plus-long.toml).
    #[arg(long, value_name = "V1,...,V8")]
    pub start: Option<String>,
    /// Model name in model.toml.
    #[arg(long, default_value = "acah")]
    pub name: String,
}

/// Seed 001's identified longitudinal model (Table 3.1, `models/iris-plus-long.toml`).
const SEED001_START: [f64; 8] = [
    -0.1081, 6.88, 10.931, 1.235, 0.0053854, 0.0069518, 0.001443, 0.175,
];

/// Run `rotorlab identify acah`.
pub fn run(a: &AcahArgs) -> anyhow::Result<ExitCode> {
    if !(a.g.is_finite() && a.g > 0.0) {
        bail!("--g: must be a positive number, found {}", a.g);
    }
    if !(a.delay_max.is_finite() && a.delay_max > 0.0) {
        bail!(
            "--delay-max: must be a positive number of seconds, found {}",
            a.delay_max
        );
    }
    crate::cli_util::parse_name(&a.name).map_err(|e| anyhow::anyhow!("--name: {e}"))?;
    let start = match &a.start {
        None => SEED001_START.to_vec(),
        Some(text) => {
            let v: Vec<f64> = text
                .split(',')
                .map(|x| x.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| anyhow::anyhow!("--start: `{text}` is not eight numbers"))?;
            if v.len() != 8 || v.iter().any(|x| !x.is_finite()) {
                bail!(
                    "--start: `{text}` must be eight finite numbers ({})",
                    ACAH_NAMES.join(",")
                );
            }
            v
        }
    };
    let (rec, theta) = estimate(&a.freq)?;
    let mut u_args = a.freq.clone();
    u_args.record.output = a.speed.clone();
    let (_, u) = estimate(&u_args)?;
    let (lo, hi) = coherent_octave(&theta)
        .map_err(|e| anyhow::anyhow!("{}: {}", rec.source, strip_log(&e)))?;
    print_band(&theta);
    let fit_data = |est, what: &str| {
        FitData::from_estimate(est, lo, hi)
            .map_err(|e| anyhow::anyhow!("{}: {what}: {e}", rec.source))
    };
    let (dt, du) = (fit_data(&theta, "θ/θ_cmd")?, fit_data(&u, "u/θ_cmd")?);
    let start = AcahLongitudinal::from_vec(a.g, &start);
    let fit = fit_acah(&dt, &du, &start, a.delay_max, LmOptions::default())
        .map_err(|e| anyhow::anyhow!("{}: {e}", rec.source))?;
    let values = fit.model.to_vec();
    let mut csv = String::from("name,value,cramer_rao,cr_percent,insensitivity_percent,suspect\n");
    println!("parameter        value      CR%      I%");
    for (j, name) in ACAH_NAMES.iter().enumerate() {
        let flag = if fit.suspect[j] { "  suspect" } else { "" };
        println!(
            "{name:8} {:>12.6} {:>8.2} {:>7.2}{flag}",
            values[j], fit.cr_percent[j], fit.insensitivity_percent[j]
        );
        let _ = writeln!(
            csv,
            "{name},{},{},{},{},{}",
            values[j],
            fit.cramer_rao[j],
            fit.cr_percent[j],
            fit.insensitivity_percent[j],
            u8::from(fit.suspect[j])
        );
    }
    println!(
        "J = {:.2} (θ/θ_cmd {:.2}, u/θ_cmd {:.2}; J ≤ 100 is a good fit, Tischler & Remple), {} iterations",
        fit.cost, fit.cost_theta, fit.cost_u, fit.iterations
    );
    rotorlab_data::output::prepare_dir(&a.freq.out)?;
    let path = a.freq.out.join("acah.csv");
    write_text_atomic(&path, &csv)?;
    eprintln!("wrote {}", path.display());
    // Outputs θ and u of the states [u, θ, x₂, x₃].
    let (am, bm) = fit.model.matrices();
    let c = DMatrix::from_row_slice(2, 4, &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let sys = StateSpace::new(am, bm, c, DMatrix::zeros(2, 1), Domain::Continuous)?
        .with_input_delays(vec![fit.model.tau_s])?
        .with_input_labels(vec![crate::cmd_identify::label(&a.freq.record.input)])?
        .with_output_labels(vec![
            crate::cmd_identify::label(&a.freq.record.output),
            crate::cmd_identify::label(&a.speed),
        ])?;
    let mut file = ModelFile::new(Model::Ss(sys));
    file.name = Some(a.name.clone());
    file.sources = vec![format!(
        "rotorlab identify acah {} (seed 001 §3.2.1 structure; {lo:.3}–{hi:.3} rad/s; J = {:.2})",
        rec.source, fit.cost
    )];
    let path: PathBuf = a.freq.out.join("model.toml");
    write_text_atomic(&path, &write_model_file(&file)?)?;
    eprintln!("wrote {}", path.display());
    Ok(ExitCode::SUCCESS)
}
