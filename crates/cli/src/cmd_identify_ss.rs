//! `rotorlab identify n4sid|pem`: discrete state-space models from a multi-column CSV
//! record (the work is `rotorlab_sysid::{n4sid, pem}`; this module reads, prints and
//! writes the model file).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use rotorlab_lti::{Domain, Lti, Model, ModelFile, StateSpace, parse_model_file, write_model_file};
use rotorlab_sysid::n4sid::{N4sidOptions, n4sid};
use rotorlab_sysid::pem::{
    FreeEntry, InnovationModel, PemOptions, PemStructure, pem, pem_continuous,
};
use rotorlab_sysid::record::{RecordCheck, column, resample};

use crate::cli_util::write_text_atomic;

/// The record flags shared by `n4sid` and `pem`.
#[derive(Debug, clap::Args)]
pub struct SsRecordArgs {
    /// CSV record with a time column and the named input and output columns.
    pub data: PathBuf,
    /// Input columns, comma-separated.
    #[arg(long)]
    pub inputs: String,
    /// Output columns, comma-separated.
    #[arg(long)]
    pub outputs: String,
    /// Time column \[s\].
    #[arg(long, default_value = "t_s")]
    pub time: String,
    /// Sample time \[s\] to resample to (default: the record's median spacing).
    #[arg(long)]
    pub dt: Option<f64>,
    /// Model name in model.toml.
    #[arg(long, default_value = "identified")]
    pub name: String,
    /// Output directory (created if missing): model.toml.
    #[arg(long)]
    pub out: PathBuf,
}

/// `identify n4sid` flags.
#[derive(Debug, clap::Args)]
pub struct N4sidArgs {
    #[command(flatten)]
    pub record: SsRecordArgs,
    /// Model order (default: the largest drop between singular values).
    #[arg(long)]
    pub order: Option<usize>,
    /// Block rows of the Hankel matrices.
    #[arg(long, default_value_t = 10)]
    pub block_rows: usize,
}

/// `identify pem` flags.
#[derive(Debug, clap::Args)]
pub struct PemArgs {
    #[command(flatten)]
    pub record: SsRecordArgs,
    /// The structure: a state-space model file whose matrices are the starting values
    /// (continuous with `--continuous`, else discrete at the record's sample time).
    #[arg(long)]
    pub model: PathBuf,
    /// Free entries, e.g. `a[1,0],a[1,1],b[1,0]` (0-based; `k[i,j]` for the innovation gain).
    #[arg(long)]
    pub free: String,
    /// Estimate the entries of a continuous A, B (discretised by zero-order hold).
    #[arg(long)]
    pub continuous: bool,
}

struct Record {
    dt_s: f64,
    u: Vec<Vec<f64>>,
    y: Vec<Vec<f64>>,
    inputs: Vec<String>,
    outputs: Vec<String>,
}

fn names(flag: &str, s: &str) -> anyhow::Result<Vec<String>> {
    let v: Vec<String> = s
        .split(',')
        .map(|x| x.trim().to_string())
        .filter(|x| !x.is_empty())
        .collect();
    if v.is_empty() {
        bail!("{flag}: give at least one column");
    }
    Ok(v)
}

fn load(a: &SsRecordArgs) -> anyhow::Result<Record> {
    crate::cmd_identify::check_out_dir(&a.out)?;
    crate::cli_util::parse_name(&a.name).map_err(|e| anyhow::anyhow!("--name: {e}"))?;
    let (inputs, outputs) = (
        names("--inputs", &a.inputs)?,
        names("--outputs", &a.outputs)?,
    );
    let table = rotorlab_data::csv::read(&a.data)?;
    let src = a.data.display().to_string();
    let t = column(&table, &a.time).map_err(|e| anyhow::anyhow!("{src}: {e}"))?;
    let dt = match a.dt {
        Some(d) if d.is_finite() && d > 0.0 => d,
        Some(d) => bail!("--dt: must be finite and > 0, found {d}"),
        None => {
            let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
            steps.sort_by(f64::total_cmp);
            match steps.get(steps.len() / 2) {
                Some(d) if *d > 0.0 => *d,
                _ => bail!(
                    "{src}: column `{}` needs at least two increasing times",
                    a.time
                ),
            }
        }
    };
    let grid = resample(&table, &a.time, dt, RecordCheck { max_gap_s: None })
        .map_err(|e| anyhow::anyhow!("{src}: {e}"))?;
    let get = |c: &String| column(&grid, c).map_err(|e| anyhow::anyhow!("{src}: {e}"));
    let u = inputs.iter().map(get).collect::<anyhow::Result<Vec<_>>>()?;
    let y = outputs
        .iter()
        .map(get)
        .collect::<anyhow::Result<Vec<_>>>()?;
    eprintln!(
        "{src}: {} samples every {dt} s",
        u.first().map_or(0, Vec::len)
    );
    Ok(Record {
        dt_s: dt,
        u,
        y,
        inputs,
        outputs,
    })
}

