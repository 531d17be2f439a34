//! The TCP server: PX4 SITL's `simulator_mavlink` connects as a client to the
//! simulator's port (4560 + instance; `px4-rc.simulator`: `simulator_mavlink start -c
//! $simulator_tcp_port`) and retries until the simulator accepts. One connection is
//! one PX4 run: a new connection (PX4 restarted) resets the simulation; a closed one
//! ends the run.
//!
//! Pacing: the physics is the master clock in lockstep, so PX4 runs as fast as the
//! link answers. [`ServerOptions::speed`] holds the link to `speed` × real time
//! (1 by default: PX4's estimator was seen to need real-time pacing for a stable
//! heading estimate when flown with QGroundControl in the loop); `None` answers as
//! fast as possible. Before PX4's first actuator message the link flies free frames
//! at `speed` × real time (real time when `None`), so PX4 boots on the simulation's
//! clock. A run behind real time by more than 100 ms does not catch up in a burst:
//! its pacing clock is moved instead.

use std::io::Write;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::time::{Duration, Instant};

use mavlink::dialects::common::MavMessage;
use mavlink::error::MessageReadError;
use rotorlab_sim::log::LogSink;

use super::lockstep::{Counters, Handled, Px4Lockstep};
use crate::LinkError;

/// PX4 SITL's simulator port for instance 0 (`px4-rc.simulator`: 4560 + instance).
pub const DEFAULT_PORT: u16 = 4560;

/// How often a waiting server looks at its socket.
const POLL: Duration = Duration::from_millis(1);

/// How far behind its pacing clock a run may fall before the clock is moved.
const MAX_LAG: Duration = Duration::from_millis(100);

/// Why [`Px4Server::run`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// PX4 closed the connection (it stopped or is restarting); the next
    /// [`Px4Server::run`] waits for its next connection and resets the simulation.
    Disconnected,
    /// No message for the idle timeout once lockstep began, or no connection within
    /// the start timeout.
    Idle,
}

/// What the server reports while it runs (the command line prints one line each).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// PX4 connected; the run starts at `t_s` (0 after a reset).
    Connected {
        /// PX4's address.
        peer: SocketAddr,
        /// Whether this connection reset the simulation (not the first run).
        restarted: bool,
    },
    /// PX4's first actuator message of the run arrived: lockstep begins.
    Lockstep {
        /// Model time \[s\].
        t_s: f64,
        /// Frames flown free before it.
        free_frames: u64,
    },
    /// PX4 closed the connection.
    Disconnected {
        /// Model time reached \[s\].
        t_s: f64,
    },
    /// No messages for the idle timeout.
    Idle {
        /// Model time reached \[s\].
        t_s: f64,
    },
}

/// Server options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServerOptions {
    /// End a run after this long without a message once lockstep began.
    pub idle_timeout: Duration,
    /// End a wait for a connection after this long (`None`: wait for ever).
    pub start_timeout: Option<Duration>,
    /// Real-time factor (`Some(1.0)`: real time; `None`: as fast as PX4 answers).
    pub speed: Option<f64>,
}

impl Default for ServerOptions {
    fn default() -> Self {
        Self {
            idle_timeout: Duration::from_secs(10),
            start_timeout: None,
            speed: Some(1.0),
        }
    }
}

/// A bound listener with its lockstep run.
#[derive(Debug)]
pub struct Px4Server<'a> {
    listener: TcpListener,
    lockstep: Px4Lockstep<'a>,
    options: ServerOptions,
    runs: u64,
}

/// The wall-clock pacing of one run.
#[derive(Debug)]
struct Pacer {
    epoch: Instant,
    t0_s: f64,
}

impl Pacer {
    fn new(t0_s: f64) -> Self {
        Self {
            epoch: Instant::now(),
            t0_s,
        }
    }

    /// Wall time at which model time `t_s` is due at `speed`.
    fn due(&self, t_s: f64, speed: f64) -> Instant {
        let dt = ((t_s - self.t0_s) / speed).max(0.0);
        self.epoch + Duration::from_secs_f64(dt)
    }

    /// Sleep until `t_s` is due at `speed`; a run far behind moves its clock.
    fn wait(&mut self, t_s: f64, speed: f64) {
        let due = self.due(t_s, speed);
        let now = Instant::now();
        if due > now {
            std::thread::sleep(due - now);
        } else if now - due > MAX_LAG {
            self.epoch += now - due;
        }
    }
}

/// Whether a read error only means "nothing yet".
fn timed_out(e: &std::io::Error) -> bool {
    use std::io::ErrorKind as K;
    matches!(e.kind(), K::WouldBlock | K::TimedOut | K::Interrupted)
}

impl<'a> Px4Server<'a> {
    /// Bind `addr` (e.g. `127.0.0.1:4560`; port 0 for an ephemeral one).
    ///
    /// # Errors
    /// [`LinkError::Io`] when the address cannot be bound; [`LinkError::Px4`] for a
    /// speed that is not a positive number.
    pub fn bind(
        addr: SocketAddr,
        lockstep: Px4Lockstep<'a>,
        options: ServerOptions,
    ) -> Result<Self, LinkError> {
        if let Some(s) = options.speed
            && !(s.is_finite() && s > 0.0)
        {
            return Err(LinkError::Px4(format!(
                "the speed must be a positive real-time factor (got {s})"
            )));
        }
        let listener =
            TcpListener::bind(addr).map_err(|e| LinkError::io(format!("bind {addr}"), &e))?;
        listener
            .set_nonblocking(true)
            .map_err(|e| LinkError::io("set the listener non-blocking", &e))?;
        Ok(Self {
            listener,
            lockstep,
            options,
            runs: 0,
        })
    }

