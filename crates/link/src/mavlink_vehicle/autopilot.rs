//! The onboard flight-mode machine: what the ground station asks (arm, take off, a
//! mode, setpoints, sticks) in; the reference the scenario's controller flies out.
//!
//! It knows nothing of MAVLink ([`super::protocol`] translates) or sockets, so it
//! is driven and tested directly. Every request is accepted or refused with a
//! reason; every step [`Autopilot::reference`] gives the reference of the mode (or
//! `None`: disarmed, rotors stopped) and keeps the land detector, the automatic
//! disarm, the offboard-loss hold and the lost-link failsafe.
//!
//! Frames: local NED about the home (the scenario's origin), heading = ZYX yaw.

use nalgebra::Vector3;
use rotorlab_control::{
    AttitudeSetpoint, LandSetpoint, Reference, Setpoint, VelocitySetpoint, VerticalSetpoint,
};

use super::guidance;
use super::mission::{Mission, MissionItem, NoSuchItem};
use super::modes::FlightMode;
use super::params::{AutopilotParams, LinkLossAction};

/// What the vehicle knows of itself this step (from its sensor stage).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleView {
    /// Simulation time \[s\].
    pub t_s: f64,
    /// Position, local NED about home \[m\].
    pub p_ned: Vector3<f64>,
    /// Velocity NED [m/s].
    pub v_ned: Vector3<f64>,
    /// Heading (ZYX yaw) \[rad\].
    pub yaw_rad: f64,
}

/// Pilot sticks, normalised: `pitch` forward +, `roll` right +, `yaw` right + in
/// −1..1; `throttle` 0..1 (0.5 centred).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sticks {
    /// Forward (nose down) +.
    pub pitch: f64,
    /// Right (right wing down) +.
    pub roll: f64,
    /// Collective, 0 (down) ..1 (up).
    pub throttle: f64,
    /// Yaw right (clockwise from above) +.
    pub yaw: f64,
}

impl Sticks {
    /// Released sticks: centred, throttle at half.
    pub const CENTRED: Self = Self {
        pitch: 0.0,
        roll: 0.0,
        throttle: 0.5,
        yaw: 0.0,
    };
}

/// An offboard setpoint (SET_POSITION_TARGET_LOCAL_NED after its type mask): each
/// part present or not.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PositionTarget {
    /// Position, local NED \[m\].
    pub p_ned: Option<Vector3<f64>>,
    /// Velocity NED [m/s] (a feed-forward when a position is given).
    pub v_ned: Option<Vector3<f64>>,
    /// Acceleration feed-forward NED [m/s²].
    pub a_ned: Option<Vector3<f64>>,
    /// Heading \[rad\].
    pub yaw_rad: Option<f64>,
    /// Yaw rate [rad/s].
    pub yaw_rate_rad_s: Option<f64>,
}

/// What a ground station asks of the vehicle.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// Arm the motors.
    Arm,
    /// Disarm (`force`: also in the air, MAVLink's 21196 magic).
    Disarm {
        /// Disarm even in flight.
        force: bool,
    },
    /// Take off to `alt_m` above home, or to `MIS_TAKEOFF_ALT` for `None`.
    Takeoff {
        /// Target altitude above home \[m\].
        alt_m: Option<f64>,
    },
    /// Change mode.
    SetMode(FlightMode),
    /// Start the uploaded mission at its first item.
    MissionStart,
    /// A new offboard setpoint.
    Target(PositionTarget),
    /// New stick positions.
    Sticks(Sticks),
}

/// Why a request was refused (the COMMAND_ACK result and its STATUSTEXT).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refusal {
    /// Not possible in this state; may work later (MAV_RESULT_TEMPORARILY_REJECTED).
    NotNow(String),
    /// Never accepted as given (MAV_RESULT_DENIED).
    Denied(String),
}

/// Something the ground station should hear of.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// A line of text (STATUSTEXT) and whether it is a warning.
    Status {
        /// The text.
        text: String,
        /// A warning rather than information.
        warning: bool,
    },
    /// Mission item `seq` was reached (MISSION_ITEM_REACHED).
    ItemReached(u16),
}

/// MAVLink's landed states (EXTENDED_SYS_STATE `landed_state`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LandedState {
    /// On the ground.
    OnGround,
    /// Flying.
    InAir,
    /// Taking off.
    Takeoff,
    /// Landing.
    Landing,
}

