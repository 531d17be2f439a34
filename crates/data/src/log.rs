//! The simulation log schema: the one definition of `log.csv`'s columns, used by the
//! simulator that writes it and by the report that reads it.
//!
//! Columns, in this order (the first 17 and the rotor and setpoint groups are a
//! contract; later columns may be added):
//!
//! | column | meaning | unit |
//! |---|---|---|
//! | `t` | model time | s |
//! | `x,y,z` | position of the centre of mass, NED (altitude = −z) | m |
//! | `vx,vy,vz` | velocity, NED | m/s |
//! | `qw,qx,qy,qz` | attitude `q_ned_from_frd`, Hamilton, scalar first | – |
//! | `roll,pitch,yaw` | Euler ZYX angles of the attitude | rad |
//! | `p,q,r` | body rates, FRD | rad/s |
//! | `omega_1..omega_N` | rotor speeds | rad/s |
//! | `x_sp,y_sp,z_sp,yaw_sp` | position (NED) and yaw setpoints, when a position controller runs | m, rad |
//! | `omega_cmd_1..omega_cmd_N` | commanded rotor speeds (after clamping to the limits) | rad/s |
//! | `thrust_sp` | collective thrust setpoint (cascade) | N |
//! | `roll_sp,pitch_sp` | attitude setpoint, Euler ZYX (cascade) | rad |
//! | `wind_x,wind_y,wind_z` | wind velocity, NED | m/s |
//! | `vx_sp,vy_sp,vz_sp,yaw_rate_sp` | velocity setpoint, when velocity setpoints are used | m/s, rad/s |
//! | `p_sp,q_sp,r_sp` | body-rate setpoint, when rate setpoints are used | rad/s |
//! | `rc_roll_us,rc_pitch_us,rc_throttle_us,rc_yaw_us` | RC channel commands, for a vehicle commanded by RC channels (identified vehicles) | µs |
//! | `wind_est_x,wind_est_y` | estimated horizontal wind, NED, when a gust estimator runs | m/s |
//!
//! The file itself is written and read by [`crate::csv`]; a log's size on disk is
//! estimated by [`LogLayout::estimated_bytes`].

use crate::Table;

/// Names of the fixed columns.
pub mod col {
    /// Model time \[s\].
    pub const T: &str = "t";
    /// North position \[m\].
    pub const X: &str = "x";
    /// East position \[m\].
    pub const Y: &str = "y";
    /// Down position \[m\].
    pub const Z: &str = "z";
    /// North velocity \[m/s\].
    pub const VX: &str = "vx";
    /// East velocity \[m/s\].
    pub const VY: &str = "vy";
    /// Down velocity \[m/s\].
    pub const VZ: &str = "vz";
    /// Roll angle \[rad\].
    pub const ROLL: &str = "roll";
    /// Pitch angle \[rad\].
    pub const PITCH: &str = "pitch";
    /// Yaw angle \[rad\].
    pub const YAW: &str = "yaw";
    /// Roll rate \[rad/s\].
    pub const P: &str = "p";
    /// Pitch rate \[rad/s\].
    pub const Q: &str = "q";
    /// Yaw rate \[rad/s\].
    pub const R: &str = "r";
    /// North position setpoint \[m\].
    pub const X_SP: &str = "x_sp";
    /// East position setpoint \[m\].
    pub const Y_SP: &str = "y_sp";
    /// Down position setpoint \[m\].
    pub const Z_SP: &str = "z_sp";
    /// Yaw setpoint \[rad\].
    pub const YAW_SP: &str = "yaw_sp";
    /// Prefix of the rotor-speed columns `omega_1..omega_N` \[rad/s\].
    pub const OMEGA_PREFIX: &str = "omega_";
    /// Prefix of the commanded rotor-speed columns `omega_cmd_1..` \[rad/s\].
    pub const OMEGA_CMD_PREFIX: &str = "omega_cmd_";
}

/// One column of the schema.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ColumnSpec {
    /// Header name.
    pub name: String,
    /// Unit (`s`, `m`, `rad/s`, ...; `1` for dimensionless).
    pub unit: &'static str,
}

/// Which optional groups a log has: the schema of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogLayout {
    /// Number of rotors N.
    pub n_rotors: usize,
    /// Whether a position controller runs (setpoint and cascade columns present).
    pub position: bool,
    /// Whether velocity-level setpoints are used (`vx_sp, vy_sp, vz_sp, yaw_rate_sp`).
    pub velocity: bool,
    /// Whether body-rate setpoints are used (`p_sp, q_sp, r_sp`).
    pub rate: bool,
    /// Whether the vehicle takes RC channel commands (`rc_roll_us` ... `rc_yaw_us`).
    pub rc: bool,
    /// Whether a gust estimator runs (`wind_est_x, wind_est_y`).
    pub gust: bool,
}

