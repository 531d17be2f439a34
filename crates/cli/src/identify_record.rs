//! Records for `rotorlab identify freq|tf|step`: an input and an output column on a uniform
//! grid, from a CSV table (checked, resampled, trim removed) or from a PX4 ULog (flight
//! segment, excitation and length checks of [`rotorlab_sysid::log_check`] first).

use std::path::Path;

use anyhow::{Context, bail};
use rotorlab_data::Table;
use rotorlab_data::ulog::Ulog;
use rotorlab_sysid::log_check::{
    self, Interval, StateSeries, check_excitation, excitation, flight_segment, lowest_frequency,
};
use rotorlab_sysid::record::{RecordCheck, column, remove_trim, resample, resample_at};

/// Flags shared by the commands that read a record.
#[derive(Debug, Clone, clap::Args)]
pub struct RecordArgs {
    /// A CSV table (with a time column) or a PX4 flight log (`.ulg`).
    pub data: std::path::PathBuf,
    /// Input column (CSV) or `topic.field` (ULog; `topic[N].field` for instance N), e.g.
    /// `vehicle_torque_setpoint.xyz[0]`.
    #[arg(long)]
    pub input: String,
    /// Output column (CSV) or `topic.field` (ULog), e.g. `vehicle_angular_velocity.xyz[0]`.
    #[arg(long)]
    pub output: String,
    /// Time column of a CSV table \[s\].
    #[arg(long, default_value = "t_s")]
    pub time: String,
    /// Resampling step \[s\] (default: the median spacing; for a log, of the output topic).
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Trim removal: subtract the mean of the first S seconds from both columns (0: off).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub trim: f64,
}

/// A conditioned record.
#[derive(Debug, Clone)]
pub struct Record {
    /// The file name, for messages.
    pub source: String,
    /// Uniform step \[s\].
    pub dt_s: f64,
    /// Input samples.
    pub input: Vec<f64>,
    /// Output samples.
    pub output: Vec<f64>,
    /// Times of the samples \[s\].
    pub t_s: Vec<f64>,
    /// Whether it came from a flight log (whose estimate must hold a coherent octave).
    pub from_log: bool,
}

impl Record {
    /// Length `N·dt` \[s\].
    pub fn len_s(&self) -> f64 {
        self.input.len() as f64 * self.dt_s
    }
}

/// The frequency band asked for: `(ω_min, ω_max)`, either possibly open.
#[derive(Debug, Clone, Copy, Default)]
pub struct Band {
    /// `--omega-min` \[rad/s\].
    pub min: Option<f64>,
    /// `--omega-max` \[rad/s\].
    pub max: Option<f64>,
}

fn is_ulog(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("ulg"))
}

fn median_step(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(f64::NAN)
}

fn check_dt(dt: f64) -> anyhow::Result<f64> {
    if !(dt.is_finite() && dt > 0.0) {
        bail!("--dt: must be finite and > 0, found {dt}");
    }
    Ok(dt)
}

/// Read and condition the record, and settle the band (`ω_max` defaults to
/// [`DEFAULT_OMEGA_MAX_RAD_S`] or a fifth of the Nyquist frequency `π/dt`, `ω_min` to four periods in the record). Without a band
/// (time-domain fits) the band and excitation checks are skipped and NaN returned.
pub fn load(args: &RecordArgs, band: Option<Band>) -> anyhow::Result<(Record, f64, f64)> {
    let freq = band.is_some();
    let band = band.unwrap_or_default();
    if !(args.trim.is_finite() && args.trim >= 0.0) {
        bail!("--trim: must be finite and ≥ 0, found {}", args.trim);
    }
    for (flag, w) in [("--omega-min", band.min), ("--omega-max", band.max)] {
        if let Some(w) = w.filter(|w| !(w.is_finite() && *w > 0.0)) {
            bail!("{flag}: must be finite and > 0, found {w}");
        }
    }
    if let (Some(a), Some(b)) = (band.min, band.max)
        && b <= a
    {
        bail!("--omega-max: {b} rad/s must exceed --omega-min {a} rad/s");
    }
    if is_ulog(&args.data) {
        from_ulog(args, band, freq)
    } else {
        from_csv(args, band, freq)
    }
}