/// The flight-mode machine.
#[derive(Debug, Clone)]
pub struct Autopilot {
    /// Settings (the parameter protocol may change them).
    pub params: AutopilotParams,
    pub(super) mode: FlightMode,
    pub(super) armed: bool,
    /// Where the current mode holds or flies to, when it needs one point.
    pub(super) anchor: Option<(Vector3<f64>, f64)>,
    /// The last offboard setpoint and its time.
    pub(super) target: Option<(PositionTarget, f64)>,
    /// The last sticks and their time.
    pub(super) sticks: Option<(Sticks, f64)>,
    /// The altitude the vertical channel of Altitude mode holds (NED z).
    pub(super) alt_hold_z: Option<f64>,
    /// The mission and the item flown.
    pub(super) mission: Mission,
    /// RTL: the return altitude is reached; flying home.
    pub(super) returning: bool,
    /// RTL: above home; descending.
    pub(super) rtl_landing: bool,
    /// Position mode: the sticks were out of centre last step.
    pub(super) sticks_moving: bool,
    /// Time of the last reference \[s\] (for integrating stick rates).
    pub(super) last_t: Option<f64>,
    landed: bool,
    landed_since: Option<f64>,
    armed_at: f64,
    has_flown: bool,
    link_lost: bool,
    /// Collective thrust of hover and at full throttle \[N\] (Stabilized mode).
    pub(super) thrust_hover_n: f64,
    pub(super) thrust_max_n: f64,
    events: Vec<Event>,
}

/// Heights above the ground below which the vehicle may be landed \[m\], and the
/// speed below which it is still [m/s] (the land detector).
const LANDED_HEIGHT_M: f64 = 0.15;
const LANDED_SPEED_M_S: f64 = 0.3;

impl Autopilot {
    /// A disarmed vehicle on the ground in Position mode (PX4's default), with the
    /// collective thrust of hover and at full throttle for Stabilized mode \[N\].
    #[must_use]
    pub fn new(params: AutopilotParams, thrust_hover_n: f64, thrust_max_n: f64) -> Self {
        Self {
            params,
            mode: FlightMode::Position,
            armed: false,
            anchor: None,
            target: None,
            sticks: None,
            alt_hold_z: None,
            mission: Mission::default(),
            returning: false,
            rtl_landing: false,
            sticks_moving: false,
            last_t: None,
            landed: true,
            landed_since: Some(0.0),
            armed_at: 0.0,
            has_flown: false,
            link_lost: false,
            thrust_hover_n,
            thrust_max_n,
            events: Vec::new(),
        }
    }

    /// The flight mode.
    #[must_use]
    pub fn mode(&self) -> FlightMode {
        self.mode
    }

    /// Whether the motors are armed.
    #[must_use]
    pub fn armed(&self) -> bool {
        self.armed
    }

    /// The last sticks received, if any.
    #[must_use]
    pub fn sticks_now(&self) -> Option<Sticks> {
        self.sticks.map(|(s, _)| s)
    }

    /// The mission (items and the one flown).
    #[must_use]
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// Replace the mission (an upload); the vehicle keeps flying its mode.
    pub fn set_mission(&mut self, items: Vec<MissionItem>) {
        self.mission = Mission::new(items);
    }

    /// Make the mission's item `seq` the next one flown.
    ///
    /// # Errors
    /// [`Refusal::Denied`] when there is no such item.
    pub fn set_current_item(&mut self, seq: u16) -> Result<(), Refusal> {
        self.mission
            .set_current(seq)
            .map_err(|NoSuchItem(n)| Refusal::Denied(format!("mission has no item {n}")))
    }

    /// The landed state for EXTENDED_SYS_STATE.
    #[must_use]
    pub fn landed_state(&self) -> LandedState {
        match (self.landed, self.armed, self.mode) {
            (true, _, _) => LandedState::OnGround,
            (false, _, FlightMode::Takeoff) => LandedState::Takeoff,
            (false, _, FlightMode::Land) => LandedState::Landing,
            (false, _, FlightMode::ReturnToLaunch) if self.rtl_landing => LandedState::Landing,
            _ => LandedState::InAir,
        }
    }

