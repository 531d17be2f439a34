//! `rotorlab simulate SCENARIO --out DIR`.
//!
//! The log streams to a staged `log.csv` while the run goes (memory does not grow with
//! model time); `summary.json` (and with `--plot` the figures) are staged beside it and
//! the set is committed into DIR together. A diverged run commits `log.partial.csv`
//! and `summary.partial.json` (`"outcome": "diverged"`); any other failed run commits
//! `log.partial.csv` alone; both move an earlier run's outputs aside into
//! `DIR/previous-run/`, so its log and summary stay together.
//!
//! With `--ulog` the run is also written as a PX4 ULog
//! ([`rotorlab_sim::ulog_export::UlogExport`], fed the same rows as the CSV log): a
//! finished run stages `flight.ulg` in the same output set, so it is committed with
//! the log and the summary or not at all; a failed run stages `flight.partial.ulg`
//! beside `log.partial.csv`.
//!
//! Exit status (`docs/exit-status.md`): 0 completed, 3 crashed (the outputs are
//! written as for a completed run, the log ending at the crash), 1 any runtime
//! error (a diverged run among them), 2 bad command-line usage.

use std::io::{BufWriter, Write};
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use rotorlab_data::output::OutputSet;
use rotorlab_data::ulog::LogLevel;
use rotorlab_sim::Scenario;
use rotorlab_sim::log::{CsvSink, Tee};
use rotorlab_sim::ulog_export::UlogExport;

use crate::run_output::{
    LOG, PARTIAL_LOG, PARTIAL_SUMMARY, PARTIAL_ULOG, Progress, SUMMARY, ULOG, draw_figures,
    run_outputs,
};

/// Exit status of a run that ended in a crash.
pub const EXIT_CRASHED: u8 = 3;

pub fn run(
    scenario_path: &Path,
    out: &Path,
    plot: bool,
    max_log_mb: f64,
    json: bool,
    ulog: bool,
) -> anyhow::Result<ExitCode> {
    let scenario = Scenario::load(scenario_path)?;
    // Warnings go to stderr, so `--json` keeps one JSON document on stdout.
    for w in &scenario.warnings {
        eprintln!("warning: {}: {w}", scenario.source_name);
    }
    rotorlab_sim::limits::check_log_size(&scenario, max_log_mb)?;
    if ulog {
        rotorlab_sim::ulog_export::check_memory(&scenario, max_log_mb)?;
    }
    // The output directory is checked (a real, writable directory) before the run.
    let set = OutputSet::begin(out)?;
    let log_name = out.join(LOG).display().to_string();
    let file = BufWriter::with_capacity(1 << 16, set.create(LOG)?);
    let sink = CsvSink::new(file, &rotorlab_sim::run::log_columns(&scenario), &log_name)?;
    let export = if ulog {
        Some(UlogExport::new(&scenario)?)
    } else {
        None
    };
    let mut sink = Progress::new(Tee(sink, export), rotorlab_sim::limits::log_rows(&scenario));
    let result = rotorlab_sim::run::run_to_summary(&scenario, &mut sink);
    let Tee(sink, export) = sink.into_inner();
    let rows = sink.rows();
    let flushed = sink.finish().and_then(|w| {
        w.into_inner()
            .map_err(|e| e.into_error())
            .and_then(|f| f.sync_all())
            .map_err(|e| rotorlab_sim::SimError::Io {
                path: log_name.clone(),
                message: e.to_string(),
            })
    });
    match result.and_then(|s| flushed.map(|()| s)) {
        Ok((summary, Some(error))) => {
            // Diverged: the partial log and the summary up to the last finite state.
            let summary_json = serde_json::to_string_pretty(&summary).context("summary.json")?;
            set.write(PARTIAL_SUMMARY, format!("{summary_json}\n").as_bytes())?;
            std::fs::rename(set.path(LOG), set.path(PARTIAL_LOG))
                .with_context(|| format!("{}: cannot keep the partial log", out.display()))?;
            let kept_ulog = stage_partial_ulog(&set, export, &error.to_string());
            set.commit(&run_outputs())?;
            let partial = out.join(PARTIAL_LOG);
            anyhow::bail!(
                "{error}; kept {rows} logged rows in {}{kept_ulog} and the summary in {}",
                partial.display(),
                out.join(PARTIAL_SUMMARY).display()
            )
        }
        Ok((summary, None)) => {
            let summary_json = serde_json::to_string_pretty(&summary).context("summary.json")?;
            set.write(SUMMARY, format!("{summary_json}\n").as_bytes())?;
            if let Some(mut export) = export {
                if let Some(c) = &summary.crash {
                    let text = format!(
                        "[rotorlab] crashed: ground contact at {:.3} m/s down, tilt {:.1} deg",
                        c.speed_m_s, c.tilt_deg
                    );
                    export.message(LogLevel::Critical, c.t_s, &text)?;
                }
                set.write(ULOG, &export.to_bytes()?)?;
            }
            if plot {
                draw_figures(&set.path(LOG), set.staging(), 1200, 900)?;
            }
            let files = set.commit(&run_outputs())?;
            eprintln!(
                "{}: {} s of model time in {:.3} s ({:.2} M steps/s); wrote {}/log.csv ({rows} rows){}{}",
                summary.scenario,
                summary.model_time_s,
                summary.wall_time_s,
                summary.steps_per_second / 1e6,
                out.display(),
                if ulog {
                    ", summary.json and flight.ulg"
                } else {
                    " and summary.json"
                },
                if plot {
                    format!(
                        " and {} figure files",
                        files.len().saturating_sub(2 + usize::from(ulog))
                    )
                } else {
                    String::new()
                }
            );
            let code = match &summary.crash {
                Some(c) => {
                    eprintln!(
                        "{}: crashed at t = {} s: ground contact at {:.3} m/s down, tilt {:.1} deg ({} limit exceeded)",
                        summary.scenario,
                        c.t_s,
                        c.speed_m_s,
                        c.tilt_deg,
                        c.cause.replace('_', " ")
                    );
                    ExitCode::from(EXIT_CRASHED)
                }
                None => ExitCode::SUCCESS,
            };
            if json {
                println!("{summary_json}");
                return Ok(code);
            }
            print_steps(&summary);
            if plot {
                for f in files
                    .iter()
                    .filter(|f| !f.ends_with(LOG) && !f.ends_with(SUMMARY) && !f.ends_with(ULOG))
                {
                    println!("{}", f.display());
                }
            }
            Ok(code)
        }
        Err(error) => {
            std::fs::rename(set.path(LOG), set.path(PARTIAL_LOG))
                .with_context(|| format!("{}: cannot keep the partial log", out.display()))?;
            let kept_ulog = stage_partial_ulog(&set, export, &error.to_string());
            set.commit(&run_outputs())?;
            let partial = out.join(PARTIAL_LOG);
            anyhow::bail!(
                "{error}; kept {rows} logged rows in {}{kept_ulog}",
                partial.display()
            )
        }
    }
}

