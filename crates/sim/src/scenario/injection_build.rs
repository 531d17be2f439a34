//! Validating `[[injection]]` tables against the plant ([`crate::injection`]).

use std::path::Path;

use super::PlantKind;
use super::problems::Problems;
use crate::injection::{Injection, InjectionFile, InjectionPoint, WRENCH};

/// The injections of a scenario; every problem is added to `p` with its key.
pub(crate) fn injections(
    files: &[InjectionFile],
    input_labels: &[String],
    plant: &PlantKind,
    base_dir: &Path,
    p: &mut Problems,
) -> Vec<Injection> {
    let mut out = Vec::new();
    for (i, f) in files.iter().enumerate() {
        let key = format!("injection[{i}]");
        let rotor = matches!(plant, PlantKind::Rotor | PlantKind::Testbed(_));
        let point = if let Some(k) = input_labels.iter().position(|l| *l == f.at) {
            Some(InjectionPoint::Input(k))
        } else if let Some(j) = WRENCH.iter().position(|w| *w == f.at).filter(|_| rotor) {
            Some(InjectionPoint::Wrench(j))
        } else {
            let mut allowed = input_labels.to_vec();
            if rotor {
                allowed.extend(WRENCH.iter().map(|s| s.to_string()));
            }
            p.add(
                &format!("{key}.at"),
                format!(
                    "`{}` is not an input of this vehicle; expected one of {}",
                    f.at,
                    allowed.join(", ")
                ),
            );
            None
        };
        p.finite(&format!("{key}.gain"), f.gain);
        p.finite(&format!("{key}.start_s"), f.start_s);
        let path = base_dir.join(&f.signal_csv);
        let table = match crate::csv_table::read(&path) {
            Ok(t) => t,
            Err(e) => {
                p.add(&format!("{key}.signal_csv"), e.to_string());
                continue;
            }
        };
        let cols = table.columns().to_vec();
        let name = match &f.column {
            Some(c) => c.clone(),
            None => match cols.get(1) {
                Some(c) => c.clone(),
                None => {
                    p.add(
                        &format!("{key}.signal_csv"),
                        format!(
                            "{}: needs a time column and a signal column",
                            path.display()
                        ),
                    );
                    continue;
                }
            },
        };
        let (Some(t_s), Some(value)) = (
            cols.first().and_then(|c| table.column(c)),
            table.column(&name),
        ) else {
            p.add(
                &format!("{key}.column"),
                format!(
                    "{}: no column `{name}` (columns: {})",
                    path.display(),
                    cols.join(", ")
                ),
            );
            continue;
        };
        if t_s.len() < 2 {
            p.add(
                &format!("{key}.signal_csv"),
                format!("{}: needs at least two rows", path.display()),
            );
            continue;
        }
        let bad_time = t_s
            .windows(2)
            .position(|w| w[1] <= w[0] || !w[0].is_finite() || !w[1].is_finite());
        if let Some(r) = bad_time {
            let line = table
                .line_of_row(r + 1)
                .map_or_else(String::new, |l| format!(":{l}"));
            p.add(
                &format!("{key}.signal_csv"),
                format!(
                    "{}{line}: time {} s is not finite or not after the previous {} s",
                    path.display(),
                    t_s[r + 1],
                    t_s[r]
                ),
            );
            continue;
        }
        if let Some(r) = value.iter().position(|v| !v.is_finite()) {
            let line = table
                .line_of_row(r)
                .map_or_else(String::new, |l| format!(":{l}"));
            p.add(
                &format!("{key}.signal_csv"),
                format!(
                    "{}{line}: column `{name}`: {} is not finite",
                    path.display(),
                    value[r]
                ),
            );
            continue;
        }
        if let Some(point) = point {
            out.push(Injection {
                point,
                gain: f.gain,
                start_s: f.start_s,
                t_s,
                value,
            });
        }
    }
    out
}
