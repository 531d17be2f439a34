//! `rotorlab check FILE...`: validate vehicle, scenario, model, gains and campaign
//! files, reporting every problem.

use std::path::Path;
use std::process::ExitCode;

use rotorlab_sim::Scenario;
use rotorlab_vehicle::VehicleParams;

/// What a file is, judged by its top-level keys.
#[derive(Debug, PartialEq, Eq)]
enum Kind {
    Vehicle,
    /// A vehicle of another kind (`kind = "identified" | "gimbal_testbed" | "linear_attitude"`,
    /// docs/vehicle-kinds.md).
    PlantVehicle,
    Scenario,
    /// LTI model file (`kind = "ss" | "tf" | "zpk"`, `rotorlab_lti::model_file`).
    Model,
    /// Gains file (`format = "rotorlab-gains-1"`, `rotorlab_control::gains_file`).
    Gains,
    /// Campaign file (`format = "rotorlab-campaign-1"`, `rotorlab_sim::campaign::file`).
    Campaign,
}

/// What the `format` key says, when the file has one: `Err` names an unknown format.
fn kind_from_format(format: &str) -> Result<Kind, String> {
    if format == rotorlab_vehicle::file::VEHICLE_FORMAT {
        Ok(Kind::Vehicle)
    } else if format == rotorlab_control::gains_file::GAINS_FORMAT {
        Ok(Kind::Gains)
    } else if format.starts_with("rotorlab-scenario-") {
        Ok(Kind::Scenario)
    } else if format.starts_with("rotorlab-model-") {
        Ok(Kind::Model)
    } else if format == rotorlab_sim::campaign::file::CAMPAIGN_FORMAT {
        Ok(Kind::Campaign)
    } else if format == rotorlab_vehicle::testbed::file::TESTBED_FORMAT {
        Ok(Kind::PlantVehicle)
    } else {
        Err(format!(
            "format: `{}` is not a format rotorlab knows (\"{}\", \"{}\", \"{}\", \"{}\")",
            rotorlab_data::text::one_line(format),
            rotorlab_vehicle::file::VEHICLE_FORMAT,
            rotorlab_control::gains_file::GAINS_FORMAT,
            rotorlab_sim::campaign::file::CAMPAIGN_FORMAT,
            rotorlab_vehicle::testbed::file::TESTBED_FORMAT
        ))
    }
}

/// The kind of a file: from its `format` key when present, else judged by its keys.
fn kind_of(text: &str) -> Option<Result<Kind, String>> {
    let table: toml::Table = toml::from_str(text).ok()?;
    if let Some(toml::Value::String(f)) = table.get("format") {
        return Some(kind_from_format(f));
    }
    guess_kind(&table).map(Ok)
}

fn guess_kind(table: &toml::Table) -> Option<Kind> {
    if table.contains_key("format") && table.contains_key("k") {
        return Some(Kind::Gains);
    }
    if let Some(toml::Value::String(k)) = table.get("kind")
        && ["ss", "tf", "zpk"].contains(&k.as_str())
    {
        return Some(Kind::Model);
    }
    if let Some(toml::Value::String(k)) = table.get("kind")
        && ["identified", "gimbal_testbed", "linear_attitude"].contains(&k.as_str())
    {
        return Some(Kind::PlantVehicle);
    }
    if table.contains_key("scenarios") {
        return Some(Kind::Campaign);
    }
    if table.contains_key("duration_s")
        || (table.contains_key("vehicle") && !table.contains_key("mass_kg"))
    {
        Some(Kind::Scenario)
    } else if table.contains_key("mass_kg") || table.contains_key("rotor") {
        Some(Kind::Vehicle)
    } else {
        None
    }
}

/// What checking one file found: problems (the file is refused) and warnings
/// (accepted, but probably not what was meant), each one line naming the file.
#[derive(Default)]
struct Findings {
    problems: Vec<String>,
    warnings: Vec<String>,
}

impl From<Vec<String>> for Findings {
    fn from(problems: Vec<String>) -> Self {
        Self {
            problems,
            warnings: Vec::new(),
        }
    }
}

