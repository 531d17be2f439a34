//! `rotorlab serve SCENARIO --px4 [ADDR]`: rotorlab as the simulator of a PX4 SITL
//! over PX4's simulator MAVLink API (`docs/sitl-px4.md`).
//!
//! Listens on ADDR (TCP, default `127.0.0.1:4560`, PX4's simulator port for instance
//! 0), waits for PX4 to connect, then flies the scenario's vehicle one lockstep frame
//! per `HIL_ACTUATOR_CONTROLS` ([`rotorlab_link::px4_hil`]) at `--speed` × real time.
//! One connection is one run: when PX4 disconnects the run's log is committed and the
//! link waits `--idle-timeout-s` for PX4 to come back (a restart resets the
//! simulation); it ends when PX4 does not come back, or when a connected PX4 goes
//! quiet for `--idle-timeout-s`. With `--log DIR` the first run's log is `DIR/log.csv`,
//! the run after the k-th restart's `DIR/restart-k/log.csv`; a failed run keeps its
//! rows as `log.partial.csv`.

use std::net::SocketAddr;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::bail;
use rotorlab_link::px4_hil::{
    ActuatorMap, Ended, Event, LockstepOptions, Px4Lockstep, Px4Server, ServerOptions,
};
use rotorlab_sim::Scenario;
use rotorlab_sim::log::{LogSink, NullSink};

use crate::cmd_serve::{RunLog, ServeArgs};

/// Options of `rotorlab serve --px4` (ignored without it).
#[derive(Debug, Clone, clap::Args)]
pub struct Px4Args {
    /// Frame period of the PX4 link \[s\]: one HIL_SENSOR per frame; a whole multiple
    /// of the scenario's dt_s (PX4 SITL default 0.004: 250 Hz).
    #[arg(long, value_name = "S", default_value_t = 0.004, requires = "px4")]
    pub frame_s: f64,
    /// Magnetic field at home, NED, as N,E,D in gauss (default: Zurich, WMM).
    #[arg(long, value_name = "N,E,D", requires = "px4")]
    pub mag_ned_gauss: Option<String>,
    /// GPS rate \[Hz\].
    #[arg(long, default_value_t = 10.0, requires = "px4")]
    pub gps_rate_hz: f64,
    /// GPS latency \[s\] (a fix describes the vehicle this long before it is sent).
    #[arg(long, default_value_t = 0.0, requires = "px4")]
    pub gps_latency_s: f64,
    /// GPS white noise, horizontal per axis \[m\] (vertical is 5/3 of it).
    #[arg(long, default_value_t = 0.3, requires = "px4")]
    pub gps_noise_m: f64,
    /// Rate of HIL_STATE_QUATERNION (ground truth) \[Hz\].
    #[arg(long, default_value_t = 50.0, requires = "px4")]
    pub groundtruth_hz: f64,
}

/// Three comma-separated numbers.
fn three(flag: &str, text: &str) -> anyhow::Result<[f64; 3]> {
    let v: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow::anyhow!("{flag}: `{text}` is not three numbers a,b,c"))?;
    match v.as_slice() {
        [a, b, c] if v.iter().all(|x| x.is_finite()) => Ok([*a, *b, *c]),
        _ => bail!("{flag}: `{text}` is not three finite numbers a,b,c"),
    }
}

impl Px4Args {
    /// The lockstep and server options (speed `None` for `max`), with the shared
    /// `--speed` and `--home`.
    fn options(&self, speed: &str, home: &str) -> anyhow::Result<(LockstepOptions, Option<f64>)> {
        let speed = crate::cmd_serve_mavlink::parse_speed(speed)?;
        let mut o = LockstepOptions {
            frame_s: self.frame_s,
            groundtruth_hz: self.groundtruth_hz,
            ..LockstepOptions::default()
        };
        o.home = crate::cmd_serve_mavlink::parse_home(home)?;
        if let Some(m) = &self.mag_ned_gauss {
            o.sensors.mag_ned_gauss = three("--mag-ned-gauss", m)?.into();
        }
        o.sensors.gps.rate_hz = self.gps_rate_hz;
        o.sensors.gps.latency_s = self.gps_latency_s;
        o.sensors.gps.noise_horizontal_m = self.gps_noise_m;
        o.sensors.gps.noise_vertical_m = self.gps_noise_m * 5.0 / 3.0;
        Ok((o, speed))
    }
}

