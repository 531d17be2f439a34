//! `rotorlab serve SCENARIO --ardupilot-json [ADDR]`: rotorlab as the physics of an
//! ArduPilot SITL (`docs/sitl-ardupilot.md`). `--mavlink [ADDR]` makes the vehicle a
//! MAVLink endpoint instead (`cmd_serve_mavlink`, `docs/mavlink-endpoint.md`); `--px4
//! [ADDR]` serves PX4 SITL's simulator API (`cmd_serve_px4`, `docs/sitl-px4.md`).
//!
//! Binds ADDR (default `127.0.0.1:9002`, loopback; give another address to serve a
//! SITL on another machine), flies the scenario's vehicle one lockstep frame per servo
//! packet ([`rotorlab_link::ardupilot_json`]) and prints one line per start, restart
//! and idle. With `--log DIR` each run's log streams to a staged `log.csv` and is
//! committed when the run ends: when the autopilot restarts or goes quiet for
//! `--idle-timeout-s` seconds, which also ends the command. The first run's log is
//! `DIR/log.csv`, the run after the k-th restart's `DIR/restart-k/log.csv`; a run that
//! fails (the physics diverges, the socket fails) keeps its rows as `log.partial.csv`. Ctrl-C ends it without writing the log (the
//! run's staged file is left in DIR's staging directory): stop the SITL first.

use std::io::BufWriter;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, bail};
use rotorlab_data::output::OutputSet;
use rotorlab_link::ardupilot_json::{Ended, Event, Lockstep, MotorMap, Server, ServerOptions};
use rotorlab_sim::Scenario;
use rotorlab_sim::log::{CsvSink, LogSink, NullSink};

use crate::run_output::{LOG, PARTIAL_LOG, run_outputs};

/// Arguments of `rotorlab serve`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("link").required(true)))]
pub struct ServeArgs {
    /// Scenario file (TOML): the vehicle, initial state, dt, wind, sensors; its
    /// controller and setpoints are not used (the autopilot flies).
    pub scenario: PathBuf,
    /// Serve ArduPilot's SITL JSON backend on ADDR (default 127.0.0.1:9002).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:9002", group = "link")]
    pub ardupilot_json: Option<String>,
    /// Be a MAVLink 2 vehicle for a ground station at ADDR (default
    /// udpout:127.0.0.1:14550; also udpin:HOST:PORT, tcpin:HOST:PORT,
    /// serial:DEVICE:BAUD).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "udpout:127.0.0.1:14550", group = "link")]
    pub mavlink: Option<String>,
    /// Settings of --mavlink; `--speed` and `--home` also of --px4.
    #[command(flatten)]
    pub vehicle: crate::cmd_serve_mavlink::MavlinkArgs,
    /// Serve PX4 SITL's simulator MAVLink API on ADDR (TCP, default 127.0.0.1:4560;
    /// docs/sitl-px4.md).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:4560", group = "link")]
    pub px4: Option<String>,
    /// Options of --px4.
    #[command(flatten)]
    pub px4_options: crate::cmd_serve_px4::Px4Args,
    /// Write each run's log (log.csv) into DIR when it ends.
    #[arg(long, value_name = "DIR")]
    pub log: Option<PathBuf>,
    /// End after this long without packets once the autopilot has started \[s\].
    #[arg(long, default_value_t = 10.0)]
    pub idle_timeout_s: f64,
    /// Servo number (1-based) driving each rotor, in the vehicle file's rotor order
    /// (default 1,2,...: ArduCopter's motor order).
    #[arg(long, value_name = "S1,S2,...")]
    pub motor_map: Option<String>,
}

/// A run's log: the staged output set and its CSV sink.
pub(crate) struct RunLog {
    set: OutputSet,
    pub(crate) sink: CsvSink<BufWriter<std::fs::File>>,
    name: String,
}

impl RunLog {
    pub(crate) fn begin(dir: &Path, scenario: &Scenario) -> anyhow::Result<Self> {
        Self::begin_with(dir, &rotorlab_sim::run::log_columns(scenario))
    }

    /// A staged `DIR/log.csv` with these columns.
    pub(crate) fn begin_with(dir: &Path, columns: &[String]) -> anyhow::Result<Self> {
        let set = OutputSet::begin(dir)?;
        let name = dir.join(LOG).display().to_string();
        let file = BufWriter::with_capacity(1 << 16, set.create(LOG)?);
        let sink = CsvSink::new(file, columns, &name)?;
        Ok(Self { set, sink, name })
    }

