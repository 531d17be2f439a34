//! Thrust and torque coefficients from a motor-propeller stand table (seed
//! `002_a62f4c029c233bfd.txt` §3.2.2.1, eq. 3.1, Table 3.1).
//!
//! Per row, with `n` in rev/s (`n = rpm/60`), `ω = 2πn` rad/s and propeller diameter `d`:
//!
//! ```text
//! C_T = T/(ρ n² d⁴),   C_Q = Q/(ρ n² d⁵)        (seed 002 eq. 3.1, "K_t", "K_d")
//! k_T = T/ω²,          k_Q = Q/ω²               (SI: T = k_T ω², Q = k_Q ω²)
//! ```
//!
//! The table's coefficients reproduce with `ρ = 1.225 kg/m³` and `d = 9.5 in = 0.2413 m`
//! to within the printed rounding (±0.001, tests). The table's "Drag" column, from the lever
//! balance `D × 235 mm = S × 130 mm` (eq. 3.2), is what eq. 3.1 divides by `ρn²d⁵`; a torque
//! coefficient needs a torque (N m) there, so the printed `K_d` is reproduced by passing
//! the column as `Q` as printed, whatever its unit.
//!
//! Rows are classified, never silently dropped ([`RowStatus`]): no thrust (`T ≤ 0` or
//! `rpm ≤ 0`), saturated (thrust not above the previous row's while the speed rose: Table
//! 3.1's last row), or outlier (`C_T`, respectively `C_Q`, more than `outlier_tolerance`
//! from the median over the rows with thrust). The fitted `k_T`, `k_Q` are least-squares
//! slopes through the origin over the used rows, `k = Σ F ω² / Σ ω⁴`; the reported `C_T`,
//! `C_Q` are the means over the used rows.

use rotorlab_data::Table;

use crate::SysidError;
use crate::record::column;

/// One row of a stand table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandRow {
    /// Rotor speed \[rev/min\].
    pub rpm: f64,
    /// Thrust `T` \[N\].
    pub thrust_n: f64,
    /// Torque `Q` \[N m\] (seed 002 Table 3.1: its "Drag" column, see the module docs).
    pub torque_n_m: f64,
}

/// Options of [`stand_coefficients`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandOptions {
    /// Air density ρ \[kg/m³\] (ISA sea level 1.225, which reproduces seed 002 Table 3.1).
    pub rho_kg_m3: f64,
    /// Propeller diameter `d` \[m\] (seed 002: 9.5 in = 0.2413 m).
    pub diameter_m: f64,
    /// Relative distance from the median beyond which a row is an outlier.
    pub outlier_tolerance: f64,
}

impl Default for StandOptions {
    /// ρ = 1.225 kg/m³, d = 0.2413 m (seed 002 §3.2.2.1), outliers beyond 10 %.
    fn default() -> Self {
        Self {
            rho_kg_m3: 1.225,
            diameter_m: 9.5 * 0.0254,
            outlier_tolerance: 0.10,
        }
    }
}

/// Why a row is, or is not, used for a coefficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowStatus {
    /// Used.
    Used,
    /// No thrust or no speed (`T ≤ 0`, `Q ≤ 0` for the torque, or `rpm ≤ 0`).
    NoThrust,
    /// Thrust not above the previous row's although the speed rose.
    Saturated,
    /// Coefficient more than the tolerance away from the median.
    Outlier,
}

/// Per-row results.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandRowFit {
    /// Row index in the input, from 0.
    pub row: usize,
    /// Speed \[rev/s\].
    pub n_rev_s: f64,
    /// Speed \[rad/s\].
    pub omega_rad_s: f64,
    /// `C_T = T/(ρn²d⁴)` (NaN at zero speed).
    pub c_t: f64,
    /// `C_Q = Q/(ρn²d⁵)` (NaN at zero speed).
    pub c_q: f64,
    /// Status of the row for the thrust coefficient.
    pub thrust_status: RowStatus,
    /// Status of the row for the torque coefficient.
    pub torque_status: RowStatus,
}

