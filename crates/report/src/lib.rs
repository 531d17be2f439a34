//! Figures of rotorlab data as PNG and SVG, drawn with `plotters`.
//!
//! Compute and draw apart (DESIGN.md, "API habits"): the other crates compute,
//! this crate draws plain data structs and knows none of their types; the
//! `rotorlab` CLI converts into them.
//!
//! * Simulation logs: [`LogTable`] (named columns, the simulator's `log.csv`
//!   layout) → [`plot_log`] (position, altitude, attitude, rates, rotors,
//!   3-D path) or [`plot_path3d`] alone.
//! * Linear analysis: [`BodeData`] → [`plot_bode`] (with a coherence panel for measured
//!   responses: [`plot_bode_with_coherence`]), [`NyquistData`] →
//!   [`plot_nyquist`], [`RootLocusData`] → [`plot_root_locus`],
//!   [`TimeResponseData`] → [`plot_time_response`].
//!
//! Every figure is written twice, `<stem>.png` and `<stem>.svg`, each first
//! under a hidden temporary name in the same directory and then renamed
//! (atomic replacement). Text uses DejaVu Sans embedded in the binary
//! (plotters' `ab_glyph` renderer), so no system font is needed.
//!
//! Data policy, common to all figures: NaN and ±∞ samples are left out and
//! break their line; series with no finite sample are not drawn (log figures
//! name them in a note); long lines are decimated to
//! [`PlotOptions::max_points_per_series`] points with [`decimate_min_max`];
//! axis ranges get a 5 % margin and never a zero height.
#![deny(missing_docs)]

mod atomic;
mod bode;
mod error;
mod font;
mod legend;
mod log_figures;
mod log_table;
mod nyquist;
mod options;
mod panel;
mod path3d;
mod plane;
mod range;
mod rlocus;
mod series;
mod style;
mod timeresp;

pub use bode::{
    BodeCurve, BodeData, CoherenceCurve, GainMarginMarker, PhaseMarginMarker, plot_bode,
    plot_bode_with_coherence,
};
pub use error::ReportError;
pub use log_figures::{LOG_FIGURE_STEMS, REQUIRED_LOG_COLUMNS, plot_log};
pub use log_table::LogTable;
pub use nyquist::{NyquistCurve, NyquistData, plot_nyquist};
pub use options::{FigureFiles, PlotOptions};
pub use path3d::plot_path3d;
pub use plane::ComplexView;
pub use rlocus::{Asymptotes, HighlightedPoles, RootLocusData, SPoint, plot_root_locus};
pub use series::decimate_min_max;
pub use timeresp::{TimeResponseData, TimeSeries, plot_time_response};
