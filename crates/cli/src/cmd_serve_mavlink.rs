//! `rotorlab serve SCENARIO --mavlink [ADDR]`: the scenario's vehicle as a MAVLink 2
//! vehicle for a ground station (`docs/mavlink-endpoint.md`).
//!
//! The scenario's controller flies the references of the onboard flight modes
//! ([`rotorlab_link::mavlink_vehicle`]); its setpoints are not used. The run ends at
//! `--max-time-s` (simulation time) or once the vehicle is disarmed and nothing has
//! been received for `--idle-timeout-s` (wall clock) after a ground station was
//! heard; with `--log DIR` the log is then committed as `DIR/log.csv` (a run that
//! fails keeps its rows as `log.partial.csv`).

use std::process::ExitCode;

use anyhow::bail;
use rotorlab_link::frames::Geodetic;
use rotorlab_link::mavlink_vehicle::{
    AutopilotParams, LinkLossAction, MavlinkOptions, MavlinkVehicle,
};
use rotorlab_sim::Scenario;
use rotorlab_sim::log::{LogSink, NullSink};

use crate::cmd_serve::{RunLog, ServeArgs};

/// The MAVLink vehicle's settings of `rotorlab serve`.
#[derive(Debug, clap::Args)]
pub struct MavlinkArgs {
    /// With --mavlink or --px4: simulation time per wall-clock time (1 = real time);
    /// `max`: as fast as the peer answers (--px4) or 1000 (--mavlink).
    #[arg(long, value_name = "N", default_value = "1")]
    pub speed: String,
    /// With --mavlink: end at this simulation time [s].
    #[arg(long)]
    pub max_time_s: Option<f64>,
    /// With --mavlink or --px4: home latitude, longitude [deg] and altitude AMSL [m]
    /// (the origin of the scenario's NED frame; PX4 SITL's Zurich home).
    #[arg(
        long,
        value_name = "LAT,LON,ALT",
        default_value = "47.397742,8.545594,488.0"
    )]
    pub home: String,
    /// With --mavlink: what a lost ground-station link does: hold, land, rtl or none.
    #[arg(long, default_value = "rtl")]
    pub link_loss: String,
    /// With --mavlink: ground-station heartbeat silence that is a lost link [s].
    #[arg(long, default_value_t = 10.0)]
    pub link_timeout_s: f64,
}

/// `--speed`: a positive factor, or `None` for `max`.
///
/// # Errors
/// One line naming the flag.
pub fn parse_speed(text: &str) -> anyhow::Result<Option<f64>> {
    if text == "max" {
        return Ok(None);
    }
    match text.parse::<f64>() {
        Ok(s) if s.is_finite() && s > 0.0 && s <= 1000.0 => Ok(Some(s)),
        _ => bail!("--speed: `{text}` is not a number in (0, 1000] or `max`"),
    }
}

/// `--home LAT,LON,ALT`.
///
/// # Errors
/// One line naming the flag.
pub fn parse_home(text: &str) -> anyhow::Result<Geodetic> {
    let v: Vec<f64> = text
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow::anyhow!("--home: `{text}` is not LAT,LON,ALT numbers"))?;
    let [lat_deg, lon_deg, alt_m] = v[..] else {
        bail!("--home: `{text}` must be three numbers LAT,LON,ALT");
    };
    if !(lat_deg.is_finite() && lon_deg.is_finite() && alt_m.is_finite()) {
        bail!("--home: `{text}` must be three finite numbers LAT,LON,ALT");
    }
    Ok(Geodetic {
        lat_deg,
        lon_deg,
        alt_m,
    })
}

/// Run `rotorlab serve --mavlink ADDR`.
pub fn run(args: &ServeArgs, address: &str) -> anyhow::Result<ExitCode> {
    let a = &args.vehicle;
    let speed = parse_speed(&a.speed)?.unwrap_or(1000.0);
    if !(args.idle_timeout_s.is_finite() && args.idle_timeout_s > 0.0) {
        bail!(
            "--idle-timeout-s must be a positive number of seconds (got {})",
            args.idle_timeout_s
        );
    }
    if let Some(t) = a.max_time_s
        && !(t.is_finite() && t > 0.0)
    {
        bail!("--max-time-s must be a positive number of seconds (got {t})");
    }
    let link_loss_action = LinkLossAction::parse(&a.link_loss).ok_or_else(|| {
        anyhow::anyhow!(
            "--link-loss: `{}` is not hold, land, rtl or none",
            a.link_loss
        )
    })?;
    let mut params = AutopilotParams {
        link_loss_action,
        ..AutopilotParams::default()
    };
    params
        .set("COM_DL_LOSS_T", a.link_timeout_s)
        .map_err(|e| anyhow::anyhow!("--link-timeout-s: {e}"))?;
    let home = parse_home(&a.home)?;
    let scenario = Scenario::load(&args.scenario)?;
    for w in &scenario.warnings {
        eprintln!("warning: {}: {w}", scenario.source_name);
    }
    if !matches!(scenario.plant, rotorlab_sim::scenario::PlantKind::Rotor) {
        bail!(
            "{}: serve flies free rotor vehicles, not identified-model vehicles or the gimbal testbed",
            scenario.source_name
        );
    }
    let levels = scenario.controller.levels();
    for need in [
        rotorlab_control::Level::Position,
        rotorlab_control::Level::Velocity,
        rotorlab_control::Level::Attitude,
        rotorlab_control::Level::Land,
    ] {
        if !levels.contains(&need) {
            bail!(
                "{}: controller.kind `{}` does not take {} references; the MAVLink vehicle needs a controller such as `cascade`",
                scenario.source_name,
                scenario.controller.kind(),
                need.as_str()
            );
        }
    }
    if address.starts_with("tcpin:") {
        eprintln!("serve: waiting for a ground station to connect on {address}");
    }
    let options = MavlinkOptions {
        address: address.to_string(),
        speed,
        max_time_s: a.max_time_s,
        idle_timeout_s: args.idle_timeout_s,
        home,
        params,
    };
    let mut vehicle = MavlinkVehicle::open(&scenario, options)?;
    eprintln!(
        "serve: {} ({}) as a MAVLink vehicle (system 1, PX4 modes) on {address} at {}x real time",
        scenario.name,
        scenario.vehicle.name(),
        speed
    );
    let mut log = args
        .log
        .as_deref()
        .map(|d| RunLog::begin(d, &scenario))
        .transpose()?;
    let mut null = NullSink;
    let sink: &mut dyn LogSink = match log.as_mut() {
        Some(l) => &mut l.sink,
        None => &mut null,
    };
    let report = match vehicle.run(sink, &mut |t, text| eprintln!("t = {t:8.3} s: {text}")) {
        Ok(r) => r,
        Err(e) => {
            if let Some(l) = log {
                let kept = l.commit_partial()?;
                bail!("{e}; kept the rows logged so far in {kept}");
            }
            bail!("{e}");
        }
    };
    if let Some(l) = log {
        l.commit()?;
    }
    let c = report.counters;
    eprintln!(
        "served {:.3} s ({:?}): {} messages received, {} refused, {} ignored, {} not sent",
        report.t_s, report.ended, c.received, c.refused, c.ignored, report.send_errors
    );
    Ok(ExitCode::SUCCESS)
}