fn write_model(
    dir: &Path,
    sys: StateSpace,
    r: &Record,
    name: &str,
    source: String,
) -> anyhow::Result<()> {
    let sys = sys
        .with_input_labels(r.inputs.clone())?
        .with_output_labels(r.outputs.clone())?;
    let mut file = ModelFile::new(Model::Ss(sys));
    file.name = Some(name.to_string());
    file.sources = vec![source];
    rotorlab_data::output::prepare_dir(dir)?;
    let path = dir.join("model.toml");
    write_text_atomic(&path, &write_model_file(&file)?)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

fn print_fits(r: &Record, sys: &StateSpace) -> anyhow::Result<()> {
    let yhat = rotorlab_sysid::simulate_ss(sys, &r.u, None)?;
    for (k, name) in r.outputs.iter().enumerate() {
        println!(
            "{name}: fit {:.2} % (NRMSE), Theil {:.4}",
            rotorlab_sysid::nrmse_fit_percent(&r.y[k], &yhat[k]),
            rotorlab_sysid::theil_inequality(&r.y[k], &yhat[k])
        );
    }
    Ok(())
}

/// `rotorlab identify n4sid`.
pub fn run_n4sid(a: &N4sidArgs) -> anyhow::Result<ExitCode> {
    let r = load(&a.record)?;
    let opts = N4sidOptions {
        order: a.order,
        block_rows: a.block_rows,
        ..N4sidOptions::default()
    };
    let res =
        n4sid(&r.u, &r.y, r.dt_s, &opts).with_context(|| a.record.data.display().to_string())?;
    let sv: Vec<String> = res
        .singular_values
        .iter()
        .take(10)
        .map(|s| format!("{s:.4e}"))
        .collect();
    println!("singular values: {}", sv.join(", "));
    println!(
        "order {}, spectral radius {:.6} ({}{})",
        res.model.nstates(),
        res.spectral_radius,
        if res.stable { "stable" } else { "unstable" },
        if res.stabilized { ", stabilised" } else { "" }
    );
    print_fits(&r, &res.model)?;
    let source = format!(
        "{}: rotorlab identify n4sid, dt = {} s",
        a.record.data.display(),
        r.dt_s
    );
    write_model(&a.record.out, res.model, &r, &a.record.name, source)?;
    Ok(ExitCode::SUCCESS)
}

/// `a[1,0]` → the free entry.
fn parse_free(s: &str) -> anyhow::Result<Vec<FreeEntry>> {
    let mut out = Vec::new();
    let mut rest = s.trim();
    while !rest.is_empty() {
        let open = rest
            .find('[')
            .ok_or_else(|| anyhow::anyhow!("--free: `{rest}`: expected m[i,j]"))?;
        let close = rest
            .find(']')
            .ok_or_else(|| anyhow::anyhow!("--free: `{rest}`: missing `]`"))?;
        let (m, idx) = (rest[..open].trim(), &rest[open + 1..close]);
        let parts: Vec<usize> = idx
            .split(',')
            .map(|p| p.trim().parse::<usize>())
            .collect::<Result<_, _>>()
            .map_err(|_| anyhow::anyhow!("--free: `{m}[{idx}]`: indices must be whole numbers"))?;
        let e = match (m, parts.as_slice()) {
            ("a", [i, j]) => FreeEntry::a(*i, *j),
            ("b", [i, j]) => FreeEntry::b(*i, *j),
            ("k", [i, j]) => FreeEntry::k(*i, *j),
            ("x0", [i]) => FreeEntry::x0(*i),
            _ => bail!("--free: `{m}[{idx}]`: expected a[i,j], b[i,j], k[i,j] or x0[i]"),
        };
        out.push(e);
        rest = rest[close + 1..].trim_start_matches([',', ' ']);
    }
    if out.is_empty() {
        bail!("--free: name at least one entry");
    }
    Ok(out)
}

/// `rotorlab identify pem`.
pub fn run_pem(a: &PemArgs) -> anyhow::Result<ExitCode> {
    let free = parse_free(&a.free)?;
    let r = load(&a.record)?;
    let text = rotorlab_data::input::read_text(&a.model)?;
    let mf = parse_model_file(&text).with_context(|| a.model.display().to_string())?;
    let ss = mf.model.to_ss()?;
    let want = if a.continuous {
        Domain::Continuous
    } else {
        Domain::Discrete { dt: r.dt_s }
    };
    if a.continuous == ss.domain().is_discrete() {
        bail!(
            "--model: {} is {}, but the estimate needs a {} model{}",
            a.model.display(),
            ss.domain().describe(),
            want.describe(),
            if a.continuous {
                ""
            } else {
                " (or pass --continuous)"
            }
        );
    }
    if ss.ninputs() != r.u.len() || ss.noutputs() != r.y.len() {
        bail!(
            "--model: {} has {} inputs and {} outputs; --inputs and --outputs name {} and {}",
            a.model.display(),
            ss.ninputs(),
            ss.noutputs(),
            r.u.len(),
            r.y.len()
        );
    }
    let nominal = InnovationModel::output_error(
        ss.a().clone(),
        ss.b().clone(),
        ss.c().clone(),
        ss.d().clone(),
    )?;
    let structure = PemStructure { nominal, free };
    let opts = PemOptions::default();
    let res = if a.continuous {
        pem_continuous(&structure, r.dt_s, &r.u, &r.y, &opts)
    } else {
        pem(&structure, r.dt_s, &r.u, &r.y, &opts)
    }
    .with_context(|| a.record.data.display().to_string())?;
    for ((n, p), s) in res.names.iter().zip(&res.params).zip(&res.std_dev) {
        println!("{n} = {p:.6} ± {s:.2e}");
    }
    println!(
        "cost {:.6e}, {} iterations{}",
        res.cost,
        res.iterations,
        if res.converged {
            ""
        } else {
            " (not converged)"
        }
    );
    for (k, f) in r.outputs.iter().zip(&res.fit_percent) {
        println!("{k}: one-step fit {f:.2} %");
    }
    let sys = res.state_space()?;
    let source = format!(
        "{}: rotorlab identify pem from {} ({} free entries), dt = {} s",
        a.record.data.display(),
        a.model.display(),
        res.names.len(),
        r.dt_s
    );
    write_model(&a.record.out, sys, &r, &a.record.name, source)?;
    Ok(ExitCode::SUCCESS)
}