/// Default highest frequency: 20 rad/s (the default band of `FrfOptions`, above seed 001's
/// 12 rad/s for the IRIS+), or a fifth of the Nyquist frequency `π/dt` when that is lower.
pub const DEFAULT_OMEGA_MAX_RAD_S: f64 = 20.0;

fn default_max(dt: f64, band: Band) -> f64 {
    band.max
        .unwrap_or(DEFAULT_OMEGA_MAX_RAD_S.min(0.2 * std::f64::consts::PI / dt))
}

fn from_csv(args: &RecordArgs, band: Band, freq: bool) -> anyhow::Result<(Record, f64, f64)> {
    let name = args.data.display().to_string();
    let table = rotorlab_data::csv::read(&args.data)?;
    let ctx = |e: rotorlab_sysid::SysidError| anyhow::anyhow!("{name}: {e}");
    let t = column(&table, &args.time).map_err(ctx)?;
    column(&table, &args.input).map_err(ctx)?;
    column(&table, &args.output).map_err(ctx)?;
    let dt = match args.dt {
        Some(dt) => check_dt(dt)?,
        None => median_step(&t),
    };
    let keep = Table::from_columns(
        vec![args.time.clone(), args.input.clone(), args.output.clone()],
        vec![
            t,
            column(&table, &args.input).map_err(ctx)?,
            column(&table, &args.output).map_err(ctx)?,
        ],
    )?;
    let check = RecordCheck {
        max_gap_s: Some(10.0 * dt),
    };
    let mut uniform = resample(&keep, &args.time, dt, check).map_err(ctx)?;
    eprintln!(
        "{name}: {} rows resampled every {} s",
        table.n_rows(),
        crate::cli_util::fmt_sig(dt, 6)
    );
    if args.trim > 0.0 {
        uniform = remove_trim(
            &uniform,
            &args.time,
            &[&args.input, &args.output],
            args.trim,
        )
        .map_err(ctx)?;
        eprintln!("trim: mean of the first {} s removed", args.trim);
    }
    let rec = Record {
        source: name.clone(),
        dt_s: dt,
        input: column(&uniform, &args.input).map_err(ctx)?,
        output: column(&uniform, &args.output).map_err(ctx)?,
        t_s: column(&uniform, &args.time).map_err(ctx)?,
        from_log: false,
    };
    if !freq {
        return Ok((rec, f64::NAN, f64::NAN));
    }
    let w_max = default_max(dt, band);
    let w_min = match band.min {
        Some(w) => {
            rotorlab_sysid::record::check_duration(rec.len_s(), w, log_check::PERIODS_PER_RECORD)
                .map_err(ctx)?;
            w
        }
        None => lowest_frequency(&format!("record {name}"), rec.len_s(), w_max)
            .map_err(|e| anyhow::anyhow!("{name}: {}", strip_log(&e)))?,
    };
    Ok((rec, w_min, w_max))
}

/// The message of a `log` refusal without its field name.
pub fn strip_log(e: &rotorlab_sysid::SysidError) -> String {
    match e {
        rotorlab_sysid::SysidError::Invalid { field, message } if field == "log" => message.clone(),
        other => other.to_string(),
    }
}

