//! The telemetry the endpoint streams, its rates, and how each message is built
//! from the vehicle's state.
//!
//! Rates are in simulation time (so a log and its telemetry agree at any
//! `--speed`); SET_MESSAGE_INTERVAL changes them. Values are the vehicle's sensor
//! stage (the truth with a perfect sensor), in MAVLink's units: ATTITUDE in rad
//! (ZYX Euler), LOCAL_POSITION_NED in m and m/s about home, GLOBAL_POSITION_INT in
//! degE7, mm (AMSL and above home) and cm/s, HIGHRES_IMU in FRD with gravity
//! included in the accelerometer and the field of [`MAG_NED_GAUSS`] in gauss.

use mavlink::dialects::common::{
    ATTITUDE_DATA, ATTITUDE_QUATERNION_DATA, AUTOPILOT_VERSION_DATA, EXTENDED_SYS_STATE_DATA,
    GLOBAL_POSITION_INT_DATA, HEARTBEAT_DATA, HIGHRES_IMU_DATA, HOME_POSITION_DATA,
    HighresImuUpdatedFlags, LOCAL_POSITION_NED_DATA, MISSION_CURRENT_DATA, MavAutopilot,
    MavLandedState, MavMessage, MavModeFlag, MavProtocolCapability, MavState, MavSysStatusSensor,
    MavType, SYS_STATUS_DATA,
};
use nalgebra::{UnitQuaternion, Vector3};

use super::autopilot::LandedState;
use super::protocol::Endpoint;
use crate::frames::{ardupilot_quaternion, hil_sensor};

/// The earth's magnetic field NED \[gauss\] reported by HIGHRES_IMU: about the
/// WMM-2020 value at 47.4° N, 8.5° E (north 21.5 µT, east 1.3 µT, down 42.8 µT).
pub const MAG_NED_GAUSS: [f64; 3] = [0.215, 0.013, 0.428];

/// Message ids streamed by default with their rates \[Hz\].
pub const DEFAULT_RATES_HZ: [(u32, f64); 10] = [
    (0, 1.0),    // HEARTBEAT
    (1, 1.0),    // SYS_STATUS
    (30, 20.0),  // ATTITUDE
    (31, 20.0),  // ATTITUDE_QUATERNION
    (32, 20.0),  // LOCAL_POSITION_NED
    (33, 10.0),  // GLOBAL_POSITION_INT
    (42, 1.0),   // MISSION_CURRENT
    (105, 20.0), // HIGHRES_IMU
    (242, 0.5),  // HOME_POSITION
    (245, 5.0),  // EXTENDED_SYS_STATE
];

/// Message ids the endpoint can build (the streamed ones and AUTOPILOT_VERSION).
const BUILDABLE: [u32; 11] = [0, 1, 30, 31, 32, 33, 42, 105, 148, 242, 245];

/// Per-message periods and when each was last sent (simulation time).
#[derive(Debug, Clone)]
pub struct Intervals {
    /// `(id, period s (≤ 0: off), next due time s)`.
    slots: Vec<(u32, f64, f64)>,
}

impl Default for Intervals {
    fn default() -> Self {
        Self {
            slots: DEFAULT_RATES_HZ
                .iter()
                .map(|(id, hz)| (*id, 1.0 / hz, 0.0))
                .collect(),
        }
    }
}

impl Intervals {
    /// Whether message `id` can be built (REQUEST_MESSAGE).
    #[must_use]
    pub fn can_send(id: u32) -> bool {
        BUILDABLE.contains(&id)
    }

    /// SET_MESSAGE_INTERVAL: `interval_us` > 0 the period, −1 off, 0 the default.
    /// `false` for a message the endpoint cannot build or a bad interval.
    pub fn set(&mut self, id: f32, interval_us: f32) -> bool {
        if !(id.is_finite() && id >= 0.0 && id.fract() == 0.0 && interval_us.is_finite()) {
            return false;
        }
        let id = id as u32;
        if !Self::can_send(id) || id == 148 {
            return false;
        }
        let period = if interval_us == -1.0 {
            0.0
        } else if interval_us == 0.0 {
            DEFAULT_RATES_HZ
                .iter()
                .find(|(i, _)| *i == id)
                .map_or(0.0, |(_, hz)| 1.0 / hz)
        } else if interval_us > 0.0 {
            f64::from(interval_us) * 1e-6
        } else {
            return false;
        };
        match self.slots.iter_mut().find(|s| s.0 == id) {
            Some(s) => s.1 = period,
            None => self.slots.push((id, period, 0.0)),
        }
        true
    }