    /// What happened since the last call.
    pub fn take_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }

    pub(super) fn say(&mut self, text: impl Into<String>, warning: bool) {
        self.events.push(Event::Status {
            text: text.into(),
            warning,
        });
    }

    pub(super) fn reached(&mut self, seq: u16) {
        self.events.push(Event::ItemReached(seq));
    }

    /// Handle one request.
    ///
    /// # Errors
    /// [`Refusal`] with the reason; the state is unchanged.
    pub fn request(&mut self, r: Request, now: &VehicleView) -> Result<(), Refusal> {
        match r {
            Request::Arm => {
                if self.armed {
                    return Ok(());
                }
                if !self.landed {
                    return Err(Refusal::NotNow("arming refused: not landed".into()));
                }
                if matches!(self.mode, FlightMode::Land | FlightMode::ReturnToLaunch) {
                    return Err(Refusal::NotNow(format!(
                        "arming refused in {}",
                        self.mode.name()
                    )));
                }
                self.armed = true;
                self.armed_at = now.t_s;
                self.has_flown = false;
                self.enter(self.mode, now);
                self.say("armed", false);
            }
            Request::Disarm { force } => {
                if !self.armed {
                    return Ok(());
                }
                if !self.landed && !force {
                    return Err(Refusal::NotNow(
                        "disarming refused: not landed (force with param2 = 21196)".into(),
                    ));
                }
                self.disarm("disarmed");
            }
            Request::Takeoff { alt_m } => {
                let alt = alt_m.unwrap_or(self.params.takeoff_alt_m);
                if !(alt.is_finite() && alt > 0.0 && alt <= 1000.0) {
                    return Err(Refusal::Denied(format!(
                        "takeoff refused: altitude {alt} m above home is not in (0, 1000] m"
                    )));
                }
                if !self.armed {
                    return Err(Refusal::NotNow("takeoff refused: arm first".into()));
                }
                self.anchor = Some((Vector3::new(now.p_ned.x, now.p_ned.y, -alt), now.yaw_rad));
                self.set_mode_raw(FlightMode::Takeoff);
                self.say(format!("takeoff to {alt:.1} m"), false);
            }
            Request::SetMode(m) => self.set_mode(m, now)?,
            Request::MissionStart => {
                if self.mission.items().is_empty() {
                    return Err(Refusal::Denied("mission start refused: no mission".into()));
                }
                self.mission.restart();
                self.set_mode(FlightMode::Mission, now)?;
            }
            Request::Target(t) => self.target = Some((t, now.t_s)),
            Request::Sticks(s) => self.sticks = Some((s, now.t_s)),
        }
        Ok(())
    }

    /// Switch to mode `m` (its preconditions checked).
    fn set_mode(&mut self, m: FlightMode, now: &VehicleView) -> Result<(), Refusal> {
        if m == self.mode {
            return Ok(());
        }
        match m {
            FlightMode::Offboard => {
                let fresh = self
                    .target
                    .is_some_and(|(_, t)| now.t_s - t <= self.params.offboard_loss_timeout_s);
                if !fresh {
                    return Err(Refusal::NotNow(
                        "OFFBOARD refused: no setpoint stream (send SET_POSITION_TARGET_LOCAL_NED first)"
                            .into(),
                    ));
                }
            }
            FlightMode::Mission if self.mission.items().is_empty() => {
                return Err(Refusal::Denied(
                    "MISSION refused: no mission uploaded".into(),
                ));
            }
            FlightMode::Takeoff => {
                if !self.armed {
                    return Err(Refusal::NotNow("TAKEOFF refused: arm first".into()));
                }
                let alt = self.params.takeoff_alt_m;
                self.anchor = Some((Vector3::new(now.p_ned.x, now.p_ned.y, -alt), now.yaw_rad));
                self.set_mode_raw(m);
                return Ok(());
            }
            _ => {}
        }
        self.enter(m, now);
        Ok(())
    }

    fn set_mode_raw(&mut self, m: FlightMode) {
        if m != self.mode {
            self.mode = m;
            self.say(format!("mode {}", m.name()), false);
        }
    }

    /// Enter mode `m` from the vehicle's present state.
    pub(super) fn enter(&mut self, m: FlightMode, now: &VehicleView) {
        let mut p = now.p_ned;
        if m == FlightMode::ReturnToLaunch {
            // Climb to the return altitude if lower (NED z up is negative).
            p.z = p.z.min(-self.params.rtl_return_alt_m);
        }
        self.anchor = Some((p, now.yaw_rad));
        self.alt_hold_z = Some(now.p_ned.z);
        self.returning = false;
        self.rtl_landing = false;
        self.sticks_moving = false;
        self.set_mode_raw(m);
    }

    fn disarm(&mut self, why: &str) {
        self.armed = false;
        self.landed = true;
        self.say(why.to_string(), false);
        if matches!(
            self.mode,
            FlightMode::Land
                | FlightMode::ReturnToLaunch
                | FlightMode::Takeoff
                | FlightMode::Mission
        ) {
            self.mode = FlightMode::Hold;
        }
    }

    /// The reference of this step, `None` while disarmed. `gcs_silence_s` is how
    /// long the ground station's heartbeat has been silent (wall clock), `None`
    /// before it was first heard.
    pub fn reference(
        &mut self,
        now: &VehicleView,
        gcs_silence_s: Option<f64>,
    ) -> Option<Reference> {
        self.detect_landing(now);
        if !self.armed {
            return None;
        }
        self.check_link(gcs_silence_s, now);
        if self.mode == FlightMode::Offboard
            && self
                .target
                .is_none_or(|(_, t)| now.t_s - t > self.params.offboard_loss_timeout_s)
        {
            self.say("offboard setpoints lost: holding", true);
            self.enter(FlightMode::Hold, now);
        }
        if self.mode.is_manual()
            && self
                .sticks
                .is_some_and(|(_, t)| now.t_s - t > self.params.offboard_loss_timeout_s)
        {
            // Stale sticks: released sticks, as a receiver's failsafe would centre them.
            self.sticks = None;
        }
        let r = guidance::reference(self, now);
        if self.armed { Some(r) } else { None }
    }

    /// The land detector and the automatic disarm.
    fn detect_landing(&mut self, now: &VehicleView) {
        let near_ground = now.p_ned.z > -LANDED_HEIGHT_M;
        let still = now.v_ned.norm() < LANDED_SPEED_M_S;
        let descending_mode = matches!(self.mode, FlightMode::Land)
            || (self.mode == FlightMode::ReturnToLaunch && self.rtl_landing)
            || (self.mode == FlightMode::Mission && self.mission.landing());
        if !near_ground {
            self.landed = false;
            self.landed_since = None;
            if self.armed {
                self.has_flown = true;
            }
            return;
        }
        let may_land = descending_mode || !self.has_flown || !self.armed;
        if !still || !may_land {
            return;
        }
        let since = *self.landed_since.get_or_insert(now.t_s);
        self.landed = true;
        if !self.armed {
            return;
        }
        if self.has_flown && now.t_s - since >= self.params.disarm_landed_s {
            self.disarm("landed: disarmed");
        } else if !self.has_flown
            && self.mode != FlightMode::Takeoff
            && self.params.disarm_preflight_s > 0.0
            && now.t_s - self.armed_at >= self.params.disarm_preflight_s
        {
            self.disarm("no takeoff: disarmed");
        }
    }

    /// The lost-link failsafe (once per loss).
    fn check_link(&mut self, silence: Option<f64>, now: &VehicleView) {
        let lost = silence.is_some_and(|s| s > self.params.link_loss_timeout_s);
        if lost && !self.link_lost {
            self.link_lost = true;
            let action = self.params.link_loss_action;
            let mode = match action {
                LinkLossAction::None => None,
                LinkLossAction::Hold => Some(FlightMode::Hold),
                LinkLossAction::ReturnToLaunch => Some(FlightMode::ReturnToLaunch),
                LinkLossAction::Land => Some(FlightMode::Land),
            };
            self.say("ground station link lost", true);
            if let Some(m) = mode
                && m != self.mode
            {
                self.enter(m, now);
            }
        } else if !lost && self.link_lost {
            self.link_lost = false;
            self.say("ground station link regained", false);
        }
    }

    /// The Stabilized-mode collective for throttle `z` ∈ 0..1: linear to hover at
    /// 0.5, then to the full thrust (PX4's `MPC_THR_CURVE` "rescale to hover").
    #[must_use]
    pub fn throttle_thrust_n(&self, z: f64) -> f64 {
        let z = z.clamp(0.0, 1.0);
        if z <= 0.5 {
            2.0 * z * self.thrust_hover_n
        } else {
            self.thrust_hover_n + (2.0 * z - 1.0) * (self.thrust_max_n - self.thrust_hover_n)
        }
    }

    pub(super) fn hold_reference(&self, now: &VehicleView) -> Reference {
        let (p, yaw) = self.anchor.unwrap_or((now.p_ned, now.yaw_rad));
        Reference::Position(Setpoint::hold(p, yaw))
    }

    pub(super) fn land_reference(&self, x: f64, y: f64, yaw: f64) -> Reference {
        Reference::Land(LandSetpoint {
            x_ned: x,
            y_ned: y,
            yaw,
            descent_m_s: Some(self.params.land_speed_m_s),
        })
    }

    pub(super) fn attitude_reference(
        roll: f64,
        pitch: f64,
        yaw: f64,
        v: VerticalSetpoint,
    ) -> Reference {
        Reference::Attitude(AttitudeSetpoint {
            roll,
            pitch,
            yaw,
            vertical: v,
        })
    }

    pub(super) fn velocity_reference(v_ned: Vector3<f64>, yaw_rate: f64) -> Reference {
        Reference::Velocity(VelocitySetpoint { v_ned, yaw_rate })
    }
}