fn check_one(path: &Path, max_log_mb: f64) -> Findings {
    let name = path.display().to_string();
    let text = match rotorlab_data::input::read_text(path) {
        Ok(t) => t,
        Err(e) => return vec![e.to_string()].into(),
    };
    match kind_of(&text) {
        Some(Err(problem)) => vec![format!("{name}: {problem}")].into(),
        Some(Ok(Kind::Vehicle)) => match VehicleParams::from_toml_str(&name, &text) {
            // The vehicle's own [controller] defaults are checked here, against this file.
            Ok(v) => rotorlab_sim::controllers::check_vehicle_controller_defaults(
                &v,
                rotorlab_vehicle::G_STANDARD,
            )
            .into_iter()
            .map(|p| format!("{name}: {p}"))
            .collect::<Vec<_>>()
            .into(),
            Err(e) => e.problems().into(),
        },
        Some(Ok(Kind::PlantVehicle)) => {
            match rotorlab_sim::scenario::resolve_plant(&name, Path::new(".")) {
                Ok(_) => Findings::default(),
                Err(e) => vec![rotorlab_data::text::one_line(&e.to_string())].into(),
            }
        }
        Some(Ok(Kind::Scenario)) => {
            let base = path.parent().unwrap_or(Path::new("."));
            match Scenario::from_toml_str(&name, &text, base) {
                Ok(s) => Findings {
                    problems: rotorlab_sim::limits::check_log_size(&s, max_log_mb)
                        .err()
                        .map(|e| e.problems())
                        .unwrap_or_default(),
                    warnings: s
                        .warnings
                        .iter()
                        .map(|w| format!("{name}: warning: {w}"))
                        .collect(),
                },
                Err(e) => e.problems().into(),
            }
        }
        Some(Ok(Kind::Model)) => match rotorlab_lti::parse_model_file(&text) {
            Ok(_) => Findings::default(),
            Err(e) => vec![format!("{name}: {e}")].into(),
        },
        Some(Ok(Kind::Gains)) => match rotorlab_sim::scenario::parse_gains_file(&name, &text) {
            Ok(_) => Findings::default(),
            Err(e) => e.problems().into(),
        },
        Some(Ok(Kind::Campaign)) => {
            let base = path.parent().unwrap_or(Path::new("."));
            match rotorlab_sim::campaign::Campaign::from_toml_str(&name, &text, base) {
                // Every cell was built: the scenarios' warnings, once each.
                Ok(c) => {
                    let mut warnings: Vec<String> = Vec::new();
                    for cell in &c.cells {
                        for w in &cell.scenario.warnings {
                            let line = format!("{}: warning: {w}", cell.scenario.source_name);
                            if !warnings.contains(&line) {
                                warnings.push(line);
                            }
                        }
                    }
                    Findings {
                        problems: Vec::new(),
                        warnings,
                    }
                }
                Err(e) => e.problems().into(),
            }
        }
        None => {
            // Not valid TOML, or neither kind: report the TOML error, else what was expected.
            match toml::from_str::<toml::Table>(&text) {
                Err(_) => VehicleParams::from_toml_str(&name, &text)
                    .err()
                    .map(|e| e.problems())
                    .unwrap_or_default()
                    .into(),
                Ok(_) => vec![format!(
                    "{name}: not a vehicle file (needs mass_kg, inertia_kg_m2, [[rotor]]) nor a scenario file (needs vehicle, duration_s), a model file (kind = \"ss\" | \"tf\" | \"zpk\"), a gains file (format = \"rotorlab-gains-1\") or a campaign file (needs scenarios)"
                )]
                .into(),
            }
        }
    }
}

/// The parameter reference page (`docs/parameters.md`), generated from the metadata
/// tables of the vehicle and gains parameter sets.
pub fn params_page() -> String {
    let vehicle = rotorlab_data::params::markdown(
        "Vehicle files",
        "Scalar keys of a vehicle file (`format = \"rotorlab-vehicle-1\"`, `crates/vehicle/src/file.rs`); the loader checks each against its range (`crates/vehicle/src/param_meta.rs`). `rotor[]` keys may also be given once in `[rotor_defaults]`.",
        &rotorlab_vehicle::param_meta::VEHICLE_PARAMS,
    );
    let gains_table = rotorlab_control::gains_meta::gains_params();
    let gains = rotorlab_data::params::markdown(
        "Cascade gains",
        "Keys of `[controller.gains]` in vehicle and scenario files (`crates/control/src/gains.rs`); any subset may be given, the rest keep their defaults. Ranges from `crates/control/src/gains_meta.rs`; additionally `thrust.thrust_max_frac > thrust.thrust_min_frac`.",
        &gains_table,
    );
    format!(
        "# Parameters\n\nGenerated by `rotorlab check --params` from the metadata tables; do not edit by hand (a test compares this page with the generated one).\n\n{vehicle}\n{gains}"
    )
}

pub fn run(
    files: &[std::path::PathBuf],
    max_log_mb: f64,
    params: bool,
) -> anyhow::Result<ExitCode> {
    if params {
        print!("{}", params_page());
        if files.is_empty() {
            return Ok(ExitCode::SUCCESS);
        }
    }
    let mut bad = 0;
    for f in files {
        let found = check_one(f, max_log_mb);
        for w in &found.warnings {
            println!("{w}");
        }
        if found.problems.is_empty() {
            println!("{}: ok", f.display());
        } else {
            bad += 1;
            for p in found.problems {
                println!("{p}");
            }
        }
    }
    if bad > 0 {
        anyhow::bail!("{bad} of {} file(s) have problems", files.len());
    }
    Ok(ExitCode::SUCCESS)
}
