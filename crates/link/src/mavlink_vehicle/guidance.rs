//! The reference each flight mode flies, from the vehicle's state, the sticks, the
//! offboard setpoint or the mission.
//!
//! Sticks (PX4's manual modes): Stabilized maps the stick to tilt
//! (`MPC_MAN_TILT_MAX` at full deflection), yaw rate (`MPC_MAN_Y_MAX`) and the
//! collective through [`Autopilot::throttle_thrust_n`]; Altitude replaces the
//! collective by a climb rate (`MPC_Z_VEL_MAX_UP/DN`) integrated into the held
//! altitude; Position commands horizontal velocity in the heading frame
//! (`MPC_VEL_MANUAL`, `v_n = cos ψ·u − sin ψ·v`, `v_e = sin ψ·u + cos ψ·v`) and holds
//! the position where the sticks are released. A throttle within ±10 % of the full
//! range about centre commands no climb (seed 001 §4.1: "AltHold mode helps the IRIS+
//! to hover when the stick position is between +/- 10 % from the trim"; ArduCopter's
//! `THR_DZ` of 100 µs); the other sticks within ±2 % are released.

use nalgebra::Vector3;
use rotorlab_control::{Reference, Setpoint, VerticalSetpoint};

use super::autopilot::{Autopilot, PositionTarget, Sticks, VehicleView};
use super::mission::MissionItem;
use super::modes::FlightMode;

/// Throttle band about centre that commands no climb.
const THROTTLE_DEADBAND: f64 = 0.1;
/// Stick band about centre that is released.
const STICK_DEADBAND: f64 = 0.02;
/// Vertical distance at which a take-off or a return climb is complete \[m\].
const ALT_REACHED_M: f64 = 0.2;
/// Gain of the heading loop for an offboard yaw with a velocity setpoint [1/s].
const YAW_P: f64 = 2.0;

/// The reference of the autopilot's mode now (the autopilot is armed).
pub fn reference(ap: &mut Autopilot, now: &VehicleView) -> Reference {
    let dt = ap.last_t.map_or(0.0, |t| (now.t_s - t).max(0.0));
    ap.last_t = Some(now.t_s);
    match ap.mode {
        FlightMode::Stabilized | FlightMode::Altitude => attitude_modes(ap, now, dt),
        FlightMode::Position => position_mode(ap, now, dt),
        FlightMode::Takeoff => {
            let (p, yaw) = ap.anchor.unwrap_or((now.p_ned, now.yaw_rad));
            if (now.p_ned.z - p.z).abs() < ALT_REACHED_M {
                ap.say("takeoff complete", false);
                ap.mode = FlightMode::Hold;
                ap.say("mode HOLD", false);
            }
            Reference::Position(Setpoint::hold(p, yaw))
        }
        FlightMode::Hold => ap.hold_reference(now),
        FlightMode::Land => {
            let (p, yaw) = ap.anchor.unwrap_or((now.p_ned, now.yaw_rad));
            ap.land_reference(p.x, p.y, yaw)
        }
        FlightMode::ReturnToLaunch => return_to_launch(ap, now),
        FlightMode::Offboard => match ap.target {
            Some((t, _)) => offboard(&t, now, ap.anchor.map_or(now.yaw_rad, |a| a.1)),
            None => ap.hold_reference(now),
        },
        FlightMode::Mission => mission(ap, now),
    }
}

fn sticks(ap: &Autopilot) -> Sticks {
    ap.sticks.map_or(Sticks::CENTRED, |(s, _)| s)
}

/// Climb rate of the throttle [m/s], up positive.
fn climb_rate(ap: &Autopilot, throttle: f64) -> f64 {
    let d = throttle.clamp(0.0, 1.0) - 0.5;
    if d.abs() <= THROTTLE_DEADBAND {
        0.0
    } else if d > 0.0 {
        (d - THROTTLE_DEADBAND) / (0.5 - THROTTLE_DEADBAND) * ap.params.climb_rate_max_m_s
    } else {
        (d + THROTTLE_DEADBAND) / (0.5 - THROTTLE_DEADBAND) * ap.params.descent_rate_max_m_s
    }
}

fn attitude_modes(ap: &mut Autopilot, now: &VehicleView, dt: f64) -> Reference {
    let s = sticks(ap);
    let tilt = ap.params.manual_tilt_max_deg.to_radians();
    let (p, mut yaw) = ap.anchor.unwrap_or((now.p_ned, now.yaw_rad));
    yaw = wrap_pi(
        yaw + s.yaw.clamp(-1.0, 1.0) * ap.params.manual_yaw_rate_max_deg_s.to_radians() * dt,
    );
    ap.anchor = Some((p, yaw));
    let roll = s.roll.clamp(-1.0, 1.0) * tilt;
    // Stick forward is nose down: a negative pitch angle in FRD.
    let pitch = -s.pitch.clamp(-1.0, 1.0) * tilt;
    let vertical = if ap.mode == FlightMode::Altitude {
        let z = ap.alt_hold_z.unwrap_or(now.p_ned.z) - climb_rate(ap, s.throttle) * dt;
        ap.alt_hold_z = Some(z);
        VerticalSetpoint::Altitude { z_ned: z }
    } else {
        VerticalSetpoint::Thrust {
            thrust_n: ap.throttle_thrust_n(s.throttle),
        }
    };
    Autopilot::attitude_reference(roll, pitch, yaw, vertical)
}

