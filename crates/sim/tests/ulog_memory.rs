//! The memory estimate of the ULog export (`ulog_export::estimated_memory_bytes`, the
//! basis of `simulate --ulog`'s refusal above `--max-log-mb`) bounds what an export
//! really holds: the heap peak of an export of a 100 s run, file bytes made, measured
//! by dhat's allocator (testing mode) over a run without it, stays below the estimate.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use rotorlab_sim::Scenario;
use rotorlab_sim::log::NullSink;
use rotorlab_sim::ulog_export::{UlogExport, estimated_memory_bytes};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

#[test]
fn export_peak_heap_is_below_the_estimate() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let text = "name = \"hover\"\nvehicle = \"iris-plus\"\nduration_s = 100.0\n[integration]\ndt_s = 0.001\n[log]\nrate_hz = 100.0\n[initial]\nposition_m = [0, 0, -2]\n[[setpoint]]\nt_s = 0.5\nposition_m = [1, 0, -2]\n";
    let s = Scenario::from_toml_str("hover.toml", text, Path::new(".")).unwrap();
    rotorlab_sim::run::run_to(&s, &mut NullSink).unwrap();
    let base = dhat::HeapStats::get().max_bytes;
    let mut export = UlogExport::new(&s).unwrap();
    rotorlab_sim::run::run_to(&s, &mut export).unwrap();
    let bytes = export.to_bytes().unwrap();
    let peak = dhat::HeapStats::get().max_bytes;
    drop(bytes);
    let estimate = estimated_memory_bytes(&s) as usize;
    eprintln!("export: peak heap {peak} B (run alone {base} B), estimate {estimate} B");
    assert_eq!(export.rows(), 10_001);
    assert!(
        peak < base + estimate,
        "peak {peak} B, run alone {base} B, estimate {estimate} B"
    );
    // Not a loose bound either: the export takes more than a third of it.
    assert!(
        peak > base + estimate / 3,
        "peak {peak} B, estimate {estimate} B"
    );
}