/// The values of one log row, before they are laid out in column order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogSample<'a> {
    /// Model time \[s\].
    pub t: f64,
    /// Position, NED \[m\].
    pub p_ned: [f64; 3],
    /// Velocity, NED \[m/s\].
    pub v_ned: [f64; 3],
    /// Attitude `q_ned_from_frd` as `[w, x, y, z]`.
    pub q_wxyz: [f64; 4],
    /// Euler ZYX `[roll, pitch, yaw]` \[rad\].
    pub euler_rpy: [f64; 3],
    /// Body rates, FRD \[rad/s\].
    pub w_frd: [f64; 3],
    /// Rotor speeds (N values) \[rad/s\].
    pub omega_rad_s: &'a [f64],
    /// Position (NED, m) and yaw (rad) setpoint, when a position controller runs.
    pub pose_sp: Option<[f64; 4]>,
    /// Commanded rotor speeds (N values) \[rad/s\].
    pub omega_cmd_rad_s: &'a [f64],
    /// Cascade `[thrust_sp (N), roll_sp (rad), pitch_sp (rad)]`, with a position controller.
    pub attitude_sp: Option<[f64; 3]>,
    /// Wind velocity, NED \[m/s\].
    pub wind_ned: [f64; 3],
    /// Velocity (NED, m/s) and yaw-rate (rad/s) setpoint, at the velocity level.
    pub velocity_sp: Option<[f64; 4]>,
    /// Body-rate setpoint (FRD, rad/s), at the rate level.
    pub rate_sp: Option<[f64; 3]>,
    /// RC channel commands (roll, pitch, throttle, yaw) \[µs\], for an RC-commanded vehicle.
    pub rc_us: Option<[f64; 4]>,
    /// Estimated horizontal wind, NED \[m/s\].
    pub wind_est: Option<[f64; 2]>,
}

const STATE: [(&str, &str); 17] = [
    ("t", "s"),
    ("x", "m"),
    ("y", "m"),
    ("z", "m"),
    ("vx", "m/s"),
    ("vy", "m/s"),
    ("vz", "m/s"),
    ("qw", "1"),
    ("qx", "1"),
    ("qy", "1"),
    ("qz", "1"),
    ("roll", "rad"),
    ("pitch", "rad"),
    ("yaw", "rad"),
    ("p", "rad/s"),
    ("q", "rad/s"),
    ("r", "rad/s"),
];
const POSE_SP: [(&str, &str); 4] = [
    ("x_sp", "m"),
    ("y_sp", "m"),
    ("z_sp", "m"),
    ("yaw_sp", "rad"),
];
const ATTITUDE_SP: [(&str, &str); 3] =
    [("thrust_sp", "N"), ("roll_sp", "rad"), ("pitch_sp", "rad")];
const WIND: [(&str, &str); 3] = [("wind_x", "m/s"), ("wind_y", "m/s"), ("wind_z", "m/s")];
const VELOCITY_SP: [(&str, &str); 4] = [
    ("vx_sp", "m/s"),
    ("vy_sp", "m/s"),
    ("vz_sp", "m/s"),
    ("yaw_rate_sp", "rad/s"),
];
const RATE_SP: [(&str, &str); 3] = [("p_sp", "rad/s"), ("q_sp", "rad/s"), ("r_sp", "rad/s")];
const WIND_EST: [(&str, &str); 2] = [("wind_est_x", "m/s"), ("wind_est_y", "m/s")];
const RC: [(&str, &str); 4] = [
    ("rc_roll_us", "us"),
    ("rc_pitch_us", "us"),
    ("rc_throttle_us", "us"),
    ("rc_yaw_us", "us"),
];

/// `omega_k` (1-based rotor number).
#[must_use]
pub fn omega_column(k: usize) -> String {
    format!("{}{k}", col::OMEGA_PREFIX)
}

/// The rotor number `k` of a rotor-speed column `omega_k`, else `None`
/// (`omega_cmd_k` is not a rotor-speed column).
#[must_use]
pub fn rotor_number(name: &str) -> Option<usize> {
    name.strip_prefix(col::OMEGA_PREFIX)?.parse().ok()
}