fn position_mode(ap: &mut Autopilot, now: &VehicleView, _dt: f64) -> Reference {
    let s = sticks(ap);
    let released = s.pitch.abs() < STICK_DEADBAND
        && s.roll.abs() < STICK_DEADBAND
        && s.yaw.abs() < STICK_DEADBAND
        && (s.throttle - 0.5).abs() <= THROTTLE_DEADBAND;
    if released {
        if ap.sticks_moving {
            ap.sticks_moving = false;
            ap.anchor = Some((now.p_ned, now.yaw_rad));
        }
        return ap.hold_reference(now);
    }
    ap.sticks_moving = true;
    let vmax = ap.params.manual_speed_m_s;
    let (u, v) = (
        s.pitch.clamp(-1.0, 1.0) * vmax,
        s.roll.clamp(-1.0, 1.0) * vmax,
    );
    let (sn, cs) = now.yaw_rad.sin_cos();
    let v_ned = Vector3::new(
        cs * u - sn * v,
        sn * u + cs * v,
        -climb_rate(ap, s.throttle),
    );
    let yaw_rate = s.yaw.clamp(-1.0, 1.0) * ap.params.manual_yaw_rate_max_deg_s.to_radians();
    Autopilot::velocity_reference(v_ned, yaw_rate)
}

/// The reference of an offboard setpoint: a position (with velocity and acceleration
/// feed-forward) when it has one, else a velocity; a heading without a position is
/// flown as a yaw rate `YAW_P · (ψ_sp − ψ)`.
#[must_use]
pub fn offboard(t: &PositionTarget, now: &VehicleView, yaw_hold: f64) -> Reference {
    let yaw = t.yaw_rad.unwrap_or(yaw_hold);
    if let Some(p) = t.p_ned {
        return Reference::Position(Setpoint {
            p_ned: p,
            yaw,
            v_ff_ned: t.v_ned.unwrap_or_else(Vector3::zeros),
            a_ff_ned: t.a_ned.unwrap_or_else(Vector3::zeros),
        });
    }
    let yaw_rate = match (t.yaw_rate_rad_s, t.yaw_rad) {
        (Some(r), _) => r,
        (None, Some(y)) => YAW_P * wrap_pi(y - now.yaw_rad),
        (None, None) => 0.0,
    };
    Autopilot::velocity_reference(t.v_ned.unwrap_or_else(Vector3::zeros), yaw_rate)
}

fn return_to_launch(ap: &mut Autopilot, now: &VehicleView) -> Reference {
    let (p, yaw) = ap.anchor.unwrap_or((now.p_ned, now.yaw_rad));
    let home_xy = now.p_ned.xy().norm();
    if ap.rtl_landing {
        return ap.land_reference(0.0, 0.0, yaw);
    }
    if !ap.returning {
        if (now.p_ned.z - p.z).abs() < ALT_REACHED_M || now.p_ned.z < p.z {
            ap.returning = true;
            ap.say("RTL: return altitude reached, flying home", false);
        }
        return Reference::Position(Setpoint::hold(p, yaw));
    }
    if home_xy < ap.params.acceptance_radius_m && now.v_ned.xy().norm() < 0.5 {
        ap.rtl_landing = true;
        ap.say("RTL: above home, landing", false);
        return ap.land_reference(0.0, 0.0, yaw);
    }
    Reference::Position(Setpoint::hold(Vector3::new(0.0, 0.0, p.z), yaw))
}

fn mission(ap: &mut Autopilot, now: &VehicleView) -> Reference {
    let (a, yaw) = ap.anchor.unwrap_or((now.p_ned, now.yaw_rad));
    let seq = ap.mission.current();
    let Some(item) = ap.mission.current_item() else {
        return ap.hold_reference(now);
    };
    let r = ap.params.acceptance_radius_m;
    let next = |ap: &mut Autopilot, p: Vector3<f64>, yaw: f64| {
        ap.reached(seq as u16);
        ap.mission.advance();
        ap.anchor = Some((p, yaw));
        if ap.mission.current_item().is_none() {
            ap.say("mission finished: holding", false);
        }
    };
    match item {
        MissionItem::Takeoff { alt_m } => {
            let p = Vector3::new(a.x, a.y, -alt_m);
            if (now.p_ned.z - p.z).abs() < ALT_REACHED_M {
                next(ap, p, yaw);
            }
            Reference::Position(Setpoint::hold(p, yaw))
        }
        MissionItem::Waypoint { p_ned, yaw_rad } => {
            let yaw_sp = yaw_rad.unwrap_or(yaw);
            if (now.p_ned - p_ned).norm() < r {
                next(ap, p_ned, yaw_sp);
            }
            Reference::Position(Setpoint::hold(p_ned, yaw_sp))
        }
        MissionItem::Land { ne_m } => {
            let [n, e] = ne_m.unwrap_or([a.x, a.y]);
            let far = (now.p_ned.xy() - nalgebra::Vector2::new(n, e)).norm() >= r;
            if far && !ap.mission.landing() {
                return Reference::Position(Setpoint::hold(Vector3::new(n, e, a.z), yaw));
            }
            if !ap.mission.landing() {
                ap.mission.start_landing();
                ap.reached(seq as u16);
            }
            ap.land_reference(n, e, yaw)
        }
        MissionItem::ReturnToLaunch => {
            ap.reached(seq as u16);
            ap.mission.advance();
            ap.enter(FlightMode::ReturnToLaunch, now);
            return_to_launch(ap, now)
        }
    }
}

/// `a` wrapped to (−π, π].
#[must_use]
pub fn wrap_pi(a: f64) -> f64 {
    let w = (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    if w <= -std::f64::consts::PI {
        w + std::f64::consts::TAU
    } else {
        w
    }
}