    /// Flush and sync the staged log; the output set and the rows written.
    fn close(self) -> anyhow::Result<(OutputSet, u64, String)> {
        let rows = self.sink.rows();
        let file = self
            .sink
            .finish()?
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| self.name.clone())?;
        file.sync_all().with_context(|| self.name.clone())?;
        Ok((self.set, rows, self.name))
    }

    /// Commit the rows so far as `log.partial.csv`; returns its path.
    pub(crate) fn commit_partial(self) -> anyhow::Result<String> {
        let (set, _, _) = self.close()?;
        let dir = set.dir().to_path_buf();
        std::fs::rename(set.path(LOG), set.path(PARTIAL_LOG))
            .with_context(|| format!("{}: cannot keep the partial log", dir.display()))?;
        set.commit(&run_outputs())?;
        Ok(dir.join(PARTIAL_LOG).display().to_string())
    }

    pub(crate) fn commit(self) -> anyhow::Result<()> {
        let (set, rows, name) = self.close()?;
        set.commit(&run_outputs())?;
        eprintln!("wrote {name} ({rows} rows)");
        Ok(())
    }
}

fn print_event(e: &Event, dt_s: f64) {
    match e {
        Event::Started {
            peer,
            frame_rate_hz,
            steps_per_frame,
        } => eprintln!(
            "start: ArduPilot at {peer}, {frame_rate_hz} Hz frames, {steps_per_frame} physics step(s) of {dt_s} s per frame"
        ),
        Event::FrameMismatch {
            frame_rate_hz,
            steps_per_frame,
        } => eprintln!(
            "warning: a {frame_rate_hz} Hz frame is not a whole number of {dt_s} s steps; flying {steps_per_frame} step(s) per frame (ArduPilot follows the timestamps)"
        ),
        Event::Restarted { last_frame } => {
            eprintln!("restart: ArduPilot restarted after frame {last_frame}; simulation reset");
        }
        Event::Idle { t_s } => eprintln!("idle: no packets at t = {t_s:.3} s"),
    }
}

/// Run `rotorlab serve`.
pub fn run(args: &ServeArgs) -> anyhow::Result<ExitCode> {
    if let Some(address) = &args.mavlink {
        return crate::cmd_serve_mavlink::run(args, address);
    }
    if args.px4.is_some() {
        return crate::cmd_serve_px4::run(args);
    }
    if !(args.idle_timeout_s.is_finite() && args.idle_timeout_s > 0.0) {
        bail!(
            "--idle-timeout-s must be a positive number of seconds (got {})",
            args.idle_timeout_s
        );
    }
    let text = args.ardupilot_json.as_deref().unwrap_or("127.0.0.1:9002");
    let addr: SocketAddr = text.parse().map_err(|_| {
        anyhow::anyhow!("--ardupilot-json: `{text}` is not an address such as 127.0.0.1:9002")
    })?;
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
    let servos = args.motor_map.as_deref().map(MotorMap::parse).transpose()?;
    let motors = MotorMap::for_vehicle(&scenario.vehicle, servos.as_deref())?;
    let order: Vec<String> = motors
        .servos()
        .iter()
        .map(|s| (s + 1).to_string())
        .collect();
    let options = ServerOptions {
        idle_timeout: Duration::from_secs_f64(args.idle_timeout_s),
        start_timeout: None,
    };
    let mut server = Server::bind(addr, Lockstep::new(&scenario, motors)?, options)?;
    eprintln!(
        "serve: {} ({}) as ArduPilot SITL JSON physics on {}; rotors 1..{} on SERVO {}",
        scenario.name,
        scenario.vehicle.name(),
        server.local_addr()?,
        order.len(),
        order.join(",")
    );
    let dt = scenario.dt_s;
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
        let ended = match server.run(sink, &mut |e| print_event(&e, dt)) {
            Ok(e) => e,
            Err(e) => {
                // A diverged run (or a socket failure) keeps the rows logged so far.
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
        if ended == Ended::Idle {
            break;
        }
    }
    let c = server.counters();
    eprintln!(
        "served {} frames ({} duplicate, {} lost, {} late, {} malformed datagrams, {} restarts, {} replies not sent)",
        c.frames,
        c.duplicates,
        c.lost,
        c.stale,
        c.malformed,
        c.restarts,
        server.send_errors()
    );
    Ok(ExitCode::SUCCESS)
}