    /// The bound address.
    ///
    /// # Errors
    /// [`LinkError::Io`].
    pub fn local_addr(&self) -> Result<SocketAddr, LinkError> {
        self.listener
            .local_addr()
            .map_err(|e| LinkError::io("local address", &e))
    }

    /// Change how long [`Px4Server::run`] waits for a connection (`None`: for ever),
    /// e.g. a shorter wait for PX4 to come back after a disconnect.
    pub fn set_start_timeout(&mut self, timeout: Option<Duration>) {
        self.options.start_timeout = timeout;
    }

    /// The lockstep run (counters, time, state).
    #[must_use]
    pub fn lockstep(&self) -> &Px4Lockstep<'a> {
        &self.lockstep
    }

    /// The counters of the lockstep run.
    #[must_use]
    pub fn counters(&self) -> Counters {
        self.lockstep.counters()
    }

    /// Wait for PX4's connection (`None` after the start timeout).
    fn accept(&self) -> Result<Option<(TcpStream, SocketAddr)>, LinkError> {
        let since = Instant::now();
        loop {
            match self.listener.accept() {
                Ok(c) => return Ok(Some(c)),
                Err(e) if timed_out(&e) => {
                    if self
                        .options
                        .start_timeout
                        .is_some_and(|s| since.elapsed() >= s)
                    {
                        return Ok(None);
                    }
                    std::thread::sleep(Duration::from_millis(5));
                }
                Err(e) => return Err(LinkError::io("accept", &e)),
            }
        }
    }

    /// Serve one PX4 run: wait for a connection, then answer until PX4 disconnects or
    /// goes quiet. Log rows go to `sink`; `events` hears of connections, the start of
    /// lockstep, disconnects and idling.
    ///
    /// # Errors
    /// [`LinkError::Io`] for a socket failure other than a closed connection; the
    /// physics' or the sink's error.
    pub fn run(
        &mut self,
        sink: &mut dyn LogSink,
        events: &mut dyn FnMut(Event),
    ) -> Result<Ended, LinkError> {
        let Some((stream, peer)) = self.accept()? else {
            return Ok(Ended::Idle);
        };
        let restarted = self.runs > 0;
        if restarted {
            self.lockstep.restart()?;
        }
        self.runs += 1;
        events(Event::Connected { peer, restarted });
        let setup = |e: std::io::Error| LinkError::io(format!("connection from {peer}"), &e);
        stream.set_nonblocking(false).map_err(setup)?;
        stream.set_nodelay(true).map_err(setup)?;
        stream.set_read_timeout(Some(POLL)).map_err(setup)?;
        let mut writer = stream.try_clone().map_err(setup)?;
        let mut reader = mavlink::MavlinkReader::new(stream);
        let mut out = Vec::with_capacity(512);
        let mut pacer = Pacer::new(self.lockstep.simulation().time());
        let frame_s = self.lockstep.options().frame_s;
        self.lockstep.start(&mut out)?;
        let mut last_rx = Instant::now();
        let disconnected = |l: &Px4Lockstep<'_>, events: &mut dyn FnMut(Event)| {
            events(Event::Disconnected {
                t_s: l.simulation().time(),
            });
            Ok(Ended::Disconnected)
        };
        if writer.write_all(&out).is_err() {
            return disconnected(&self.lockstep, events);
        }
        loop {
            match reader.read_any_message::<MavMessage>() {
                Ok((_, msg)) => {
                    last_rx = Instant::now();
                    out.clear();
                    let was_lockstep = self.lockstep.in_lockstep();
                    let free = self.lockstep.counters().free_frames;
                    if self.lockstep.handle(&msg, sink, &mut out)? == Handled::Stepped {
                        if !was_lockstep {
                            events(Event::Lockstep {
                                t_s: self.lockstep.simulation().time() - frame_s,
                                free_frames: free,
                            });
                        }
                        if let Some(speed) = self.options.speed {
                            pacer.wait(self.lockstep.simulation().time(), speed);
                        }
                        if writer.write_all(&out).is_err() {
                            return disconnected(&self.lockstep, events);
                        }
                    }
                }
                Err(MessageReadError::Io(e)) if timed_out(&e) => {
                    if self.lockstep.in_lockstep() {
                        if last_rx.elapsed() >= self.options.idle_timeout {
                            events(Event::Idle {
                                t_s: self.lockstep.simulation().time(),
                            });
                            return Ok(Ended::Idle);
                        }
                        continue;
                    }
                    // PX4 is booting: fly free frames at the pace.
                    let speed = self.options.speed.unwrap_or(1.0);
                    let next = self.lockstep.simulation().time() + frame_s;
                    if Instant::now() >= pacer.due(next, speed) {
                        out.clear();
                        self.lockstep.free_frame(sink, &mut out)?;
                        if writer.write_all(&out).is_err() {
                            return disconnected(&self.lockstep, events);
                        }
                    }
                }
                Err(MessageReadError::Io(_)) => return disconnected(&self.lockstep, events),
                Err(MessageReadError::Parse(_)) => self.lockstep.count_malformed(),
            }
        }
    }
}