/// Coefficients fitted to a stand table.
#[derive(Debug, Clone, PartialEq)]
pub struct StandFit {
    /// Every row, with its status.
    pub rows: Vec<StandRowFit>,
    /// Mean `C_T` over the rows used for thrust.
    pub c_t: f64,
    /// Mean `C_Q` over the rows used for torque.
    pub c_q: f64,
    /// `k_T = Σ T ω²/Σ ω⁴` \[N s²/rad²\] over the rows used for thrust.
    pub k_t_n_s2_per_rad2: f64,
    /// `k_Q = Σ Q ω²/Σ ω⁴` \[N m s²/rad²\] over the rows used for torque.
    pub k_q_n_m_s2_per_rad2: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Rows `rpm`, `thrust`, `torque` read from the named columns of a table (e.g. a CSV read
/// by `rotorlab_data::csv`).
///
/// # Errors
/// [`SysidError::MissingColumn`]; [`SysidError::Invalid`] naming the column and row of a
/// non-finite value.
pub fn stand_rows_from_table(
    table: &Table,
    rpm: &str,
    thrust: &str,
    torque: &str,
) -> Result<Vec<StandRow>, SysidError> {
    let cols = [
        column(table, rpm)?,
        column(table, thrust)?,
        column(table, torque)?,
    ];
    for (name, c) in [rpm, thrust, torque].iter().zip(&cols) {
        if let Some(i) = c.iter().position(|v| !v.is_finite()) {
            return Err(SysidError::invalid(
                format!("column `{name}`"),
                format!("row {i}: non-finite value {}", c[i]),
            ));
        }
    }
    Ok((0..table.n_rows())
        .map(|i| StandRow {
            rpm: cols[0][i],
            thrust_n: cols[1][i],
            torque_n_m: cols[2][i],
        })
        .collect())
}

/// Classify the rows and fit the coefficients (module documentation).
///
/// # Errors
/// [`SysidError::Invalid`] for bad options or non-finite values (naming the row);
/// [`SysidError::Fit`] when no row is usable for thrust or for torque.
pub fn stand_coefficients(rows: &[StandRow], opts: &StandOptions) -> Result<StandFit, SysidError> {
    crate::error::positive("rho_kg_m3", opts.rho_kg_m3)?;
    crate::error::positive("diameter_m", opts.diameter_m)?;
    crate::error::positive("outlier_tolerance", opts.outlier_tolerance)?;
    let (rho, d) = (opts.rho_kg_m3, opts.diameter_m);
    let mut out = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        if !(r.rpm.is_finite() && r.thrust_n.is_finite() && r.torque_n_m.is_finite()) {
            return Err(SysidError::invalid(
                format!("row {i}"),
                "rpm, thrust and torque must be finite",
            ));
        }
        let n = r.rpm / 60.0;
        let q = rho * n * n;
        let spinning = r.rpm > 0.0;
        let saturated = i > 0 && r.rpm > rows[i - 1].rpm && r.thrust_n <= rows[i - 1].thrust_n;
        let status = |value: f64| {
            if !spinning || value <= 0.0 {
                RowStatus::NoThrust
            } else if saturated {
                RowStatus::Saturated
            } else {
                RowStatus::Used
            }
        };
        out.push(StandRowFit {
            row: i,
            n_rev_s: n,
            omega_rad_s: std::f64::consts::TAU * n,
            c_t: if spinning {
                r.thrust_n / (q * d.powi(4))
            } else {
                f64::NAN
            },
            c_q: if spinning {
                r.torque_n_m / (q * d.powi(5))
            } else {
                f64::NAN
            },
            thrust_status: status(r.thrust_n),
            torque_status: status(r.torque_n_m),
        });
    }
    let spinning = |s: RowStatus| s != RowStatus::NoThrust;
    let med_t = median(
        out.iter()
            .filter(|r| spinning(r.thrust_status))
            .map(|r| r.c_t)
            .collect(),
    );
    let med_q = median(
        out.iter()
            .filter(|r| spinning(r.torque_status))
            .map(|r| r.c_q)
            .collect(),
    );
    for r in &mut out {
        if r.thrust_status == RowStatus::Used
            && (r.c_t / med_t - 1.0).abs() > opts.outlier_tolerance
        {
            r.thrust_status = RowStatus::Outlier;
        }
        if r.torque_status == RowStatus::Used
            && (r.c_q / med_q - 1.0).abs() > opts.outlier_tolerance
        {
            r.torque_status = RowStatus::Outlier;
        }
    }
    let fit = |pick: &dyn Fn(&StandRowFit) -> bool,
               coeff: &dyn Fn(&StandRowFit) -> f64,
               force: &dyn Fn(usize) -> f64,
               what: &str|
     -> Result<(f64, f64), SysidError> {
        let used: Vec<&StandRowFit> = out.iter().filter(|r| pick(r)).collect();
        if used.is_empty() {
            return Err(SysidError::Fit {
                message: format!("no row is usable for the {what} coefficient"),
            });
        }
        let mean = used.iter().map(|r| coeff(r)).sum::<f64>() / used.len() as f64;
        let num: f64 = used
            .iter()
            .map(|r| force(r.row) * r.omega_rad_s.powi(2))
            .sum();
        let den: f64 = used.iter().map(|r| r.omega_rad_s.powi(4)).sum();
        Ok((mean, num / den))
    };
    let (c_t, k_t) = fit(
        &|r| r.thrust_status == RowStatus::Used,
        &|r| r.c_t,
        &|i| rows[i].thrust_n,
        "thrust",
    )?;
    let (c_q, k_q) = fit(
        &|r| r.torque_status == RowStatus::Used,
        &|r| r.c_q,
        &|i| rows[i].torque_n_m,
        "torque",
    )?;
    Ok(StandFit {
        rows: out,
        c_t,
        c_q,
        k_t_n_s2_per_rad2: k_t,
        k_q_n_m_s2_per_rad2: k_q,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Seed 002 Table 3.1: PWM, RPM, Thrust, Drag, K_t, K_d as printed.
    const TABLE_3_1: [[f64; 6]; 11] = [
        [1000.0, 1354.0, 0.000, 0.000, 0.000, 0.000],
        [1100.0, 2009.0, 0.315, 0.025, 0.068, 0.023],
        [1200.0, 2665.0, 1.153, 0.091, 0.141, 0.046],
        [1300.0, 3320.0, 2.088, 0.168, 0.164, 0.055],
        [1400.0, 3975.0, 2.978, 0.229, 0.163, 0.052],
        [1500.0, 4631.0, 3.830, 0.284, 0.155, 0.048],
        [1600.0, 5286.0, 4.850, 0.376, 0.150, 0.048],
        [1700.0, 5941.0, 6.157, 0.503, 0.151, 0.051],
        [1800.0, 6596.0, 7.440, 0.589, 0.148, 0.049],
        [1900.0, 7252.0, 7.895, 0.635, 0.130, 0.043],
        [2000.0, 7907.0, 7.866, 0.614, 0.109, 0.035],
    ];

    fn rows() -> Vec<StandRow> {
        TABLE_3_1
            .iter()
            .map(|r| StandRow {
                rpm: r[1],
                thrust_n: r[2],
                torque_n_m: r[3],
            })
            .collect()
    }

    #[test]
    fn table_3_1_coefficients_reproduce() {
        // Every printed K_t and K_d of seed 002 Table 3.1 reproduces with ρ = 1.225 kg/m³ and
        // d = 0.2413 m to ±0.001 (three printed decimals; the 1100 row's K_d = 0.023 computes
        // to 0.0223, the largest difference).
        let fit = stand_coefficients(&rows(), &StandOptions::default()).unwrap();
        for (r, printed) in fit.rows.iter().zip(&TABLE_3_1).skip(1) {
            assert!(
                (r.c_t - printed[4]).abs() <= 0.001,
                "PWM {}: C_T {} vs {}",
                printed[0],
                r.c_t,
                printed[4]
            );
            assert!(
                (r.c_q - printed[5]).abs() <= 0.001,
                "PWM {}: C_Q {} vs {}",
                printed[0],
                r.c_q,
                printed[5]
            );
        }
    }

    #[test]
    fn idle_saturated_and_outlier_rows_are_reported() {
        let fit = stand_coefficients(&rows(), &StandOptions::default()).unwrap();
        let status: Vec<RowStatus> = fit.rows.iter().map(|r| r.thrust_status).collect();
        use RowStatus::{NoThrust, Outlier, Saturated, Used};
        // PWM 1000: no thrust; 2000: thrust falls (7.866 < 7.895 N); 1100 (C_T 0.068) and
        // 1900 (0.130) are > 10 % from the median 0.1494 of the ten spinning rows (1300, at
        // 0.1642, is 9.9 % above it and stays in).
        assert_eq!(
            status,
            vec![
                NoThrust, Outlier, Used, Used, Used, Used, Used, Used, Used, Outlier, Saturated
            ]
        );
        // Mean C_T of the seven used rows: (0.1407 + 0.1642 + 0.1634 + 0.1548 + 0.1505 +
        // 0.1512 + 0.1482)/7 = 0.1533 (to 5e-4); k_T = C_T ρ d⁴/(4π²) within 3 % of it.
        assert!((fit.c_t - 0.1533).abs() < 5e-4, "{}", fit.c_t);
        let k_from_c =
            fit.c_t * 1.225 * (9.5f64 * 0.0254).powi(4) / (4.0 * std::f64::consts::PI.powi(2));
        assert!(
            (fit.k_t_n_s2_per_rad2 / k_from_c - 1.0).abs() < 0.03,
            "{}",
            fit.k_t_n_s2_per_rad2
        );
        let none = [StandRow {
            rpm: 0.0,
            thrust_n: 0.0,
            torque_n_m: 0.0,
        }];
        let e = stand_coefficients(&none, &StandOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "fit: no row is usable for the thrust coefficient"
        );
    }

    #[test]
    fn rows_from_a_csv_table() {
        let t = rotorlab_data::csv::parse(
            "stand.csv",
            "rpm,thrust_n,torque_n_m\n3000,2.0,0.1\n4000,nan,0.2\n",
        )
        .unwrap();
        let e = stand_rows_from_table(&t, "rpm", "thrust_n", "torque_n_m").unwrap_err();
        assert_eq!(
            e.to_string(),
            "column `thrust_n`: row 1: non-finite value NaN"
        );
        assert!(matches!(
            stand_rows_from_table(&t, "rpm", "T", "torque_n_m"),
            Err(SysidError::MissingColumn { .. })
        ));
    }
}