    /// The messages due at `t_s`, each then scheduled one period on.
    pub fn due(&mut self, t_s: f64) -> Vec<u32> {
        let mut out = Vec::new();
        for (id, period, next) in &mut self.slots {
            if *period > 0.0 && t_s + 1e-9 >= *next {
                out.push(*id);
                *next = if t_s - *next > *period {
                    t_s + *period
                } else {
                    *next + *period
                };
            }
        }
        out
    }
}

/// What the telemetry is built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// Simulation time \[s\].
    pub t_s: f64,
    /// Position NED about home \[m\].
    pub p_ned: Vector3<f64>,
    /// Velocity NED [m/s].
    pub v_ned: Vector3<f64>,
    /// Attitude.
    pub q_ned_from_frd: UnitQuaternion<f64>,
    /// Body rates FRD [rad/s].
    pub w_frd: Vector3<f64>,
    /// Specific force FRD, gravity included [m/s²].
    pub f_frd: Vector3<f64>,
    /// Rotors of the vehicle (for the HEARTBEAT's vehicle type).
    pub n_rotors: usize,
}

fn ms(t: f64) -> u32 {
    (t * 1e3).round().clamp(0.0, f64::from(u32::MAX)) as u32
}

impl Endpoint {
    /// Build message `id` for the vehicle state `s`; `None` for an id it cannot build.
    #[must_use]
    pub fn telemetry(&self, id: u32, s: &VehicleState) -> Option<MavMessage> {
        let ap = &self.autopilot;
        let (roll, pitch, yaw) = s.q_ned_from_frd.euler_angles();
        let g = self.home.geodetic_from_ned(&s.p_ned);
        Some(match id {
            0 => {
                let mut base = MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
                    | MavModeFlag::MAV_MODE_FLAG_STABILIZE_ENABLED;
                if !ap.mode().is_manual() {
                    base |= MavModeFlag::MAV_MODE_FLAG_GUIDED_ENABLED
                        | MavModeFlag::MAV_MODE_FLAG_AUTO_ENABLED;
                } else {
                    base |= MavModeFlag::MAV_MODE_FLAG_MANUAL_INPUT_ENABLED;
                }
                if ap.armed() {
                    base |= MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED;
                }
                MavMessage::HEARTBEAT(HEARTBEAT_DATA {
                    custom_mode: ap.mode().custom_mode(),
                    mavtype: match s.n_rotors {
                        6 => MavType::MAV_TYPE_HEXAROTOR,
                        8 => MavType::MAV_TYPE_OCTOROTOR,
                        3 => MavType::MAV_TYPE_TRICOPTER,
                        _ => MavType::MAV_TYPE_QUADROTOR,
                    },
                    autopilot: MavAutopilot::MAV_AUTOPILOT_PX4,
                    base_mode: base,
                    system_status: if ap.armed() {
                        MavState::MAV_STATE_ACTIVE
                    } else {
                        MavState::MAV_STATE_STANDBY
                    },
                    mavlink_version: 3,
                })
            }
            1 => {
                type S = MavSysStatusSensor;
                let sensors = S::MAV_SYS_STATUS_SENSOR_3D_GYRO
                    | S::MAV_SYS_STATUS_SENSOR_3D_ACCEL
                    | S::MAV_SYS_STATUS_SENSOR_3D_MAG
                    | S::MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
                    | S::MAV_SYS_STATUS_SENSOR_GPS
                    | S::MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL
                    | S::MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION
                    | S::MAV_SYS_STATUS_SENSOR_Z_ALTITUDE_CONTROL
                    | S::MAV_SYS_STATUS_SENSOR_XY_POSITION_CONTROL
                    | S::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
                    | S::MAV_SYS_STATUS_AHRS
                    | S::MAV_SYS_STATUS_PREARM_CHECK;
                MavMessage::SYS_STATUS(SYS_STATUS_DATA {
                    onboard_control_sensors_present: sensors,
                    onboard_control_sensors_enabled: sensors,
                    onboard_control_sensors_health: sensors,
                    voltage_battery: u16::MAX,
                    current_battery: -1,
                    battery_remaining: -1,
                    ..Default::default()
                })
            }
            30 => MavMessage::ATTITUDE(ATTITUDE_DATA {
                time_boot_ms: ms(s.t_s),
                roll: roll as f32,
                pitch: pitch as f32,
                yaw: yaw as f32,
                rollspeed: s.w_frd.x as f32,
                pitchspeed: s.w_frd.y as f32,
                yawspeed: s.w_frd.z as f32,
            }),
            31 => {
                let q = ardupilot_quaternion(&s.q_ned_from_frd);
                MavMessage::ATTITUDE_QUATERNION(ATTITUDE_QUATERNION_DATA {
                    time_boot_ms: ms(s.t_s),
                    q1: q[0] as f32,
                    q2: q[1] as f32,
                    q3: q[2] as f32,
                    q4: q[3] as f32,
                    rollspeed: s.w_frd.x as f32,
                    pitchspeed: s.w_frd.y as f32,
                    yawspeed: s.w_frd.z as f32,
                    repr_offset_q: [0.0; 4],
                })
            }
            32 => MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA {
                time_boot_ms: ms(s.t_s),
                x: s.p_ned.x as f32,
                y: s.p_ned.y as f32,
                z: s.p_ned.z as f32,
                vx: s.v_ned.x as f32,
                vy: s.v_ned.y as f32,
                vz: s.v_ned.z as f32,
            }),
            33 => {
                let cm = |v: f64| (v * 100.0).round().clamp(-32767.0, 32767.0) as i16;
                let hdg = yaw.to_degrees().rem_euclid(360.0);
                MavMessage::GLOBAL_POSITION_INT(GLOBAL_POSITION_INT_DATA {
                    time_boot_ms: ms(s.t_s),
                    lat: (g.lat_deg * 1e7).round() as i32,
                    lon: (g.lon_deg * 1e7).round() as i32,
                    alt: (g.alt_m * 1e3).round() as i32,
                    relative_alt: (-s.p_ned.z * 1e3).round() as i32,
                    vx: cm(s.v_ned.x),
                    vy: cm(s.v_ned.y),
                    vz: cm(s.v_ned.z),
                    hdg: ((hdg * 100.0).round() as u16) % 36000,
                })
            }
            42 => {
                let m = ap.mission();
                MavMessage::MISSION_CURRENT(MISSION_CURRENT_DATA {
                    seq: u16::try_from(m.current()).unwrap_or(u16::MAX),
                    total: u16::try_from(m.items().len()).unwrap_or(u16::MAX),
                    ..Default::default()
                })
            }
            105 => {
                let mag = Vector3::from(MAG_NED_GAUSS);
                let h = hil_sensor(&s.f_frd, &s.w_frd, &s.q_ned_from_frd, &mag);
                // ISA pressure at the altitude AMSL (hPa).
                let p_hpa = 1013.25 * (1.0 - 2.25577e-5 * g.alt_m).powf(5.25588);
                MavMessage::HIGHRES_IMU(HIGHRES_IMU_DATA {
                    time_usec: (s.t_s * 1e6).round().max(0.0) as u64,
                    xacc: h.acc_frd_m_s2[0] as f32,
                    yacc: h.acc_frd_m_s2[1] as f32,
                    zacc: h.acc_frd_m_s2[2] as f32,
                    xgyro: h.gyro_frd_rad_s[0] as f32,
                    ygyro: h.gyro_frd_rad_s[1] as f32,
                    zgyro: h.gyro_frd_rad_s[2] as f32,
                    xmag: h.mag_frd_gauss[0] as f32,
                    ymag: h.mag_frd_gauss[1] as f32,
                    zmag: h.mag_frd_gauss[2] as f32,
                    abs_pressure: p_hpa as f32,
                    diff_pressure: 0.0,
                    pressure_alt: g.alt_m as f32,
                    temperature: (15.0 - 0.0065 * g.alt_m) as f32,
                    fields_updated: HighresImuUpdatedFlags::all(),
                    id: 0,
                })
            }
            148 => MavMessage::AUTOPILOT_VERSION(AUTOPILOT_VERSION_DATA {
                capabilities: MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MISSION_INT
                    | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                    | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED
                    | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MAVLINK2,
                // PX4-style version word: 1.14.0, release (0xFF).
                flight_sw_version: (1 << 24) | (14 << 16) | 0xFF,
                ..Default::default()
            }),
            242 => {
                let o = self.home.origin();
                MavMessage::HOME_POSITION(HOME_POSITION_DATA {
                    latitude: (o.lat_deg * 1e7).round() as i32,
                    longitude: (o.lon_deg * 1e7).round() as i32,
                    altitude: (o.alt_m * 1e3).round() as i32,
                    q: [1.0, 0.0, 0.0, 0.0],
                    time_usec: (s.t_s * 1e6).round().max(0.0) as u64,
                    ..Default::default()
                })
            }
            245 => MavMessage::EXTENDED_SYS_STATE(EXTENDED_SYS_STATE_DATA {
                landed_state: match ap.landed_state() {
                    LandedState::OnGround => MavLandedState::MAV_LANDED_STATE_ON_GROUND,
                    LandedState::InAir => MavLandedState::MAV_LANDED_STATE_IN_AIR,
                    LandedState::Takeoff => MavLandedState::MAV_LANDED_STATE_TAKEOFF,
                    LandedState::Landing => MavLandedState::MAV_LANDED_STATE_LANDING,
                },
                ..Default::default()
            }),
            _ => return None,
        })
    }
}
