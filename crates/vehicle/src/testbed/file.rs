//! The testbed file: a rotor vehicle on the seed `002_a62f4c029c233bfd.txt` §3.3
//! gimbal, raw serde structures (`deny_unknown_fields`) and their validation.
//!
//! ```toml
//! format = "rotorlab-testbed-1"        # optional: what the file is (checked when present)
//! kind = "gimbal_testbed"              # required
//! name = "iris-plus-testbed"
//! description = "IRIS+ on the seed 002 gimbal"
//! vehicle = "iris-plus"                # the flown rotor vehicle, a built-in name
//! sources = [                          # one entry per number, starting with its key
//!   "outer_ring.mass_kg: ...", "outer_ring.radius_m: ...", "inner_ring.mass_kg: ...",
//!   "inner_ring.radius_m: ...", "beam.mass_kg: ...", "beam.inertia_coeff: ...",
//!   "friction: ...",                   # when a [friction] table is present
//! ]
//! pivot_ned_m = [0.0, 0.0, 0.0]        # optional: the fixed centre, NED (default origin)
//!
//! [outer_ring]                         # A, yaw: I_A = diag(½, ½, 1) m_A r_A²  (eq. 3.8)
//! mass_kg = 2.7
//! radius_m = 0.5
//!
//! [inner_ring]                         # B, pitch (eq. 3.8)
//! mass_kg = 2.5
//! radius_m = 0.45
//!
//! [beam]                               # along B's x diameter, length 2 r_B
//! mass_kg = 0.8
//! inertia_coeff = 0.5                  # I_beam = k m_beam (2 r_B)²: ½ eq. 3.8, 1/12 slender rod
//!
//! [friction]                           # optional: viscous bearing friction, default 0
//! roll_nm_s_per_rad = 0.0
//! pitch_nm_s_per_rad = 0.0
//! yaw_nm_s_per_rad = 0.0
//! ```
//!
//! Errors are one line naming the file and the key (`FILE:LINE:COL: KEY: message`
//! for syntax, types and unknown keys; `FILE: KEY: message; ...` for values).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::GimbalTestbed;
use super::rings::RingParams;
use crate::checker::Checker;
use crate::error::VehicleError;

/// The value of the optional `format` key of a testbed file.
pub const TESTBED_FORMAT: &str = "rotorlab-testbed-1";

/// The value of the required `kind` key of a gimbal testbed file.
pub const GIMBAL_TESTBED_KIND: &str = "gimbal_testbed";

/// A whole testbed file as written: a rotor vehicle on the seed 002 §3.3 gimbal,
/// ring data for eq. 3.8.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TestbedFile {
    /// What the file is: [`TESTBED_FORMAT`] (optional).
    #[serde(default)]
    pub format: Option<String>,
    /// The testbed kind: [`GIMBAL_TESTBED_KIND`].
    pub kind: String,
    /// Short name.
    pub name: String,
    /// One-line description.
    #[serde(default)]
    pub description: String,
    /// The flown rotor vehicle, a built-in name ([`crate::builtin`]).
    pub vehicle: String,
    /// Where every number comes from, one entry per key starting with `key:`.
    pub sources: Vec<String>,
    /// The fixed centre in NED \[m\] (default: the origin).
    #[serde(default, deserialize_with = "rotorlab_data::shape::option_array")]
    pub pivot_ned_m: Option<[f64; 3]>,
    /// Ring A (yaw).
    pub outer_ring: RingFile,
    /// Ring B (pitch).
    pub inner_ring: RingFile,
    /// The beam of ring B.
    pub beam: BeamFile,
    /// Bearing friction (default: none).
    #[serde(default)]
    pub friction: Option<FrictionFile>,
}

/// One ring: a thin circular hoop (seed 002 eq. 3.8).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RingFile {
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// Radius \[m\].
    pub radius_m: f64,
}

/// The beam across ring B's x diameter (seed 002 eq. 3.8).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BeamFile {
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// `k` in `I_beam = k m_beam (2 r_B)²` \[-\] (½ in eq. 3.8).
    pub inertia_coeff: f64,
}