/// `topic.field` or `topic[N].field` (multi-instance `N`, default 0) → (topic, N, field).
fn split_field<'a>(flag: &str, s: &'a str) -> anyhow::Result<(&'a str, u8, &'a str)> {
    let bad = || {
        anyhow::anyhow!(
            "{flag}: expected `topic.field` or `topic[N].field` for a ULog, e.g. `vehicle_angular_velocity.xyz[0]`, found `{s}`"
        )
    };
    let (t, f) = s.split_once('.').ok_or_else(bad)?;
    if t.is_empty() || f.is_empty() {
        return Err(bad());
    }
    match t.strip_suffix(']').and_then(|t| t.split_once('[')) {
        Some((topic, id)) if !topic.is_empty() => {
            let id: u8 = id.parse().map_err(|_| bad())?;
            Ok((topic, id, f))
        }
        Some(_) => Err(bad()),
        None => Ok((t, 0, f)),
    }
}

/// A topic's field as (times, values), rows with a time not above the previous dropped.
fn series(
    log: &Ulog,
    name: &str,
    flag: &str,
    (topic, id, field): (&str, u8, &str),
) -> anyhow::Result<(Vec<f64>, Vec<f64>)> {
    let table = log
        .table(topic, id)
        .map_err(|e| anyhow::anyhow!("{name}: {flag}: {e}"))?;
    let Some(v) = table.column(field) else {
        let fields: Vec<&str> = table
            .columns()
            .iter()
            .map(String::as_str)
            .filter(|c| *c != "t_s")
            .collect();
        bail!(
            "{name}: {flag}: topic `{topic}` has no field `{field}` (fields: {})",
            fields.join(", ")
        );
    };
    let t = table.column("t_s").context("ULog table without t_s")?;
    let (mut tt, mut vv) = (Vec::with_capacity(t.len()), Vec::with_capacity(t.len()));
    for (ti, vi) in t.into_iter().zip(v) {
        if tt.last().is_none_or(|l: &f64| ti > *l) && ti.is_finite() {
            tt.push(ti);
            vv.push(vi);
        }
    }
    Ok((tt, vv))
}

fn state(log: &Ulog, topic: &str, field: &str) -> Option<(Vec<f64>, Vec<f64>)> {
    let table = log.table(topic, 0).ok()?;
    Some((table.column("t_s")?, table.column(field)?))
}

