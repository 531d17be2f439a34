//! Campaigns: a matrix of runs — scenarios × vehicles × controllers × seeds, with
//! optional Monte Carlo dispersions of mass, inertia, thrust coefficients, sensor
//! delay and wind — flown in parallel, one row of summary metrics per run.
//!
//! * [`file`]: the campaign file as written (format `rotorlab-campaign-1`).
//! * [`Campaign::load`]: validation and the expanded matrix. Every cell (scenario ×
//!   vehicle × controller) is built and checked before any run starts, so bad input
//!   is refused up front with every problem named.
//! * [`Campaign::run_one`]: run number `r` (cell `r / seeds`, seed `r % seeds`):
//!   the cell's scenario with the run's seed, flown by the controller built for the
//!   nominal vehicle on the dispersed vehicle ([`dispersion`]). A run that fails is a
//!   row with `outcome = failed` and the error, never the end of the campaign.
//! * [`rows`]: the `runs.csv` format (writer and reader, used by `campaign merge`).
//! * [`exec`]: runs in parallel in bounded chunks, rows delivered in run order.
//! * [`Shard`]: `i/n` selects the runs `r` with `r mod n = i`, so a batch scheduler
//!   can spread one campaign over many machines and merge the outputs.
//!
//! Seeds: `seeds = N` gives the seeds [`derived_seed`]`(base_seed, j)`, `j = 0..N`, the
//! same in every cell, so cells are compared on the same draws; `seeds = [..]`
//! uses the listed seeds. Everything a row holds is a function of the campaign file,
//! its scenarios and vehicles and the run number: the same campaign gives the same
//! `runs.csv` byte for byte on any number of threads or shards.

pub mod dispersion;
pub mod exec;
pub mod file;
pub mod manifest;
pub mod rows;
pub mod seeds;
pub mod sweep;

use std::path::{Path, PathBuf};

use rotorlab_vehicle::VehicleParams;
use rotorlab_vehicle::file::VehicleFile;

use crate::Scenario;
use crate::error::SimError;
use crate::log::LogSink;
use crate::scenario::file::ScenarioFile;
pub use dispersion::{Dispersion, Draw};
pub use file::CampaignFile;
pub use rows::{RunId, RunRow};
pub use seeds::{Seeds, derived_seed, splitmix64};

/// Most runs one campaign may hold.
pub const MAX_RUNS: u64 = 1_000_000_000;

/// Most cells (scenarios × vehicles × controllers × sweep points) one campaign may
/// hold: each is built and kept in memory before the first run.
pub const MAX_CELLS: usize = 10_000;

/// One cell of the matrix: a scenario with its vehicle and controller, built.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The nominal scenario (its seed replaced per run).
    pub scenario: Scenario,
    /// The rotor-vehicle file the scenario flies, dispersed per run (`None` for an
    /// identified vehicle or a testbed, whose parameters are not dispersed).
    pub vehicle_file: Option<VehicleFile>,
    /// Name of the vehicle's source (for messages).
    pub vehicle_source: String,
    /// Label of the controller (`[[controller]] label`, or `scenario` for the
    /// scenario's own `[controller]`).
    pub controller: String,
    /// The sweep point (`key=value;...`, empty without a sweep).
    pub sweep: String,
}

/// A validated campaign, expanded into its cells.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// Campaign name.
    pub name: String,
    /// Where it was loaded from.
    pub source_name: String,
    /// FNV-1a of the campaign file and every scenario and vehicle file it reads, 16
    /// hex digits: shards of one campaign carry the same fingerprint.
    pub fingerprint: String,
    /// The cells, scenario-major, then vehicle, then controller, then sweep point.
    pub cells: Vec<Cell>,
    /// The seeds of every cell.
    pub seeds: Seeds,
    /// What is dispersed per run.
    pub dispersion: Dispersion,
}

