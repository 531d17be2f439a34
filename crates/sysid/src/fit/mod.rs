//! Transfer-function-with-delay fits to frequency responses (seed
//! `001_4e85cbc9babbdfaf.txt` §3.2.1 model form, §3.5 CIFER fit), by Tischler's cost
//! ([`cost`]) and a small Levenberg–Marquardt solver ([`lm`]) started from Levy's linear
//! least squares ([`levy`]); the entry point is [`fit_tf`]. [`fit_tf_time`] fits the same
//! form to a time response (seed `000_0c5d9b5842edcee3.txt` §VI step responses).
//! [`fit_acah`] fits seed 001's structured ACAH model with Cramér–Rao bounds.

pub mod acah;
pub mod cost;
pub mod levy;
pub mod lm;
mod model_out;
mod tf_fit;
mod time_fit;

pub use acah::{
    ACAH_NAMES, AcahFit, AcahLongitudinal, CR_PERCENT_LIMIT, I_PERCENT_LIMIT, fit_acah,
};
pub use cost::{FitData, J_GOOD, W_G, W_P, coherence_weight};
pub use lm::{LmOptions, LmResult, levenberg_marquardt};
pub use tf_fit::{TfFit, TfFitOptions, fit_tf};
pub use time_fit::{TimeFit, TimeFitOptions, fit_tf_time, fit_tf_time_records};
