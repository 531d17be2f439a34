//! The testbed file (`kind = "gimbal_testbed"`): the shipped file, write → read,
//! and one-line errors naming the key.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use rotorlab_vehicle::GimbalTestbed;
use rotorlab_vehicle::testbed::file::TestbedFile;
use rotorlab_vehicle::testbed::{BUILTIN_TESTBEDS, RingParams};

const SHIPPED: &str = include_str!("../../../vehicles/iris-plus-testbed.toml");
const SRC: &str = "vehicles/iris-plus-testbed.toml";

/// The shipped file loads: the IRIS+ of vehicles/iris-plus.toml inside rings whose
/// inertias are eq. 3.8 of its numbers (I_Azz = 2.737·0.5², I_Byy = ½·2.464·0.45² +
/// ½·0.784·0.9² kg·m²; tolerance 1e-15), friction zero, pivot at the origin.
#[test]
fn shipped_file_loads_with_eq_3_8_inertias() {
    let t = GimbalTestbed::from_toml_str(SRC, SHIPPED).unwrap();
    assert_eq!(t.name(), "iris-plus-testbed");
    assert_eq!(t.vehicle().name(), "iris-plus");
    assert_eq!(BUILTIN_TESTBEDS[0].0, "iris-plus-testbed");
    assert_eq!(GimbalTestbed::builtin("iris-plus-testbed").unwrap(), t);
    let p = t.inertias();
    assert!((p.a[(2, 2)] - 2.737 * 0.25).abs() < 1e-15);
    let i_byy = 0.5 * 2.464 * 0.2025 + 0.5 * 0.784 * 0.81;
    assert!((p.b[(1, 1)] - i_byy).abs() < 1e-15);
    assert_eq!(p.c, *t.vehicle().inertia_kg_m2());
    assert_eq!(*t.friction_nm_s_per_rad(), nalgebra::Vector3::zeros());
    assert_eq!(*t.pivot_ned_m(), nalgebra::Vector3::zeros());
    assert!(
        t.sources()
            .iter()
            .any(|s| s.starts_with("outer_ring.mass_kg: assumed"))
    );
}

/// Write → read: the writer's text parses to an equal file and an equal testbed
/// (exact: the writer prints shortest round-trip numbers).
#[test]
fn write_read_round_trip() {
    let f: TestbedFile = toml::from_str(SHIPPED).unwrap();
    let text = f.to_toml_string().unwrap();
    let back: TestbedFile = toml::from_str(&text).unwrap();
    assert_eq!(back, f);
    let mut bare = f.clone();
    bare.format = None;
    bare.friction = None;
    bare.sources.retain(|s| !s.starts_with("friction:"));
    let text = bare.to_toml_string().unwrap();
    assert!(
        text.starts_with("format = \"rotorlab-testbed-1\""),
        "{text}"
    );
    let t = GimbalTestbed::from_toml_str("bare.toml", &text).unwrap();
    assert_eq!(
        t.inertias(),
        GimbalTestbed::from_file(&f, SRC).unwrap().inertias()
    );
    let r: RingParams = f.rings();
    assert_eq!(r.beam_inertia_coeff, 0.5);
}

/// `text` with `from` replaced by `to` (which must occur once in the shipped file).
fn edited(from: &str, to: &str) -> String {
    assert_eq!(SHIPPED.matches(from).count(), 1, "fixture: `{from}`");
    SHIPPED.replace(from, to)
}

fn error(text: &str) -> String {
    let e = GimbalTestbed::from_toml_str("bad.toml", text).unwrap_err();
    let s = e.to_string();
    assert!(!s.contains('\n'), "one line: {s}");
    assert!(s.starts_with("bad.toml"), "names the file: {s}");
    s
}

/// Every error is one line naming the file and the key (and its unit where the
/// key has one): syntax and types with line and column, unknown and missing keys,
/// wrong kind or format, unknown vehicle, out-of-range values, a ring B not inside
/// ring A, a number without its source, a wrongly shaped pivot.
#[test]
fn errors_are_one_line_and_name_the_key() {
    let cases: [(String, &[&str]); 12] = [
        (
            edited("radius_m = 0.50", "radius_m = \"big\""),
            &["bad.toml:", "outer_ring.radius_m", "(unit: m)"],
        ),
        (
            edited("mass_kg = 2.464", "mas_kg = 2.464"),
            &["inner_ring", "unknown field", "mas_kg"],
        ),
        (
            edited("radius_m = 0.45\n", ""),
            &["inner_ring.radius_m", "missing field"],
        ),
        (
            edited("kind = \"gimbal_testbed\"", "kind = \"hexapod\""),
            &["kind", "hexapod", "gimbal_testbed"],
        ),
        (
            edited(
                "format = \"rotorlab-testbed-1\"",
                "format = \"rotorlab-vehicle-1\"",
            ),
            &["format", "rotorlab-testbed-1"],
        ),
        (
            edited("vehicle = \"iris-plus\"", "vehicle = \"iris-minus\""),
            &["vehicle: no built-in vehicle named `iris-minus`"],
        ),
        (
            edited("mass_kg = 2.737", "mass_kg = -1.0"),
            &["outer_ring.mass_kg", "[0, 1000] kg", "-1"],
        ),
        (
            edited("radius_m = 0.45", "radius_m = 0.55"),
            &["inner_ring.radius_m", "smaller than outer_ring.radius_m"],
        ),
        (
            edited("  \"beam.mass_kg: assumed", "  \"beam mass: assumed"),
            &["sources", "`beam.mass_kg`"],
        ),
        (
            edited("yaw_nm_s_per_rad = 0.0", "yaw_nm_s_per_rad = -0.1"),
            &["friction.yaw_nm_s_per_rad", "≥ 0"],
        ),
        (
            edited("inertia_coeff = 0.5", "inertia_coeff = 2.0"),
            &["beam.inertia_coeff", "1/12"],
        ),
        (
            edited("pivot_ned_m = [0.0, 0.0, 0.0]", "pivot_ned_m = [0.0, 0.0]"),
            &["pivot_ned_m"],
        ),
    ];
    for (text, wanted) in &cases {
        let s = error(text);
        for w in *wanted {
            assert!(s.contains(w), "`{w}` missing from: {s}");
        }
    }
}