/// One shard of a campaign: index `i` of `n` (0 ≤ i < n).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 0.
    pub index: u64,
    /// How many shards.
    pub count: u64,
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Self = Self { index: 0, count: 1 };

    /// Parse `i/n`.
    ///
    /// # Errors
    /// A one-line message when the text is not `i/n` with `0 ≤ i < n`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "--shard `{}`: expected i/n with 0 ≤ i < n (shards count from 0, as a Kubernetes indexed Job's JOB_COMPLETION_INDEX)",
                rotorlab_data::text::one_line(text)
            )
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// Run numbers of this shard among `total`: `r ≡ index (mod count)`.
    pub fn runs(self, total: u64) -> impl Iterator<Item = u64> + Clone {
        (self.index..total).step_by(usize::try_from(self.count).unwrap_or(usize::MAX))
    }

    /// How many runs of `total` this shard holds.
    #[must_use]
    pub fn len(self, total: u64) -> u64 {
        if total > self.index {
            (total - self.index).div_ceil(self.count)
        } else {
            0
        }
    }
}

impl Campaign {
    /// Load and validate a campaign file; every cell is built.
    ///
    /// # Errors
    /// [`SimError::Invalid`] naming the campaign file and every problem (a cell's
    /// problems prefixed with the cell: `scenarios[0] × vehicles[1] × controller[0]`),
    /// or an I/O error naming the file that cannot be read.
    pub fn load(path: &Path) -> Result<Self, SimError> {
        let text = crate::input::read_text(path)?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_toml_str(&path.display().to_string(), &text, &base)
    }

