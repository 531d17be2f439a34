//! `rotorlab identify step|stand|pendulum`: a time-domain fit of a transfer function with
//! delay (seed 000 §VI), rotor coefficients from a stand table (seed 002 eq. 3.1, Table
//! 3.1) as a `[rotor_defaults]` fragment, and pendulum inertias (seed 002 eqs. 3.3, 3.6).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use rotorlab_lti::write_model_file;
use rotorlab_sysid::fit::{TimeFitOptions, fit_tf_time};
use rotorlab_sysid::physical::{
    G0_M_S2, RowStatus, StandOptions, annulus_inertia, bifilar_inertia, period_from_count,
    stand_coefficients, stand_rows_from_table, support_inertia_seed002, trifilar_inertia,
};

use crate::cli_util::{check_out, write_text_atomic};
use crate::identify_record::{RecordArgs, load};

/// Flags of `rotorlab identify step`.
#[derive(Debug, clap::Args)]
pub struct StepArgs {
    #[command(flatten)]
    pub record: RecordArgs,
    /// Numerator degree m.
    #[arg(long, default_value_t = 0)]
    pub num: usize,
    /// Denominator degree n (≥ m, ≥ 1).
    #[arg(long, default_value_t = 2)]
    pub den: usize,
    /// Largest delay τ_max \[s\].
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub delay_max: f64,
    /// Model name in model.toml.
    #[arg(long, default_value = "identified")]
    pub name: String,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// Run `rotorlab identify step`.
pub fn run_step(a: &StepArgs) -> anyhow::Result<ExitCode> {
    if a.den == 0 || a.num > a.den {
        bail!(
            "--num/--den: need 1 ≤ den and num ≤ den, found num {}, den {}",
            a.num,
            a.den
        );
    }
    if !(a.delay_max.is_finite() && a.delay_max >= 0.0) {
        bail!("--delay-max: must be finite and ≥ 0, found {}", a.delay_max);
    }
    crate::cli_util::parse_name(&a.name).map_err(|e| anyhow::anyhow!("--name: {e}"))?;
    crate::cmd_identify::check_out_dir(&a.out)?;
    let (rec, _, _) = load(&a.record, None)?;
    let opts = TimeFitOptions {
        num_degree: a.num,
        den_degree: a.den,
        tau_max_s: a.delay_max,
        ..TimeFitOptions::default()
    };
    let fit = fit_tf_time(&rec.input, &rec.output, rec.dt_s, &opts)
        .map_err(|e| anyhow::anyhow!("{}: {e}", rec.source))?;
    let tf = &fit.tf;
    println!(
        "transfer function: {}",
        crate::fmt_lti::tf_line(tf.num(), tf.den(), tf.delay_s(), tf.domain(), 6)
    );
    println!(
        "VAF = {:.4}, RMS error {:.4e} over {} samples",
        fit.vaf,
        fit.rms_error,
        rec.input.len()
    );
    let sim = rotorlab_sysid::simulate_tf(tf, rec.dt_s, &rec.input)?;
    rotorlab_data::output::prepare_dir(&a.out)?;
    let source = format!(
        "{}: {} → {}, identified by rotorlab identify step",
        rec.source, a.record.input, a.record.output
    );
    let file = fit.to_model_file(
        &a.name,
        &crate::cmd_identify::label(&a.record.input),
        &crate::cmd_identify::label(&a.record.output),
        &source,
    );
    let path = a.out.join("model.toml");
    write_text_atomic(&path, &write_model_file(&file)?)?;
    eprintln!("wrote {}", path.display());
    let title = format!(
        "{} → {} ({}), VAF = {:.3}",
        a.record.input, a.record.output, rec.source, fit.vaf
    );
    for f in
        crate::identify_plots::time_fit(&a.out.join("step"), &title, &rec.t_s, &rec.output, &sim)?
    {
        eprintln!("wrote {}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Flags of `rotorlab identify stand`.
#[derive(Debug, clap::Args)]
pub struct StandArgs {
    /// Stand table (CSV), one row per operating point.
    pub table: PathBuf,
    /// Speed column \[rpm\].
    #[arg(long, default_value = "rpm")]
    pub rpm: String,
    /// Thrust column \[N\].
    #[arg(long, default_value = "thrust_n")]
    pub thrust: String,
    /// Torque column \[N m\].
    #[arg(long, default_value = "torque_n_m")]
    pub torque: String,
    /// Propeller diameter d \[m\].
    #[arg(long, allow_negative_numbers = true)]
    pub diameter: f64,
    /// Air density ρ \[kg/m³\].
    #[arg(long, default_value_t = 1.225, allow_negative_numbers = true)]
    pub rho: f64,
    /// Relative distance from the median beyond which a row is an outlier.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub outlier_tolerance: f64,
    /// Write the `[rotor_defaults]` fragment (TOML) here instead of only printing it.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn status(s: RowStatus) -> &'static str {
    match s {
        RowStatus::Used => "used",
        RowStatus::NoThrust => "no thrust",
        RowStatus::Saturated => "saturated",
        RowStatus::Outlier => "outlier",
    }
}

/// Run `rotorlab identify stand`.
pub fn run_stand(a: &StandArgs) -> anyhow::Result<ExitCode> {
    for (flag, v) in [
        ("--diameter", a.diameter),
        ("--rho", a.rho),
        ("--outlier-tolerance", a.outlier_tolerance),
    ] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{flag}: must be finite and > 0, found {v}");
        }
    }
    check_out(a.out.as_deref())?;
    let name = a.table.display().to_string();
    let table = rotorlab_data::csv::read(&a.table)?;
    let rows = stand_rows_from_table(&table, &a.rpm, &a.thrust, &a.torque)
        .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    let opts = StandOptions {
        rho_kg_m3: a.rho,
        diameter_m: a.diameter,
        outlier_tolerance: a.outlier_tolerance,
    };
    let fit = stand_coefficients(&rows, &opts).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    println!("row  line   rpm        C_T        C_Q        thrust     torque");
    for r in &fit.rows {
        let line = table
            .line_of_row(r.row)
            .map_or_else(|| "-".to_string(), |l| l.to_string());
        println!(
            "{:>3}  {line:>4}  {:>8.1}  {:>9.5}  {:>9.6}  {:<9}  {}",
            r.row,
            rows[r.row].rpm,
            r.c_t,
            r.c_q,
            status(r.thrust_status),
            status(r.torque_status)
        );
    }
    let used_t = fit
        .rows
        .iter()
        .filter(|r| r.thrust_status == RowStatus::Used)
        .count();
    let used_q = fit
        .rows
        .iter()
        .filter(|r| r.torque_status == RowStatus::Used)
        .count();
    println!(
        "C_T = {:.6}, C_Q = {:.7} (ρ = {} kg/m³, d = {} m; n in rev/s)",
        fit.c_t, fit.c_q, a.rho, a.diameter
    );
    println!(
        "k_T = {:.6e} N s²/rad², k_Q = {:.6e} N m s²/rad² ({used_t} rows for thrust, {used_q} for torque)",
        fit.k_t_n_s2_per_rad2, fit.k_q_n_m_s2_per_rad2
    );
    let mut toml = String::new();
    let src = format!(
        "rotor_defaults.thrust_coeff_n_per_rad2_s2, torque_coeff_nm_per_rad2_s2: rotorlab identify stand {name} (seed 002 eq. 3.1, k = F/ω² through the origin; {used_t} thrust rows, {used_q} torque rows; C_T = {:.6}, C_Q = {:.7} at ρ = {} kg/m³, d = {} m)",
        fit.c_t, fit.c_q, a.rho, a.diameter
    );
    let _ = writeln!(toml, "# Fragment of a vehicle file (rotorlab-vehicle-1).");
    let _ = writeln!(toml, "sources = [{}]", toml::Value::String(src));
    let _ = writeln!(toml, "\n[rotor_defaults]");
    let _ = writeln!(
        toml,
        "thrust_coeff_n_per_rad2_s2 = {:e}",
        fit.k_t_n_s2_per_rad2
    );
    let _ = writeln!(
        toml,
        "torque_coeff_nm_per_rad2_s2 = {:e}",
        fit.k_q_n_m_s2_per_rad2
    );
    match &a.out {
        Some(p) => {
            write_text_atomic(p, &toml)?;
            eprintln!("wrote {}", p.display());
        }
        None => print!("\n{toml}"),
    }
    Ok(ExitCode::SUCCESS)
}

/// Flags of `rotorlab identify pendulum`.
#[derive(Debug, clap::Args)]
pub struct PendulumArgs {
    /// Suspended mass m \[kg\] (vehicle and support).
    #[arg(long, allow_negative_numbers = true)]
    pub mass: f64,
    /// Rope distance D \[m\] (bifilar); with --trifilar, the radius R of the rope circle.
    #[arg(long, allow_negative_numbers = true)]
    pub distance: f64,
    /// Rope length L \[m\].
    #[arg(long, allow_negative_numbers = true)]
    pub length: f64,
    /// Period T \[s\].
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["time", "count"])]
    pub period: Option<f64>,
    /// Time t \[s\] of --count oscillations (T = t/N).
    #[arg(long, allow_negative_numbers = true, requires = "count")]
    pub time: Option<f64>,
    /// Number N of oscillations counted in --time.
    #[arg(long, allow_negative_numbers = true, requires = "time")]
    pub count: Option<f64>,
    /// Three ropes on a circle of radius --distance: I = m g R² T²/(4π² L).
    #[arg(long)]
    pub trifilar: bool,
    /// Gravity g \[m/s²\].
    #[arg(long, default_value_t = G0_M_S2, allow_negative_numbers = true)]
    pub g: f64,
    /// Support ring mass \[kg\], subtracted (seed 002 eq. 3.6).
    #[arg(long, allow_negative_numbers = true, requires = "support_d_out")]
    pub support_mass: Option<f64>,
    /// Support ring outer diameter \[m\].
    #[arg(long, allow_negative_numbers = true, requires = "support_mass")]
    pub support_d_out: Option<f64>,
    /// Support ring inner diameter \[m\].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub support_d_in: f64,
    /// Support form: `seed002` (m (r_out² − r_in²), the printed eq. 3.6 value) or
    /// `annulus` (m (r_out² + r_in²)/2).
    #[arg(long, default_value = "seed002")]
    pub support_form: String,
}

