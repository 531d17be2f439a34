//! The outputs of `simulate` and `plot` as one set ([`rotorlab_data::output::OutputSet`]):
//! staged privately in the output directory, committed together, stale outputs of an
//! earlier run moved aside; and a progress bar for long runs.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rotorlab_report::LOG_FIGURE_STEMS;
use rotorlab_sim::SimError;
use rotorlab_sim::log::LogSink;

/// The complete log of a finished run.
pub const LOG: &str = "log.csv";
/// The metrics of a finished run.
pub const SUMMARY: &str = "summary.json";
/// The rows logged before a run failed.
pub const PARTIAL_LOG: &str = "log.partial.csv";
/// The metrics of a diverged run, up to its last finite state (`"outcome": "diverged"`).
pub const PARTIAL_SUMMARY: &str = "summary.partial.json";

/// The run as a PX4 ULog (`simulate --ulog`).
pub const ULOG: &str = "flight.ulg";
/// The ULog of the rows logged before a run failed (`simulate --ulog`).
pub const PARTIAL_ULOG: &str = "flight.partial.ulg";

/// The figure files `plot` writes.
pub fn figure_names() -> Vec<String> {
    LOG_FIGURE_STEMS
        .iter()
        .flat_map(|s| [format!("{s}.png"), format!("{s}.svg")])
        .collect()
}

/// Every file a run or a plot may leave in an output directory: a new set moves
/// those it does not replace aside, so outputs of two runs never sit together.
pub fn run_outputs() -> Vec<String> {
    let mut v: Vec<String> = [
        LOG,
        SUMMARY,
        PARTIAL_LOG,
        PARTIAL_SUMMARY,
        ULOG,
        PARTIAL_ULOG,
    ]
    .map(String::from)
    .to_vec();
    v.extend(figure_names());
    v
}

/// Draw the figures of `log` into `dir` (files are written atomically there).
pub fn draw_figures(
    log: &Path,
    dir: &Path,
    width: u32,
    height: u32,
) -> anyhow::Result<Vec<PathBuf>> {
    let table = rotorlab_data::csv::read(log)?;
    let report_table = rotorlab_report::LogTable::from_table(&table)?;
    let options = rotorlab_report::PlotOptions {
        width_px: width,
        height_px: height,
        ..rotorlab_report::PlotOptions::default()
    };
    rotorlab_report::plot_log(&report_table, dir, &options)
        .map_err(|e| anyhow::anyhow!("{}: {e}", log.display()))
}

/// A log sink that shows a progress bar on stderr once a run has taken more than
/// two seconds of wall time (hidden when stderr is not a terminal).
pub struct Progress<S> {
    inner: S,
    bar: ProgressBar,
    started: Instant,
    shown: bool,
    rows: u64,
}

impl<S: LogSink> Progress<S> {
    /// Wrap `inner`; `total_rows` is the log's expected row count.
    pub fn new(inner: S, total_rows: u64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(total_rows), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {percent:>3}% eta {eta}")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        Self {
            inner,
            bar,
            started: Instant::now(),
            shown: false,
            rows: 0,
        }
    }

    /// The wrapped sink (the bar is cleared).
    pub fn into_inner(self) -> S {
        self.bar.finish_and_clear();
        self.inner
    }
}

impl<S: LogSink> LogSink for Progress<S> {
    fn push(&mut self, row: &[f64]) -> Result<(), SimError> {
        self.inner.push(row)?;
        self.rows += 1;
        if self.rows.is_multiple_of(16) {
            if !self.shown && self.started.elapsed() > Duration::from_secs(2) {
                self.bar.set_draw_target(ProgressDrawTarget::stderr());
                self.shown = true;
            }
            self.bar.set_position(self.rows);
        }
        Ok(())
    }
}

impl<S> std::fmt::Debug for Progress<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Progress")
            .field("rows", &self.rows)
            .finish()
    }
}