    /// Parse and validate campaign text; relative paths resolve against `base_dir`.
    ///
    /// # Errors
    /// As [`Campaign::load`].
    pub fn from_toml_str(source_name: &str, text: &str, base_dir: &Path) -> Result<Self, SimError> {
        let f: CampaignFile = rotorlab_vehicle::toml_de::from_str(source_name, text)?;
        let invalid = |problems: Vec<String>| SimError::Invalid {
            source_name: source_name.to_string(),
            problems,
        };
        let mut p = Vec::new();
        if let Err(why) = rotorlab_data::text::check_name(&f.name) {
            p.push(format!("name: {why}"));
        }
        if let Some(fmt) = f.format.as_deref()
            && fmt != file::CAMPAIGN_FORMAT
        {
            p.push(format!(
                "format: `{}` is not a campaign file format (expected \"{}\")",
                rotorlab_data::text::one_line(fmt),
                file::CAMPAIGN_FORMAT
            ));
        }
        if f.scenarios.is_empty() {
            p.push("scenarios: at least one scenario file is required".into());
        }
        if f.vehicles.as_ref().is_some_and(Vec::is_empty) {
            p.push("vehicles: empty (leave it out to fly each scenario's own vehicle)".into());
        }
        if let Some(d) = f.duration_s
            && !(d.is_finite() && d > 0.0)
        {
            p.push(format!("duration_s: {d} is not a positive duration"));
        }
        let seeds = seeds::seeds(&f, &mut p);
        let sweep_points = f
            .sweep
            .as_ref()
            .map(|t| sweep::Sweep::check(t, &mut p))
            .unwrap_or_default()
            .points();
        let dispersion = f
            .dispersion
            .as_ref()
            .map(|d| Dispersion::check(d, &mut p))
            .unwrap_or_default();
        let mut labels: Vec<String> = Vec::new();
        for (i, c) in f.controllers.iter().enumerate() {
            let kind = c.table.get("kind").and_then(toml::Value::as_str);
            let label = match (&c.label, kind) {
                (Some(l), _) => l.clone(),
                (None, Some(k)) => format!("{k}-{i}"),
                (None, None) => {
                    p.push(format!("controller[{i}].kind: missing"));
                    continue;
                }
            };
            if let Err(why) = rotorlab_data::text::check_name(&label) {
                p.push(format!("controller[{i}].label: {why}"));
            }
            if labels.contains(&label) {
                p.push(format!(
                    "controller[{i}].label: `{}` is used twice",
                    rotorlab_data::text::one_line(&label)
                ));
            }
            labels.push(label);
        }
        let n_cells = f
            .scenarios
            .len()
            .saturating_mul(f.vehicles.as_ref().map_or(1, Vec::len))
            .saturating_mul(f.controllers.len().max(1))
            .saturating_mul(sweep_points.len());
        if n_cells > MAX_CELLS {
            p.push(format!(
                "{n_cells} cells (scenarios × vehicles × controllers × sweep points), more than the {MAX_CELLS} a campaign may hold"
            ));
        }
        if !p.is_empty() {
            return Err(invalid(p));
        }
        let mut hashed = text.as_bytes().to_vec();
        let mut cells = Vec::new();
        for (si, rel) in f.scenarios.iter().enumerate() {
            let spath = base_dir.join(rel);
            let stext = match crate::input::read_text(&spath) {
                Ok(t) => t,
                Err(e) => {
                    p.push(format!("scenarios[{si}]: {e}"));
                    continue;
                }
            };
            push_hashed(&mut hashed, &stext);
            let sname = spath.display().to_string();
            let sbase = spath.parent().map(Path::to_path_buf).unwrap_or_default();
            // Parsed once as written, for errors located by line and column; the
            // cells are then built from the raw table with the campaign's changes.
            let (sfile, raw): (ScenarioFile, toml::Table) =
                match rotorlab_vehicle::toml_de::from_str(&sname, &stext)
                    .and_then(|sf| Ok((sf, rotorlab_vehicle::toml_de::from_str(&sname, &stext)?)))
                {
                    Ok(s) => s,
                    Err(e) => {
                        p.push(format!("scenarios[{si}]: {e}"));
                        continue;
                    }
                };
            let vehicles: Vec<(String, VehicleRef)> = match &f.vehicles {
                Some(vs) => vs
                    .iter()
                    .enumerate()
                    .map(|(vi, v)| {
                        (
                            format!(" × vehicles[{vi}]"),
                            VehicleRef::resolve(v, base_dir),
                        )
                    })
                    .collect(),
                None => vec![(String::new(), VehicleRef::resolve(&sfile.vehicle, &sbase))],
            };
            for (vlabel, vref) in vehicles {
                let (vfile, vsource, vtext) = match vref.read() {
                    Ok(v) => v,
                    Err(e) => {
                        p.push(format!("scenarios[{si}]{vlabel}: {e}"));
                        continue;
                    }
                };
                if vfile.is_none() && dispersion.disperses_vehicle() {
                    p.push(format!(
                        "scenarios[{si}]{vlabel}: dispersion: mass, inertia and thrust-coefficient dispersions need a rotor vehicle; `{}` is an identified vehicle or a testbed",
                        vref.reference()
                    ));
                    continue;
                }
                push_hashed(&mut hashed, &vtext);
                let controllers: Vec<(String, String, Option<&toml::Table>)> =
                    if f.controllers.is_empty() {
                        vec![(String::new(), "scenario".to_string(), None)]
                    } else {
                        f.controllers
                            .iter()
                            .zip(&labels)
                            .enumerate()
                            .map(|(ci, (c, l))| {
                                (format!(" × controller[{ci}]"), l.clone(), Some(&c.table))
                            })
                            .collect()
                    };
                for (clabel, label, table) in controllers {
                    let mut base = raw.clone();
                    base.insert("vehicle".into(), toml::Value::String(vref.reference()));
                    if let Some(t) = table {
                        base.insert("controller".into(), toml::Value::Table(t.clone()));
                    }
                    if let Some(d) = f.duration_s {
                        base.insert("duration_s".into(), toml::Value::Float(d));
                    }
                    for point in &sweep_points {
                        let slabel = sweep::label(point);
                        let where_ = format!(
                            "scenarios[{si}]{vlabel}{clabel}{}",
                            if slabel.is_empty() {
                                String::new()
                            } else {
                                format!(" × sweep {slabel}")
                            }
                        );
                        let mut t = base.clone();
                        let built = sweep::apply(&mut t, point)
                            .and_then(|()| scenario_file(t))
                            .map_err(|why| SimError::Invalid {
                                source_name: sname.clone(),
                                problems: vec![why],
                            })
                            .and_then(|sf| match &vfile {
                                Some(vf) => {
                                    let v = VehicleParams::from_file(vf.clone(), &vsource)?;
                                    Scenario::build(sf, v, &sname, &sbase)
                                }
                                None => {
                                    let (v, plant) =
                                        crate::scenario::resolve_plant(&vref.reference(), &sbase)?;
                                    Scenario::build_with_plant(
                                        &crate::controllers::Registry::builtin(),
                                        sf,
                                        v,
                                        plant,
                                        &sname,
                                        &sbase,
                                    )
                                }
                            });
                        match built {
                            Ok(scenario) => cells.push(Cell {
                                scenario,
                                vehicle_file: vfile.clone(),
                                vehicle_source: vsource.clone(),
                                controller: label.clone(),
                                sweep: slabel,
                            }),
                            Err(e) => p.push(format!("{where_}: {e}")),
                        }
                    }
                }
            }
        }
        if !p.is_empty() {
            return Err(invalid(p));
        }
        let total = (cells.len() as u64).saturating_mul(seeds.len());
        if total > MAX_RUNS {
            return Err(invalid(vec![format!(
                "{} cells × {} seeds = {total} runs, more than the {MAX_RUNS} a campaign may hold",
                cells.len(),
                seeds.len()
            )]));
        }
        Ok(Self {
            name: f.name,
            source_name: source_name.to_string(),
            fingerprint: format!("{:016x}", crate::streams::fnv1a(&hashed)),
            cells,
            seeds,
            dispersion,
        })
    }