/// Viscous friction of the three bearings, `Q_i = −b_i q̇_i` (an addition to seed
/// 002 eq. 3.21, which has none).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionFile {
    /// Roll bearing (C in B) `b_φ` [N·m·s/rad].
    #[serde(default)]
    pub roll_nm_s_per_rad: f64,
    /// Pitch bearing (B in A) `b_θ` [N·m·s/rad].
    #[serde(default)]
    pub pitch_nm_s_per_rad: f64,
    /// Yaw bearing (A in the frame) `b_ψ` [N·m·s/rad].
    #[serde(default)]
    pub yaw_nm_s_per_rad: f64,
}

impl TestbedFile {
    /// The file as TOML text (the writer of this format): `format` first; reading it
    /// back gives an equal `TestbedFile`.
    ///
    /// # Errors
    /// [`VehicleError::Infeasible`] if TOML cannot represent a value.
    pub fn to_toml_string(&self) -> Result<String, VehicleError> {
        let mut file = self.clone();
        file.format
            .get_or_insert_with(|| TESTBED_FORMAT.to_string());
        toml::to_string(&file).map_err(|e| VehicleError::Infeasible {
            what: "testbed file".into(),
            why: rotorlab_data::text::one_line(&e.to_string()),
        })
    }

    /// The ring parameters as written (unvalidated).
    #[must_use]
    pub fn rings(&self) -> RingParams {
        RingParams {
            outer_mass_kg: self.outer_ring.mass_kg,
            outer_radius_m: self.outer_ring.radius_m,
            inner_mass_kg: self.inner_ring.mass_kg,
            inner_radius_m: self.inner_ring.radius_m,
            beam_mass_kg: self.beam.mass_kg,
            beam_inertia_coeff: self.beam.inertia_coeff,
        }
    }
}

/// Keys that need a `sources` entry of their own.
const SOURCED_KEYS: [&str; 6] = [
    "outer_ring.mass_kg",
    "outer_ring.radius_m",
    "inner_ring.mass_kg",
    "inner_ring.radius_m",
    "beam.mass_kg",
    "beam.inertia_coeff",
];

/// Check every value of `f`, collecting the problems in `c`.
fn check(f: &TestbedFile, c: &mut Checker) {
    if let Some(fm) = f.format.as_deref()
        && fm != TESTBED_FORMAT
    {
        c.add(
            "format",
            format!(
                "`{}` is not a testbed file format (expected \"{TESTBED_FORMAT}\")",
                rotorlab_data::text::one_line(fm)
            ),
        );
    }
    if f.kind != GIMBAL_TESTBED_KIND {
        c.add(
            "kind",
            format!(
                "`{}` is not a testbed kind (expected \"{GIMBAL_TESTBED_KIND}\")",
                rotorlab_data::text::one_line(&f.kind)
            ),
        );
    }
    if let Err(why) = rotorlab_data::text::check_name(&f.name) {
        c.add("name", why);
    }
    let mut keys: Vec<&str> = SOURCED_KEYS.to_vec();
    if f.friction.is_some() {
        keys.push("friction");
    }
    for key in keys {
        let prefix = format!("{key}:");
        if !f
            .sources
            .iter()
            .any(|s| s.trim_start().starts_with(&prefix))
        {
            c.add(
                "sources",
                format!("no entry for `{key}` (an entry starting with \"{prefix}\" citing the seed, or `assumed: why`)"),
            );
        }
    }
    let mass = |v: f64| (0.0..=1e3).contains(&v);
    let radius = |v: f64| v > 0.0 && v <= 10.0;
    c.number(
        "outer_ring.mass_kg",
        f.outer_ring.mass_kg,
        mass,
        "a mass in [0, 1000] kg",
    );
    c.number(
        "inner_ring.mass_kg",
        f.inner_ring.mass_kg,
        mass,
        "a mass in [0, 1000] kg",
    );
    c.number(
        "beam.mass_kg",
        f.beam.mass_kg,
        mass,
        "a mass in [0, 1000] kg",
    );
    let ra = c.number(
        "outer_ring.radius_m",
        f.outer_ring.radius_m,
        radius,
        "a radius in (0, 10] m",
    );
    let rb = c.number(
        "inner_ring.radius_m",
        f.inner_ring.radius_m,
        radius,
        "a radius in (0, 10] m",
    );
    if ra && rb && f.inner_ring.radius_m >= f.outer_ring.radius_m {
        c.add(
            "inner_ring.radius_m",
            format!(
                "{} m must be smaller than outer_ring.radius_m = {} m (ring B turns inside ring A)",
                f.inner_ring.radius_m, f.outer_ring.radius_m
            ),
        );
    }
    c.number(
        "beam.inertia_coeff",
        f.beam.inertia_coeff,
        |v| (0.0..=0.5).contains(&v),
        "a coefficient in [0, 0.5] (0.5 as seed 002 eq. 3.8, 1/12 for a slender rod)",
    );
    if let Some(fr) = &f.friction {
        for (axis, b) in [
            ("roll", fr.roll_nm_s_per_rad),
            ("pitch", fr.pitch_nm_s_per_rad),
            ("yaw", fr.yaw_nm_s_per_rad),
        ] {
            c.number(
                &format!("friction.{axis}_nm_s_per_rad"),
                b,
                |v| v >= 0.0,
                "a coefficient ≥ 0 (N·m·s/rad)",
            );
        }
    }
    if let Some(p) = f.pivot_ned_m {
        for (k, v) in p.iter().enumerate() {
            c.number(
                &format!("pivot_ned_m[{k}]"),
                *v,
                |_| true,
                "a finite position (m)",
            );
        }
    }
}

