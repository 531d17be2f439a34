//! The ArduPilot SITL JSON physics backend: ArduPilot's flight code, rotorlab's physics.
//!
//! ArduPilot's SITL started with `--model JSON:<ip>` (`libraries/SITL/SIM_JSON.cpp`)
//! sends a binary servo packet ([`packet`]) per physics frame over UDP to port 9002
//! and waits for the vehicle state as one line of JSON ([`reply`]). rotorlab turns the
//! PWM into rotor speed commands through the vehicle file's `command_map` ([`motors`]),
//! flies the scenario for one frame in lockstep ([`lockstep`]: duplicates, restarts,
//! lost and late frames) and answers from its [`server`]. `docs/sitl-ardupilot.md` is
//! the user's guide.

pub mod lockstep;
pub mod motors;
pub mod packet;
pub mod reply;
pub mod server;

pub use lockstep::{Counters, FrameKind, Lockstep};
pub use motors::MotorMap;
pub use packet::{PacketError, ServoPacket, parse};
pub use reply::{ImuReply, StateReply};
pub use server::{Ended, Event, Server, ServerOptions};