    /// Number of runs: cells × seeds.
    #[must_use]
    pub fn total_runs(&self) -> u64 {
        (self.cells.len() as u64).saturating_mul(self.seeds.len())
    }

    /// The cell and seed of run `r` (`r < total_runs()`).
    #[must_use]
    pub fn locate(&self, r: u64) -> Option<(&Cell, u64)> {
        let n = self.seeds.len().max(1);
        let cell = self.cells.get(usize::try_from(r / n).ok()?)?;
        Some((cell, self.seeds.get(r % n)?))
    }

    /// Fly run `r`, streaming its log into `sink`; the row of its metrics. A run
    /// that cannot be built or fails is a row with `outcome = failed` and the error.
    pub fn run_one<S: LogSink + ?Sized>(&self, r: u64, sink: &mut S) -> RunRow {
        let id = self.run_id(r);
        let Some((cell, seed)) = self.locate(r) else {
            let why = format!(
                "run {r} is outside the campaign's {} runs",
                self.total_runs()
            );
            return RunRow::failed(id, None, &why);
        };
        let mut s = cell.scenario.clone();
        s.seed = seed;
        let draw = self
            .dispersion
            .is_active()
            .then(|| self.dispersion.draw(seed, s.vehicle.n_rotors()));
        let dispersed = match (&draw, &cell.vehicle_file) {
            (Some(d), Some(file)) => {
                d.apply_to(&mut s);
                match d.vehicle(file, &cell.vehicle_source) {
                    Ok(v) => Some(v),
                    Err(e) => return RunRow::failed(id, draw.clone(), &e.to_string()),
                }
            }
            (Some(d), None) => {
                d.apply_to(&mut s);
                None
            }
            (None, _) => None,
        };
        let plant = dispersed.as_ref().unwrap_or(&s.vehicle);
        let mass = plant.mass_kg();
        let result = if cell.vehicle_file.is_some() {
            crate::batch::run_vehicle_to_summary(&s, plant, sink)
        } else {
            crate::batch::run_to_summary(&s, sink)
        };
        match result {
            Ok((summary, _)) => RunRow::from_summary(id, draw, mass, summary),
            Err(e) => RunRow::failed(id, draw, &e.to_string()),
        }
    }

    /// The identity of run `r` (its cell's names and its seed; empty names outside
    /// the campaign).
    #[must_use]
    pub fn run_id(&self, r: u64) -> RunId {
        match self.locate(r) {
            Some((c, seed)) => RunId {
                run: r,
                scenario: c.scenario.name.clone(),
                vehicle: c.scenario.vehicle.name().to_string(),
                controller: c.controller.clone(),
                sweep: c.sweep.clone(),
                seed,
            },
            None => RunId {
                run: r,
                ..RunId::default()
            },
        }
    }
}