/// Run `rotorlab identify pendulum`.
pub fn run_pendulum(a: &PendulumArgs) -> anyhow::Result<ExitCode> {
    fn flag_err(flag: &'static str) -> impl Fn(rotorlab_sysid::SysidError) -> anyhow::Error {
        move |e| anyhow::anyhow!("{flag}: {e}")
    }
    let period = match (a.period, a.time, a.count) {
        (Some(p), _, _) => p,
        (None, Some(t), Some(n)) => period_from_count(t, n).map_err(flag_err("--time/--count"))?,
        _ => bail!("--period or --time with --count: one is needed"),
    };
    for (flag, v) in [
        ("--mass", a.mass),
        ("--distance", a.distance),
        ("--length", a.length),
        ("--period", period),
        ("--g", a.g),
    ] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{flag}: must be finite and > 0, found {v}");
        }
    }
    let (total, formula) = if a.trifilar {
        (
            trifilar_inertia(a.mass, a.g, a.distance, period, a.length)?,
            "trifilar I = m g R² T²/(4π² L)",
        )
    } else {
        (
            bifilar_inertia(a.mass, a.g, a.distance, period, a.length)?,
            "bifilar I = m g D² T²/(16π² L) (seed 002 eq. 3.3)",
        )
    };
    println!("period T = {period:.5} s");
    println!("{formula}: I = {total:.6e} kg m²");
    if let (Some(m), Some(d_out)) = (a.support_mass, a.support_d_out) {
        let support = match a.support_form.as_str() {
            "seed002" => support_inertia_seed002(m, d_out, a.support_d_in),
            "annulus" => annulus_inertia(m, d_out, a.support_d_in),
            other => bail!("--support-form: expected seed002 or annulus, found `{other}`"),
        }
        .map_err(flag_err("--support-mass/--support-d-out/--support-d-in"))?;
        let body = total - support;
        if body <= 0.0 {
            bail!(
                "--support-mass: the support ({support:.6e} kg m²) is not less than the measured inertia ({total:.6e} kg m²)"
            );
        }
        println!("support ({}): {support:.6e} kg m²", a.support_form);
        println!("body I = {body:.6e} kg m² (seed 002 eq. 3.6: measured − support)");
    }
    Ok(ExitCode::SUCCESS)
}