/// Several value problems are reported together, each with its key.
#[test]
fn every_value_problem_is_listed() {
    let text =
        edited("mass_kg = 2.737", "mass_kg = nan").replace("mass_kg = 0.784", "mass_kg = 2e3");
    let s = error(&text);
    assert!(
        s.contains("outer_ring.mass_kg: must be a finite number"),
        "{s}"
    );
    assert!(
        s.contains("beam.mass_kg: expected a mass in [0, 1000] kg, found 2000"),
        "{s}"
    );
}

/// An unknown built-in testbed name lists the available ones.
#[test]
fn unknown_builtin_testbed_lists_the_names() {
    let s = GimbalTestbed::builtin("nope").unwrap_err().to_string();
    assert!(s.contains("nope") && s.contains("iris-plus-testbed"), "{s}");
}

/// The shipped file with the value of its `n`-th `key = number` line replaced.
fn with_number(n: usize, v: f64) -> String {
    let lit = if v.is_nan() {
        "nan".to_string()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:e}")
    };
    let mut seen = 0;
    SHIPPED
        .lines()
        .map(|l| {
            let numeric = l
                .split_once(" = ")
                .is_some_and(|(_, r)| r.parse::<f64>().is_ok());
            if numeric {
                seen += 1;
                if seen == n + 1 {
                    let key = l.split_once(" = ").map(|(k, _)| k).unwrap_or_default();
                    return format!("{key} = {lit}\n");
                }
            }
            format!("{l}\n")
        })
        .collect()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]
    /// Any number of the shipped file replaced by any float (NaN, ±inf, huge,
    /// denormal): the loader never panics, an error is one line naming the file,
    /// and a testbed it accepts has a finite derivative at a tilted, turning state.
    #[test]
    fn mutated_numbers_are_accepted_or_one_line_errors(
        n in 0usize..9,
        v in proptest::num::f64::ANY,
    ) {
        match GimbalTestbed::from_toml_str("fuzz.toml", &with_number(n, v)) {
            Ok(t) => {
                let x = rotorlab_vehicle::TestbedState {
                    phi_c: 0.3,
                    theta_b: -0.2,
                    psi_a_dot: 0.5,
                    ..Default::default()
                };
                let d = t.derivative(
                    &x,
                    &[0.0; rotorlab_vehicle::MAX_ROTORS],
                    &rotorlab_vehicle::Environment::default(),
                );
                proptest::prop_assert!(d.ddq.iter().all(|a| a.is_finite()), "{:?}", d.ddq);
            }
            Err(e) => {
                let s = e.to_string();
                proptest::prop_assert!(s.starts_with("fuzz.toml") && !s.contains('\n'), "{}", s);
            }
        }
    }

    /// Deleting any line of the shipped file never panics; errors stay one line.
    #[test]
    fn deleted_lines_are_one_line_errors(line in 0usize..60) {
        let text: String = SHIPPED
            .lines()
            .enumerate()
            .filter(|(i, _)| *i != line)
            .map(|(_, l)| format!("{l}\n"))
            .collect();
        if let Err(e) = GimbalTestbed::from_toml_str("fuzz.toml", &text) {
            proptest::prop_assert!(!e.to_string().contains('\n'));
        }
    }
}

/// The mutation helper reaches the nine numeric lines of the shipped file (three
/// pivot entries are one array line, so: 2 + 2 + 2 + 3 friction = 9).
#[test]
fn mutation_helper_reaches_every_number() {
    for n in 0..9 {
        assert_ne!(with_number(n, 12345.0), format!("{SHIPPED}"), "line {n}");
        assert!(with_number(n, 12345.0).contains("= 1.2345e4"), "line {n}");
    }
    assert!(!with_number(9, 12345.0).contains("1.2345e4"));
}