impl LogLayout {
    /// The columns in order, with units.
    #[must_use]
    pub fn columns(&self) -> Vec<ColumnSpec> {
        let spec = |(name, unit): &(&str, &'static str)| ColumnSpec {
            name: (*name).to_string(),
            unit,
        };
        let n = self.n_rotors;
        let mut c: Vec<ColumnSpec> = STATE.iter().map(spec).collect();
        c.extend((1..=n).map(|i| ColumnSpec {
            name: omega_column(i),
            unit: "rad/s",
        }));
        if self.position {
            c.extend(POSE_SP.iter().map(spec));
        }
        c.extend((1..=n).map(|i| ColumnSpec {
            name: format!("{}{i}", col::OMEGA_CMD_PREFIX),
            unit: "rad/s",
        }));
        if self.position {
            c.extend(ATTITUDE_SP.iter().map(spec));
        }
        c.extend(WIND.iter().map(spec));
        if self.velocity {
            c.extend(VELOCITY_SP.iter().map(spec));
        }
        if self.rate {
            c.extend(RATE_SP.iter().map(spec));
        }
        if self.rc {
            c.extend(RC.iter().map(spec));
        }
        if self.gust {
            c.extend(WIND_EST.iter().map(spec));
        }
        c
    }

    /// The column names in order.
    #[must_use]
    pub fn names(&self) -> Vec<String> {
        self.columns().into_iter().map(|c| c.name).collect()
    }

    /// An empty [`Table`] with this layout's names and units.
    #[must_use]
    pub fn table(&self) -> Table {
        let (names, units) = self
            .columns()
            .into_iter()
            .map(|c| (c.name, c.unit.to_string()))
            .unzip();
        // The schema's names are unique by construction.
        Table::with_units(names, units).unwrap_or_default()
    }

    /// Number of columns.
    #[must_use]
    pub fn width(&self) -> usize {
        17 + 2 * self.n_rotors
            + if self.position { 7 } else { 0 }
            + 3
            + if self.velocity { 4 } else { 0 }
            + if self.rate { 3 } else { 0 }
            + if self.rc { 4 } else { 0 }
            + if self.gust { 2 } else { 0 }
    }

    /// Lay `s` out in column order into `row` (cleared first). The rotor slices give
    /// the first N values; missing optional groups are skipped as the layout says.
    pub fn fill_row(&self, s: &LogSample<'_>, row: &mut Vec<f64>) {
        let n = self.n_rotors;
        row.clear();
        row.push(s.t);
        row.extend_from_slice(&s.p_ned);
        row.extend_from_slice(&s.v_ned);
        row.extend_from_slice(&s.q_wxyz);
        row.extend_from_slice(&s.euler_rpy);
        row.extend_from_slice(&s.w_frd);
        row.extend_from_slice(&s.omega_rad_s[..n.min(s.omega_rad_s.len())]);
        if self.position {
            row.extend_from_slice(&s.pose_sp.unwrap_or([f64::NAN; 4]));
        }
        row.extend_from_slice(&s.omega_cmd_rad_s[..n.min(s.omega_cmd_rad_s.len())]);
        if self.position {
            row.extend_from_slice(&s.attitude_sp.unwrap_or([f64::NAN; 3]));
        }
        row.extend_from_slice(&s.wind_ned);
        if self.velocity {
            row.extend_from_slice(&s.velocity_sp.unwrap_or([f64::NAN; 4]));
        }
        if self.rate {
            row.extend_from_slice(&s.rate_sp.unwrap_or([f64::NAN; 3]));
        }
        if self.rc {
            row.extend_from_slice(&s.rc_us.unwrap_or([f64::NAN; 4]));
        }
        if self.gust {
            row.extend_from_slice(&s.wind_est.unwrap_or([f64::NAN; 2]));
        }
    }

    /// Recognise the layout of a log from its header (reader side): the 17 state
    /// columns first, rotors counted from `omega_k`, setpoints from `x_sp`.
    ///
    /// # Errors
    /// A one-line reason naming the first column that does not fit the schema.
    pub fn from_header(names: &[String]) -> Result<Self, String> {
        for (i, (want, _)) in STATE.iter().enumerate() {
            match names.get(i) {
                Some(n) if n == want => {}
                Some(n) => return Err(format!("column {} is `{n}`, expected `{want}`", i + 1)),
                None => return Err(format!("missing column `{want}` (column {})", i + 1)),
            }
        }
        let n_rotors = names[17..]
            .iter()
            .take_while(|n| rotor_number(n).is_some())
            .count();
        let layout = Self {
            n_rotors,
            position: names.iter().any(|n| n == col::X_SP),
            velocity: names.iter().any(|n| n == "vx_sp"),
            rate: names.iter().any(|n| n == "p_sp"),
            rc: names.iter().any(|n| n == "rc_roll_us"),
            gust: names.iter().any(|n| n == "wind_est_x"),
        };
        let want = layout.names();
        for (i, w) in want.iter().enumerate() {
            if names.get(i) != Some(w) {
                return Err(format!(
                    "column {} is `{}`, expected `{w}` (a log with {n_rotors} rotors)",
                    i + 1,
                    names.get(i).map_or("(none)", String::as_str)
                ));
            }
        }
        Ok(layout)
    }

