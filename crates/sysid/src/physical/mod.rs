//! Physical parameters from bench experiments: rotor thrust and torque coefficients from a
//! stand table ([`stand`], seed `002_a62f4c029c233bfd.txt` §3.2.2.1, eq. 3.1, Table 3.1),
//! lift and drag factors ([`factors`], seed `003_b9555e79c69d0d6d.txt` §3.1, §4.1, eq. 2),
//! and moments of inertia from pendulum periods ([`pendulum`], seed 002 §3.2.2.2,
//! eqs. 3.3–3.6, Table 3.3).

pub mod factors;
pub mod pendulum;
pub mod stand;

pub use factors::{DragFactor, LiftFactor, drag_factor, lift_factor, moment_from_scale};
pub use pendulum::{
    annulus_inertia, bifilar_inertia, period_from_count, support_inertia_seed002, trifilar_inertia,
};
pub use stand::{
    RowStatus, StandFit, StandOptions, StandRow, StandRowFit, stand_coefficients,
    stand_rows_from_table,
};

/// Standard gravity \[m/s²\] (seed 002 §3.2.2.2 uses 9.8065).
pub const G0_M_S2: f64 = 9.80665;