/// A scenario file from its (changed) table; errors name the key path.
fn scenario_file(t: toml::Table) -> Result<ScenarioFile, String> {
    serde_path_to_error::deserialize(toml::Value::Table(t)).map_err(|e| {
        rotorlab_data::text::one_line(&format!("{}: {}", e.path(), e.inner().message().trim()))
    })
}

/// Length-prefixed, so two file sets that concatenate alike hash apart.
fn push_hashed(buf: &mut Vec<u8>, text: &str) {
    buf.extend_from_slice(&(text.len() as u64).to_le_bytes());
    buf.extend_from_slice(text.as_bytes());
}

/// A vehicle reference: a built-in name or a file.
enum VehicleRef {
    Builtin(String),
    File(PathBuf),
}

impl VehicleRef {
    /// A built-in name stays a name; anything else is a file relative to `base`.
    fn resolve(reference: &str, base: &Path) -> Self {
        let builtin_plant = rotorlab_vehicle::identified::builtin_identified_text(reference)
            .is_some()
            || rotorlab_vehicle::testbed::BUILTIN_TESTBEDS
                .iter()
                .chain(rotorlab_vehicle::linear_attitude::BUILTIN_LINEAR)
                .any(|(n, _)| *n == reference);
        if rotorlab_vehicle::builtin::text(reference).is_some() || builtin_plant {
            Self::Builtin(reference.to_string())
        } else {
            Self::File(base.join(reference))
        }
    }

    /// The value for a scenario's `vehicle` key (files absolute or as joined).
    fn reference(&self) -> String {
        match self {
            Self::Builtin(n) => n.clone(),
            Self::File(p) => std::path::absolute(p)
                .unwrap_or_else(|_| p.clone())
                .display()
                .to_string(),
        }
    }

    /// The parsed rotor-vehicle file (`None` for an identified vehicle or a testbed,
    /// files with a `kind` key or such built-ins), its source name and its text.
    fn read(&self) -> Result<(Option<VehicleFile>, String, String), SimError> {
        if let Self::Builtin(n) = self
            && let Some(t) =
                rotorlab_vehicle::identified::builtin_identified_text(n).or_else(|| {
                    rotorlab_vehicle::testbed::BUILTIN_TESTBEDS
                        .iter()
                        .find(|(name, _)| name == n)
                        .map(|(_, t)| *t)
                })
        {
            return Ok((None, format!("vehicles/{n}.toml"), t.to_string()));
        }
        let (source, text) = match self {
            Self::Builtin(n) => (
                format!("vehicles/{n}.toml"),
                rotorlab_vehicle::builtin::text(n)
                    .unwrap_or_default()
                    .to_string(),
            ),
            Self::File(p) => (p.display().to_string(), crate::input::read_text(p)?),
        };
        if rotorlab_vehicle::identified::vehicle_kind(&text).is_some() {
            return Ok((None, source, text));
        }
        let file: VehicleFile = rotorlab_vehicle::toml_de::from_str(&source, &text)?;
        Ok((Some(file), source, text))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Shard i/n holds the runs r ≡ i (mod n); the shards partition the runs.
    #[test]
    fn shards_partition_the_runs() {
        let total = 10;
        let mut seen = [0; 10];
        for i in 0..3 {
            let sh = Shard::parse(&format!("{i}/3")).unwrap();
            let runs: Vec<u64> = sh.runs(total).collect();
            assert_eq!(runs.len() as u64, sh.len(total));
            for r in runs {
                assert_eq!(r % 3, i);
                seen[r as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&n| n == 1));
        assert_eq!(Shard::parse("4/4").unwrap_err().lines().count(), 1);
        assert!(
            Shard::parse("1").is_err()
                && Shard::parse("0/0").is_err()
                && Shard::parse("a/2").is_err()
        );
        assert_eq!(Shard::ALL.runs(3).collect::<Vec<_>>(), [0, 1, 2]);
        assert_eq!(Shard::parse("5/8").unwrap().len(3), 0);
    }
}
