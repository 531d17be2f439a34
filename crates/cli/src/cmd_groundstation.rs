//! `rotorlab groundstation SCENARIO --connect ADDR`: seed 001's ground station
//! (`docs/groundstation.md`, [`rotorlab_link::groundstation`]).
//!
//! The scenario names an identified vehicle (its channels and stick maps: what the
//! outer loop commands), a `trc` or `dynamic_inversion` controller, the setpoints of
//! the outer loop (times from its start), `[[injection]]` signals on the RC channels,
//! `[sensor.mocap]` (the simulated motion capture) and `duration_s` (the length of the
//! outer loop). The vehicle at ADDR is `rotorlab serve --mavlink` or an ArduCopter.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use rotorlab_link::groundstation::{COLUMNS, GroundStation, MocapModel, StationOptions};
use rotorlab_sim::Scenario;
use rotorlab_sim::log::LogSink;

use crate::cmd_serve::RunLog;

/// Arguments of `rotorlab groundstation`.
#[derive(Debug, clap::Args)]
pub struct GroundstationArgs {
    /// Scenario file (TOML): identified vehicle, trc or dynamic_inversion controller,
    /// setpoints, injections, [sensor.mocap], duration of the outer loop.
    pub scenario: PathBuf,
    /// The vehicle's link (`udpin:127.0.0.1:14550`: wait for a vehicle sending there;
    /// `tcpout:HOST:PORT`, `serial:DEVICE:BAUD` for a telemetry radio).
    #[arg(long, value_name = "ADDR", default_value = "udpin:127.0.0.1:14550")]
    pub connect: String,
    /// Take-off altitude above home before the outer loop [m] (default: the
    /// scenario's initial altitude).
    #[arg(long)]
    pub takeoff_alt_m: Option<f64>,
    /// RC override rate [Hz] (seed 001 §5.1).
    #[arg(long, default_value_t = 20.0)]
    pub rc_rate_hz: f64,
    /// Capture silence that trips the safety switch [s].
    #[arg(long, default_value_t = 0.2)]
    pub mocap_timeout_s: f64,
    /// A motion-capture system's MAVLink link (e.g. udpin:127.0.0.1:14600) sending
    /// ATT_POS_MOCAP or VISION_POSITION_ESTIMATE in local NED: its poses replace the
    /// simulated capture.
    #[arg(long, value_name = "ADDR")]
    pub mocap: Option<String>,
    /// Hold after the loop instead of returning to launch and landing.
    #[arg(long)]
    pub no_return: bool,
    /// Wall-clock limit of each waiting step (connect, take-off, ...) [s].
    #[arg(long, default_value_t = 60.0)]
    pub step_timeout_s: f64,
    /// Write the ground station's log (log.csv) into DIR.
    #[arg(long, value_name = "DIR")]
    pub log: Option<PathBuf>,
}

/// Run `rotorlab groundstation`.
pub fn run(args: &GroundstationArgs) -> anyhow::Result<ExitCode> {
    for (flag, v) in [
        ("--rc-rate-hz", args.rc_rate_hz),
        ("--mocap-timeout-s", args.mocap_timeout_s),
        ("--step-timeout-s", args.step_timeout_s),
    ] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{flag} must be a positive number (got {v})");
        }
    }
    let scenario = Scenario::load(&args.scenario)?;
    if scenario.plant.identified().is_none() {
        bail!(
            "{}: vehicle must be an identified vehicle (kind = \"identified\"): the ground station commands its RC channels",
            scenario.source_name
        );
    }
    let takeoff = args.takeoff_alt_m.unwrap_or(-scenario.initial.p_ned.z);
    if !(takeoff.is_finite() && takeoff > 0.2 && takeoff <= 100.0) {
        bail!(
            "take-off altitude {takeoff} m must be in (0.2, 100] (--takeoff-alt-m or the scenario's initial position)"
        );
    }
    let options = StationOptions {
        address: args.connect.clone(),
        takeoff_alt_m: takeoff,
        rc_rate_hz: args.rc_rate_hz,
        return_after: !args.no_return,
        mocap: MocapModel::from_spec(
            scenario.sensor.mocap.as_ref(),
            scenario.dt_s,
            args.mocap_timeout_s,
        ),
        step_timeout_s: args.step_timeout_s,
        mocap_address: args.mocap.clone(),
    };
    let mut gs = GroundStation::open(&scenario, options)?;
    eprintln!(
        "groundstation: {} on {}, waiting for the vehicle",
        scenario.name, args.connect
    );
    let columns: Vec<String> = COLUMNS.iter().map(|c| (*c).to_string()).collect();
    let mut log = args
        .log
        .as_deref()
        .map(|d| RunLog::begin_with(d, &columns))
        .transpose()?;
    let result = gs.fly(
        &mut |r| match log.as_mut() {
            Some(l) => l.sink.push(r).map_err(rotorlab_link::LinkError::Sim),
            None => Ok(()),
        },
        &mut |m| eprintln!("groundstation: {m}"),
    );
    match result {
        Ok(()) => {
            if let Some(l) = log {
                l.commit()?;
            }
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => {
            if let Some(l) = log {
                let kept = l.commit_partial()?;
                bail!("{e}; kept the rows logged so far in {kept}");
            }
            bail!("{e}")
        }
    }
}