fn from_ulog(args: &RecordArgs, band: Band, freq: bool) -> anyhow::Result<(Record, f64, f64)> {
    let name = args.data.file_name().map_or_else(
        || args.data.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let log = Ulog::read(&args.data)?;
    let fin = split_field("--input", &args.input)?;
    let fout = split_field("--output", &args.output)?;
    let (ti, to) = (fin.0, fout.0);
    // The span of the periodic topics (not Ulog::duration_s: a logged text message can be
    // stamped far later than the recording).
    let stamps = |flag: &str, (topic, id, _): (&str, u8, &str)| -> anyhow::Result<(f64, f64)> {
        match log.timestamps_us(topic, id) {
            Some(t) if t.len() >= 8 => Ok((t[0] as f64 * 1e-6, t[t.len() - 1] as f64 * 1e-6)),
            Some(t) => bail!(
                "{name}: {flag}: topic `{topic}` has {} messages, at least 8 needed",
                t.len()
            ),
            None => bail!("{name}: {flag}: the log has no topic `{topic}` with multi_id {id}"),
        }
    };
    let arming = state(&log, "vehicle_status", "arming_state");
    let landed = state(&log, "vehicle_land_detected", "landed");
    let arming_s = arming.as_ref().map(|(t, v)| StateSeries {
        name: "vehicle_status.arming_state",
        t_s: t,
        value: v,
    });
    let landed_s = landed.as_ref().map(|(t, v)| StateSeries {
        name: "vehicle_land_detected.landed",
        t_s: t,
        value: v,
    });
    let refuse = |e: rotorlab_sysid::SysidError| anyhow::anyhow!("{name}: {}", strip_log(&e));
    let (a_in, b_in, a_out, b_out) = match (stamps("--input", fin), stamps("--output", fout)) {
        (Ok(i), Ok(o)) => (i.0, i.1, o.0, o.1),
        (Err(e), _) | (_, Err(e)) => {
            // A log that never flew says so before a missing topic is named.
            if let Some(a) = arming_s.as_ref().filter(|a| a.t_s.len() > 1) {
                let own = Interval {
                    start_s: a.t_s[0],
                    end_s: a.t_s[a.t_s.len() - 1],
                };
                flight_segment(Some(a), landed_s.as_ref(), own, None).map_err(refuse)?;
            }
            return Err(e);
        }
    };
    let span = Interval {
        start_s: a_in.max(a_out),
        end_s: b_in.min(b_out),
    };
    if span.len_s() <= 0.0 {
        bail!(
            "{name}: `{ti}` ({a_in:.3}–{b_in:.3} s) and `{to}` ({a_out:.3}–{b_out:.3} s) do not overlap"
        );
    }
    let seg =
        flight_segment(arming_s.as_ref(), landed_s.as_ref(), span, band.min).map_err(refuse)?;
    eprintln!(
        "{name}: data span {:.3}–{:.3} s ({:.3} s); armed {}",
        span.start_s,
        span.end_s,
        span.len_s(),
        seg.armed
            .iter()
            .map(|a| format!("{:.3}–{:.3} s", a.start_s, a.end_s))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let what = if seg.airborne_known {
        "armed and airborne segment"
    } else {
        eprintln!("no vehicle_land_detected in the log: airborne taken as armed");
        "armed segment"
    };
    let iv = seg.interval;
    eprintln!(
        "longest {what}: {:.3}–{:.3} s ({:.3} s)",
        iv.start_s,
        iv.end_s,
        iv.len_s()
    );
    let (t_in, u) = series(&log, &name, "--input", fin)?;
    let (t_out, y) = series(&log, &name, "--output", fout)?;
    let dt = match args.dt {
        Some(dt) => check_dt(dt)?,
        None => median_step(&t_out),
    };
    let w_max = if freq {
        default_max(dt, band)
    } else {
        f64::NAN
    };
    let w_min = match band.min {
        _ if !freq => f64::NAN,
        Some(w) => w,
        None => lowest_frequency(
            &format!("{what} {:.3}–{:.3} s", iv.start_s, iv.end_s),
            iv.len_s(),
            w_max,
        )
        .map_err(refuse)?,
    };
    let n = ((iv.len_s() / dt) + 1e-9).floor() as usize;
    let times: Vec<f64> = (0..n).map(|k| iv.start_s + k as f64 * dt).collect();
    let resample_one = |t: Vec<f64>, v: Vec<f64>, field: &str| -> anyhow::Result<Vec<f64>> {
        let table = Table::from_columns(vec!["t_s".into(), "v".into()], vec![t, v])?;
        let r = resample_at(&table, "t_s", &times)
            .map_err(|e| anyhow::anyhow!("{name}: {field}: {e}"))?;
        Ok(column(&r, "v")?)
    };
    let mut input = resample_one(t_in, u, &args.input)?;
    let mut output = resample_one(t_out, y, &args.output)?;
    if args.trim > 0.0 {
        let k = ((args.trim / dt) as usize).clamp(1, input.len());
        for v in [&mut input, &mut output] {
            let m = v[..k].iter().sum::<f64>() / k as f64;
            v.iter_mut().for_each(|x| *x -= m);
        }
    }
    if freq {
        let e = excitation(&input, dt, w_min, w_max).map_err(refuse)?;
        eprintln!(
            "excitation of {}: detrended RMS {:.3e}, {:.1} times its noise, {:.0} % of its power in {w_min:.3}–{w_max:.3} rad/s",
            args.input,
            e.rms,
            e.snr,
            100.0 * e.band_fraction
        );
        check_excitation(&args.input, &e, (w_min, w_max)).map_err(refuse)?;
    }
    let rec = Record {
        source: name,
        dt_s: dt,
        input,
        output,
        t_s: times,
        from_log: true,
    };
    Ok((rec, w_min, w_max))
}
