//! Identified closed-loop vehicles: the vehicle *with its onboard autopilot* as
//! linear channel models from system identification, coupled with nonlinear
//! kinematics for position and heading.
//!
//! This is the "black box" of seed `000_0c5d9b5842edcee3.txt` §VI (the AR.Drone
//! characterised from its four command inputs) and the model of seed
//! `001_4e85cbc9babbdfaf.txt` ch. 3, "identified linear models coupled with
//! non-linear equations for aircraft kinematics": each of four channels is an LTI
//! state-space model (a model file of `rotorlab-lti`, with its input delay) from a
//! stick command to its primary response:
//!
//! | channel | input (RC channel) | model output used |
//! |---|---|---|
//! | `roll` | RC 1 | lateral velocity `v` (heading frame) \[m/s\]; roll angle φ = a state \[rad\] |
//! | `pitch` | RC 2 | longitudinal velocity `u` (heading frame) \[m/s\]; pitch angle θ = a state \[rad\] |
//! | `throttle` | RC 3 | vertical velocity `w`, NED down \[m/s\] |
//! | `yaw` | RC 4 | yaw rate `r` \[rad/s\] |
//!
//! The plant's inputs are the four RC channels in µs (PWM), ArduCopter's order
//! (roll, pitch, throttle, yaw). Each channel maps its PWM to the model input as the
//! autopilot does ([`StickMap`], seed 001 §4.2.1 and Table 4.2: deadband about the
//! trim value, then a fraction of the full stick times the channel's full scale).
//!
//! Kinematics (seed 001 §3.1 with the small-angle attitude kinematics of §3.2.1,
//! heading kept nonlinear): ψ̇ = r; `v_ned = R_z(ψ) [u, v, 0]ᵀ + [0, 0, w]ᵀ`; attitude
//! `q_ned_from_frd` = ZYX Euler (φ, θ, ψ); body rates from the Euler rates
//! (φ̇, θ̇ from the channel derivatives, ψ̇ = r).
//!
//! Wind acts through the identified velocity damping: the velocity in the damping
//! term `X_u u` is air-relative (seed 001 §3.1: "m X_u u is the longitudinal damping
//! force"), so a channel's derivative gains `−A e_j (V_wind / c_j)`, where state j is
//! the velocity state its output reads and `c_j` that output's scale.
//!
//! Input delays of the channel models are applied by the simulator as transport
//! delays of the inputs ([`crate::Plant::input_delays_s`]); the plant itself stays a
//! pure function of its state.

mod channel;
mod file;
mod plant_impl;
mod stick;

pub use channel::{Channel, ChannelRoles, MAX_CHANNEL_STATES};
pub use file::{
    BUILTIN_IDENTIFIED, BUILTIN_MODELS, builtin_identified_text, builtin_model_text,
    identified_builtin_names, vehicle_kind,
};
pub use stick::StickMap;

use nalgebra::Vector3;

/// The four channels, in RC order.
pub const CHANNELS: [&str; 4] = ["roll", "pitch", "throttle", "yaw"];

/// Index of the roll channel (RC 1).
pub const ROLL: usize = 0;
/// Index of the pitch channel (RC 2).
pub const PITCH: usize = 1;
/// Index of the throttle channel (RC 3).
pub const THROTTLE: usize = 2;
/// Index of the yaw channel (RC 4).
pub const YAW: usize = 3;

/// State of an identified vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdentifiedState {
    /// Position of the reference point, NED \[m\].
    pub p_ned: Vector3<f64>,
    /// Heading ψ \[rad\] (not wrapped while integrating).
    pub yaw_rad: f64,
    /// Channel model states, `x[channel][i]` in the model's own units.
    pub x: [[f64; MAX_CHANNEL_STATES]; 4],
    /// Model inputs of the four channels over the step that led here (the body
    /// rates of the truth contain them).
    pub delta: [f64; 4],
}

/// An identified closed-loop vehicle (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifiedVehicle {
    name: String,
    /// The rotor vehicle the models were identified on (a built-in name or a path).
    airframe: String,
    description: String,
    sources: Vec<String>,
    channels: [Channel; 4],
}

impl IdentifiedVehicle {
    /// Assemble a vehicle from its four channels, in [`CHANNELS`] order.
    #[must_use]
    pub fn new(
        name: String,
        description: String,
        sources: Vec<String>,
        channels: [Channel; 4],
    ) -> Self {
        Self {
            name,
            airframe: String::new(),
            description,
            sources,
            channels,
        }
    }

    /// The vehicle's name.
    #[must_use]
    pub fn vehicle_name(&self) -> &str {
        &self.name
    }

    /// The rotor vehicle the channel models were identified on (a built-in name or a
    /// path relative to the vehicle file): its airframe data (contact points, mass)
    /// is what a scenario checks the start against.
    #[must_use]
    pub fn airframe(&self) -> &str {
        &self.airframe
    }

    /// Free-text description from the file.
    #[must_use]
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Where the numbers come from.
    #[must_use]
    pub fn sources(&self) -> &[String] {
        &self.sources
    }

    /// The channel `i` ([`ROLL`], [`PITCH`], [`THROTTLE`], [`YAW`]).
    #[must_use]
    pub fn channel(&self, i: usize) -> &Channel {
        &self.channels[i.min(3)]
    }

    /// The RC command (µs) that holds every channel at its trim (zero model input).
    #[must_use]
    pub fn trim_command_us(&self) -> [f64; 4] {
        std::array::from_fn(|i| self.channels[i].stick().bias_us)
    }

    /// Model inputs of the four channels for the RC command `rc_us`.
    #[must_use]
    pub fn model_inputs(&self, rc_us: &[f64]) -> [f64; 4] {
        std::array::from_fn(|i| {
            let pwm = rc_us.get(i).copied().unwrap_or(f64::NAN);
            self.channels[i].stick().model_input(pwm)
        })
    }
}