/// Stage the ULog of a failed run as [`PARTIAL_ULOG`], its last message the error.
/// Best effort: the run's own error is the one reported, so a ULog that cannot be
/// staged is a warning. Returns the text naming it for the error line (or nothing).
fn stage_partial_ulog(set: &OutputSet, export: Option<UlogExport>, error: &str) -> String {
    let Some(mut export) = export else {
        return String::new();
    };
    let staged = export
        .message(
            LogLevel::Error,
            export.last_t_s(),
            &format!("[rotorlab] {error}"),
        )
        .and_then(|()| export.to_bytes())
        .map_err(anyhow::Error::from)
        .and_then(|bytes| Ok(set.write(PARTIAL_ULOG, &bytes)?));
    match staged {
        Ok(()) => format!(" (and {PARTIAL_ULOG})"),
        Err(e) => {
            eprintln!("warning: {PARTIAL_ULOG} not written: {e}");
            String::new()
        }
    }
}

/// The step metrics as a table on stdout.
fn print_steps(s: &rotorlab_sim::Summary) {
    if s.steps.is_empty() {
        return;
    }
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "{:<5} {:>8} {:>10} {:>10} {:>9} {:>10} {:>10} {:>12}",
        "axis", "t [s]", "from", "to", "rise [s]", "overshoot", "settle [s]", "ss error"
    );
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.3}"));
    for st in &s.steps {
        let _ = writeln!(
            out,
            "{:<5} {:>8.3} {:>10.3} {:>10.3} {:>9} {:>9.2}% {:>10} {:>12.3e}  [{}]",
            st.axis,
            st.t_s,
            st.from,
            st.to,
            opt(st.rise_time_s),
            st.overshoot_pct,
            opt(st.settling_time_s),
            st.steady_state_error,
            st.unit
        );
    }
    if let Some(rms) = s.rms_tracking_error_m {
        let _ = writeln!(
            out,
            "rms position error {:.4} m, max tilt {:.2} deg, energy proxy {:.4e} rad³/s²",
            rms.norm, s.max_tilt_deg, s.energy_proxy_rad3_s2
        );
    }
}