impl GimbalTestbed {
    /// Parse and validate a testbed file's text; `source_name` names it in errors.
    /// The vehicle is looked up among the built-in vehicles ([`crate::builtin`]).
    ///
    /// # Errors
    /// [`VehicleError::Parse`] (syntax, types, unknown or missing keys) or
    /// [`VehicleError::Invalid`] (values; an unknown `vehicle` is named by that key).
    pub fn from_toml_str(source_name: &str, text: &str) -> Result<Self, VehicleError> {
        let file: TestbedFile = crate::toml_de::from_str(source_name, text)?;
        Self::from_file(&file, source_name)
    }

    /// Validate a parsed testbed file ([`GimbalTestbed::from_toml_str`]).
    ///
    /// # Errors
    /// [`VehicleError::Invalid`] listing every problem with its key.
    pub fn from_file(file: &TestbedFile, source_name: &str) -> Result<Self, VehicleError> {
        let mut c = Checker {
            problems: Vec::new(),
        };
        check(file, &mut c);
        let vehicle = match crate::builtin::load(&file.vehicle) {
            Ok(v) => Some(v),
            Err(e) => {
                c.add("vehicle", rotorlab_data::text::one_line(&e.to_string()));
                None
            }
        };
        let (Some(vehicle), true) = (vehicle, c.problems.is_empty()) else {
            return Err(VehicleError::Invalid {
                source_name: source_name.to_string(),
                problems: c.problems,
            });
        };
        let rings = file.rings();
        let fr = file.friction.clone().unwrap_or_default();
        let friction = Vector3::new(
            fr.roll_nm_s_per_rad,
            fr.pitch_nm_s_per_rad,
            fr.yaw_nm_s_per_rad,
        );
        let mut t = GimbalTestbed::new(
            &file.name,
            vehicle,
            rings.inertia_a(),
            rings.inertia_b(),
            friction,
        )
        .map_err(|e| match e {
            VehicleError::Invalid { problems, .. } => VehicleError::Invalid {
                source_name: source_name.to_string(),
                problems,
            },
            other => other,
        })?;
        t.description = file.description.clone();
        t.sources = file.sources.clone();
        Ok(t.with_pivot_ned(Vector3::from(file.pivot_ned_m.unwrap_or([0.0; 3]))))
    }
}
