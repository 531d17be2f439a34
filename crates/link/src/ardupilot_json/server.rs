//! The UDP server: ArduPilot's SITL sends servo packets to the physics backend's
//! port (9002 by default) and expects each reply at the address the packet came from
//! (`libraries/SITL/examples/JSON/readme.md`).

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use rotorlab_sim::log::LogSink;

use super::lockstep::{Counters, FrameKind, Lockstep};
use super::packet::{ServoPacket, parse};
use crate::LinkError;

/// ArduPilot's default physics port (`SIM_JSON.h`, `control_port = 9002`).
pub const DEFAULT_PORT: u16 = 9002;

/// Why [`Server::run`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// No packet for the idle timeout after the run started.
    Idle,
    /// The autopilot restarted; the restart packet is kept and starts the next
    /// [`Server::run`] (the previous run's log is complete).
    Restart,
}

/// What the server reports while it runs (the command line prints one line each).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// The first frame of a run arrived.
    Started {
        /// The autopilot's address.
        peer: SocketAddr,
        /// Its frame rate \[Hz\].
        frame_rate_hz: u16,
        /// Physics steps flown per frame.
        steps_per_frame: u64,
    },
    /// A frame's time is not a whole number of physics steps (reported once).
    FrameMismatch {
        /// The frame rate \[Hz\].
        frame_rate_hz: u16,
        /// Steps flown per frame instead.
        steps_per_frame: u64,
    },
    /// The autopilot restarted.
    Restarted {
        /// The last frame count of the previous run.
        last_frame: u32,
    },
    /// No packets for the idle timeout.
    Idle {
        /// Model time reached \[s\].
        t_s: f64,
    },
}

/// Server options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServerOptions {
    /// End a run after this long without a packet once it has started.
    pub idle_timeout: Duration,
    /// End a wait for the first packet after this long (`None`: wait for ever).
    pub start_timeout: Option<Duration>,
}

impl Default for ServerOptions {
    fn default() -> Self {
        Self {
            idle_timeout: Duration::from_secs(10),
            start_timeout: None,
        }
    }
}

/// A bound socket with its lockstep run.
#[derive(Debug)]
pub struct Server<'a> {
    socket: UdpSocket,
    lockstep: Lockstep<'a>,
    options: ServerOptions,
    pending: Option<(ServoPacket, SocketAddr)>,
    send_errors: u64,
}

/// Whether a receive error only means "nothing yet" (or a stale ICMP error from a
/// peer that went away, which Linux reports on the next receive).
fn transient(e: &std::io::Error) -> bool {
    use std::io::ErrorKind as K;
    matches!(
        e.kind(),
        K::WouldBlock | K::TimedOut | K::Interrupted | K::ConnectionRefused | K::ConnectionReset
    )
}

impl<'a> Server<'a> {
    /// Bind `addr` (e.g. `127.0.0.1:9002`; port 0 for an ephemeral one).
    ///
    /// # Errors
    /// [`LinkError::Io`] when the address cannot be bound.
    pub fn bind(
        addr: SocketAddr,
        lockstep: Lockstep<'a>,
        options: ServerOptions,
    ) -> Result<Self, LinkError> {
        let socket =
            UdpSocket::bind(addr).map_err(|e| LinkError::io(format!("bind {addr}"), &e))?;
        let poll = options
            .idle_timeout
            .clamp(Duration::from_millis(1), Duration::from_millis(100));
        socket
            .set_read_timeout(Some(poll))
            .map_err(|e| LinkError::io("set read timeout", &e))?;
        Ok(Self {
            socket,
            lockstep,
            options,
            pending: None,
            send_errors: 0,
        })
    }

    /// The bound address.
    ///
    /// # Errors
    /// [`LinkError::Io`].
    pub fn local_addr(&self) -> Result<SocketAddr, LinkError> {
        self.socket
            .local_addr()
            .map_err(|e| LinkError::io("local address", &e))
    }

    /// The lockstep run (counters, time, state).
    #[must_use]
    pub fn lockstep(&self) -> &Lockstep<'a> {
        &self.lockstep
    }

    /// The counters of the lockstep run.
    #[must_use]
    pub fn counters(&self) -> Counters {
        self.lockstep.counters()
    }

    /// Replies that could not be sent.
    #[must_use]
    pub fn send_errors(&self) -> u64 {
        self.send_errors
    }

    /// Serve one run: answer packets until the autopilot goes quiet or restarts. Log
    /// rows go to `sink`; `events` hears of starts, restarts and idling.
    ///
    /// # Errors
    /// [`LinkError::Io`] for a socket failure other than a timeout; the physics' or
    /// the sink's error. A wait for the first packet longer than
    /// [`ServerOptions::start_timeout`] ends as [`Ended::Idle`].
    pub fn run(
        &mut self,
        sink: &mut dyn LogSink,
        events: &mut dyn FnMut(Event),
    ) -> Result<Ended, LinkError> {
        let mut buf = [0u8; 512];
        let waiting_since = Instant::now();
        let mut last_packet: Option<Instant> = None;
        loop {
            let (pkt, from) = if let Some(p) = self.pending.take() {
                p
            } else {
                match self.socket.recv_from(&mut buf) {
                    Ok((len, from)) => {
                        last_packet = Some(Instant::now());
                        match parse(buf.get(..len).unwrap_or(&[])) {
                            Ok(p) => (p, from),
                            Err(_) => {
                                self.lockstep.count_malformed();
                                continue;
                            }
                        }
                    }
                    Err(e) if transient(&e) => match last_packet {
                        Some(t) if t.elapsed() >= self.options.idle_timeout => {
                            events(Event::Idle {
                                t_s: self.lockstep.simulation().time(),
                            });
                            return Ok(Ended::Idle);
                        }
                        None if self
                            .options
                            .start_timeout
                            .is_some_and(|s| waiting_since.elapsed() >= s) =>
                        {
                            return Ok(Ended::Idle);
                        }
                        _ => continue,
                    },
                    Err(e) => return Err(LinkError::io("receive", &e)),
                }
            };
            last_packet.get_or_insert_with(Instant::now);
            let kind = self.lockstep.classify(pkt.frame_count);
            match kind {
                FrameKind::Restart => {
                    events(Event::Restarted {
                        last_frame: self.lockstep.last_frame().unwrap_or(0),
                    });
                    // The next run starts from this packet on a fresh simulation.
                    self.lockstep.restart()?;
                    self.pending = Some((pkt, from));
                    return Ok(Ended::Restart);
                }
                FrameKind::Start => events(Event::Started {
                    peer: from,
                    frame_rate_hz: pkt.frame_rate_hz,
                    steps_per_frame: self.lockstep.steps_per_frame(pkt.frame_rate_hz),
                }),
                _ => {}
            }
            let had_mismatch = self.lockstep.frame_mismatch().is_some();
            if let Some(reply) = self.lockstep.handle(&pkt, sink)?
                && self.socket.send_to(reply, from).is_err()
            {
                self.send_errors += 1;
            }
            if !had_mismatch && let Some((f, n)) = self.lockstep.frame_mismatch() {
                events(Event::FrameMismatch {
                    frame_rate_hz: f,
                    steps_per_frame: n,
                });
            }
        }
    }
}