fn print_event(e: &Event) {
    match e {
        Event::Connected { peer, restarted } => {
            if *restarted {
                eprintln!("restart: PX4 connected again from {peer}; simulation reset");
            } else {
                eprintln!("start: PX4 connected from {peer}");
            }
        }
        Event::Lockstep { t_s, free_frames } => eprintln!(
            "lockstep: first actuator message at t = {t_s:.3} s (after {free_frames} free frames while PX4 booted)"
        ),
        Event::Disconnected { t_s } => eprintln!("disconnect: PX4 left at t = {t_s:.3} s"),
        Event::Idle { t_s } => eprintln!("idle: no messages at t = {t_s:.3} s"),
    }
}

/// Run `rotorlab serve --px4`.
pub fn run(args: &ServeArgs) -> anyhow::Result<ExitCode> {
    if !(args.idle_timeout_s.is_finite() && args.idle_timeout_s > 0.0) {
        bail!(
            "--idle-timeout-s must be a positive number of seconds (got {})",
            args.idle_timeout_s
        );
    }
    let text = args.px4.as_deref().unwrap_or("127.0.0.1:4560");
    let addr: SocketAddr = text
        .parse()
        .map_err(|_| anyhow::anyhow!("--px4: `{text}` is not an address such as 127.0.0.1:4560"))?;
    let (options, speed) = args
        .px4_options
        .options(&args.vehicle.speed, &args.vehicle.home)?;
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
    let channels = args
        .motor_map
        .as_deref()
        .map(ActuatorMap::parse)
        .transpose()?;
    let actuators = ActuatorMap::for_vehicle(&scenario.vehicle, channels.as_deref())?;
    let order: Vec<String> = actuators
        .channels()
        .iter()
        .map(|c| (c + 1).to_string())
        .collect();
    let idle = Duration::from_secs_f64(args.idle_timeout_s);
    let server_options = ServerOptions {
        idle_timeout: idle,
        start_timeout: None,
        speed,
    };
    let lockstep = Px4Lockstep::new(&scenario, actuators, options)?;
    let steps = lockstep.steps_per_frame();
    let mut server = Px4Server::bind(addr, lockstep, server_options)?;
    eprintln!(
        "serve: {} ({}) as PX4's simulator on {} (TCP); {} s frames = {steps} physics step(s) of {} s; rotors 1..{} on controls {}; speed {}",
        scenario.name,
        scenario.vehicle.name(),
        server.local_addr()?,
        options.frame_s,
        scenario.dt_s,
        order.len(),
        order.join(","),
        speed.map_or_else(|| "max".to_string(), |s| format!("{s}x"))
    );
    for run in 0u64.. {
        let mut log = args
            .log
            .as_deref()
            .map(|d| {
                let dir = if run == 0 {
                    d.to_path_buf()
                } else {
                    d.join(format!("restart-{run}"))
                };
                RunLog::begin(&dir, &scenario)
            })
            .transpose()?;
        let mut null = NullSink;
        let sink: &mut dyn LogSink = match log.as_mut() {
            Some(l) => &mut l.sink,
            None => &mut null,
        };
        let mut connected = false;
        let ended = match server.run(sink, &mut |e| {
            connected |= matches!(e, Event::Connected { .. });
            print_event(&e);
        }) {
            Ok(e) => e,
            Err(e) => {
                if let Some(l) = log {
                    let kept = l.commit_partial()?;
                    bail!("{e}; kept the rows logged so far in {kept}");
                }
                bail!("{e}");
            }
        };
        // A wait that ended without a connection has no run to keep: its staging is
        // dropped, and a restart directory made for it is removed again if empty.
        if connected && let Some(l) = log {
            l.commit()?;
        } else if let Some(l) = log {
            drop(l);
            if run > 0
                && let Some(d) = args.log.as_deref()
            {
                let _ = std::fs::remove_dir(d.join(format!("restart-{run}")));
            }
        }
        match ended {
            Ended::Idle => break,
            Ended::Disconnected => server.set_start_timeout(Some(idle)),
        }
    }
    let c = server.counters();
    eprintln!(
        "served {} lockstep frames ({} free frames while PX4 booted, {} restarts, {} heartbeats and {} other messages ignored, {} malformed, {} actuator messages without the lockstep flag)",
        c.frames, c.free_frames, c.restarts, c.heartbeats, c.other, c.malformed, c.not_lockstep
    );
    Ok(ExitCode::SUCCESS)
}