    /// Estimated size of a log of `rows` rows on disk \[bytes\]: the header plus
    /// 22 bytes per value (a comma and up to 21 characters: Rust's shortest
    /// round-trip form of a double is at most 17 significant digits, a sign, a
    /// decimal point and an exponent-free magnitude of a few digits in SI units).
    #[must_use]
    pub fn estimated_bytes(&self, rows: u64) -> u64 {
        let header: u64 = self.names().iter().map(|n| n.len() as u64 + 1).sum();
        header.saturating_add(rows.saturating_mul(22 * self.width() as u64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_names_width_and_header_round_trip() {
        for (n, position) in [(4, true), (6, false), (8, true)] {
            let l = LogLayout {
                n_rotors: n,
                position,
                velocity: false,
                rate: false,
                rc: false,
                gust: false,
            };
            let names = l.names();
            assert_eq!(names.len(), l.width());
            assert_eq!(LogLayout::from_header(&names), Ok(l));
            assert_eq!(l.table().columns(), names.as_slice());
        }
        let l = LogLayout {
            n_rotors: 4,
            position: true,
            velocity: false,
            rate: false,
            rc: false,
            gust: false,
        };
        let names = l.names();
        assert_eq!(names[17], "omega_1");
        assert_eq!(names[21], "x_sp");
        assert_eq!(names[25], "omega_cmd_1");
        assert_eq!(
            names[29..],
            [
                "thrust_sp",
                "roll_sp",
                "pitch_sp",
                "wind_x",
                "wind_y",
                "wind_z"
            ]
        );
        assert_eq!(l.table().unit("omega_3"), Some("rad/s"));
        assert_eq!(rotor_number("omega_cmd_1"), None);
        assert_eq!(rotor_number("omega_12"), Some(12));
        let mut bad = names.clone();
        bad[2] = "lat".into();
        assert_eq!(
            LogLayout::from_header(&bad),
            Err("column 3 is `lat`, expected `y`".into())
        );
    }

    /// Write → read: a log written with the schema's table and the CSV writer reads back
    /// with the same layout (from its header), names and bits.
    #[test]
    fn write_read_round_trip() {
        let l = LogLayout {
            n_rotors: 6,
            position: true,
            velocity: true,
            rate: true,
            rc: false,
            gust: false,
        };
        let mut t = l.table();
        let row: Vec<f64> = (0..l.width())
            .map(|i| (i as f64).sqrt() * -1.5e-3)
            .collect();
        assert!(t.push_row(&row));
        assert!(t.push_row(&vec![f64::NAN; l.width()]));
        let back = crate::csv::parse("log.csv", &t.to_csv_string()).unwrap();
        assert_eq!(LogLayout::from_header(back.columns()), Ok(l));
        let got = back.row(0).unwrap();
        assert!(
            got.iter()
                .zip(&row)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert!(back.row(1).unwrap().iter().all(|v| v.is_nan()));
    }

    #[test]
    fn fill_row_follows_the_columns() {
        let l = LogLayout {
            n_rotors: 4,
            position: true,
            velocity: false,
            rate: false,
            rc: false,
            gust: false,
        };
        let omega = [1.0, 2.0, 3.0, 4.0, 99.0];
        let s = LogSample {
            t: 0.5,
            p_ned: [1.0, 2.0, 3.0],
            v_ned: [4.0, 5.0, 6.0],
            q_wxyz: [1.0, 0.0, 0.0, 0.0],
            euler_rpy: [0.1, 0.2, 0.3],
            w_frd: [7.0, 8.0, 9.0],
            omega_rad_s: &omega,
            pose_sp: Some([10.0, 11.0, 12.0, 13.0]),
            omega_cmd_rad_s: &omega,
            attitude_sp: Some([14.0, 15.0, 16.0]),
            wind_ned: [17.0, 18.0, 19.0],
            velocity_sp: None,
            rc_us: None,
            wind_est: None,
            rate_sp: None,
        };
        let mut row = Vec::new();
        l.fill_row(&s, &mut row);
        let names = l.names();
        assert_eq!(row.len(), names.len());
        let at = |n: &str| row[names.iter().position(|c| c == n).unwrap()];
        assert_eq!(at("yaw"), 0.3);
        assert_eq!(at("omega_4"), 4.0);
        assert_eq!(at("yaw_sp"), 13.0);
        assert_eq!(at("omega_cmd_1"), 1.0);
        assert_eq!(at("pitch_sp"), 16.0);
        assert_eq!(at("wind_z"), 19.0);
        assert!(l.estimated_bytes(1000) > 1000 * 22 * 32);
    }
}
