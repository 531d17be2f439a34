//! Units implied by the key-suffix naming convention of rotorlab files
//! (`mass_kg`, `inertia_kg_m2`, `thrust_coeff_n_per_rad2_s2`, ...), so that an
//! error about a key can say what unit the value is in.

/// Suffix → unit, longest suffixes first so `_kg_m2` wins over `_m2`.
const SUFFIXES: &[(&str, &str)] = &[
    ("_nm_s_per_rad", "N·m·s/rad"),
    ("_nm_per_rad2_s2", "N·m/(rad/s)²"),
    ("_n_per_rad2_s2", "N/(rad/s)²"),
    ("_n_per_m2_s2", "N/(m/s)²"),
    ("_n_per_m_s", "N/(m/s)"),
    ("_rad_s_per_unit", "rad/s per input unit"),
    ("_kg_m2", "kg·m²"),
    ("_rad_s2", "rad/s²"),
    ("_rad_s", "rad/s"),
    ("_deg_s", "deg/s"),
    ("_m_s2", "m/s²"),
    ("_m_s", "m/s"),
    ("_rpm", "rpm"),
    ("_deg", "deg"),
    ("_rad", "rad"),
    ("_hz", "Hz"),
    ("_kg", "kg"),
    ("_nm", "N·m"),
    ("_us", "µs"),
    ("_m", "m"),
    ("_s", "s"),
    ("_n", "N"),
];

/// The unit named by the suffix of the last segment of `key_path`
/// (e.g. `rotor[2].omega_max_rad_s` → `rad/s`), if the suffix is known.
#[must_use]
pub fn unit_of_key(key_path: &str) -> Option<&'static str> {
    let last = key_path.rsplit('.').next().unwrap_or(key_path);
    let last = last.split('[').next().unwrap_or(last);
    SUFFIXES
        .iter()
        .find(|(suffix, _)| last.ends_with(suffix))
        .map(|(_, unit)| *unit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_resolve() {
        assert_eq!(unit_of_key("mass_kg"), Some("kg"));
        assert_eq!(unit_of_key("inertia_kg_m2"), Some("kg·m²"));
        assert_eq!(unit_of_key("rotor[1].omega_max_rad_s"), Some("rad/s"));
        assert_eq!(
            unit_of_key("rotor_defaults.thrust_coeff_n_per_rad2_s2"),
            Some("N/(rad/s)²")
        );
        assert_eq!(unit_of_key("rotor[0].position_m[2]"), Some("m"));
        assert_eq!(unit_of_key("friction.yaw_nm_s_per_rad"), Some("N·m·s/rad"));
        assert_eq!(unit_of_key("name"), None);
    }
}
