//! The MAVLink messages of the PX4 simulator API, built from SI values, and the
//! actuator message decoded. Field units follow MAVLink's `common.xml`.
//!
//! `HIL_SENSOR.fields_updated` (`HIL_SENSOR_UPDATED_FLAGS`, common.xml): bit 0..2
//! `XACC, YACC, ZACC` (0x7), 3..5 `XGYRO, YGYRO, ZGYRO` (0x38), 6..8 `XMAG, YMAG,
//! ZMAG` (0x1C0), 9 `ABS_PRESSURE` (0x200), 10 `DIFF_PRESSURE` (0x400), 11
//! `PRESSURE_ALT` (0x800), 12 `TEMPERATURE` (0x1000), 31 `RESET`. PX4's
//! `simulator_mavlink` takes a sensor only when all of its bits are set (accel 0x7,
//! gyro 0x38, mag 0x1C0, baro 0x1A00 = abs pressure + pressure altitude +
//! temperature); the link sends all four groups every frame, and no differential
//! pressure (a multirotor has no airspeed sensor).
//!
//! `HIL_ACTUATOR_CONTROLS.mode` is a `MAV_MODE_FLAG` bitmask (`SAFETY_ARMED` = 128 when
//! armed; PX4 also sets `CUSTOM_MODE_ENABLED` = 1); `flags` bit 0
//! (`HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP` = 1) when PX4 runs in lockstep.

use mavlink::dialects::common::{
    HIL_GPS_DATA, HIL_SENSOR_DATA, HIL_STATE_QUATERNION_DATA, HilActuatorControlsFlags,
    HilSensorUpdatedFlags, MavMessage, MavModeFlag,
};
use mavlink::{MavHeader, MavlinkVersion};

use super::sensors::{BaroReading, GpsFix};
use crate::LinkError;
use crate::frames::{HilSensor, HilStateQuaternion};

/// `fields_updated` of the accelerometer (XACC | YACC | ZACC).
pub const UPDATED_ACCEL: u32 = 0x7;
/// `fields_updated` of the gyro (XGYRO | YGYRO | ZGYRO).
pub const UPDATED_GYRO: u32 = 0x38;
/// `fields_updated` of the magnetometer (XMAG | YMAG | ZMAG).
pub const UPDATED_MAG: u32 = 0x1C0;
/// `fields_updated` of the barometer (ABS_PRESSURE | PRESSURE_ALT | TEMPERATURE).
pub const UPDATED_BARO: u32 = 0x1A00;

/// Standard gravity for the `HIL_STATE_QUATERNION` accelerations in mG \[m/s²\].
const G0: f64 = 9.806_65;

/// The system and component id the link sends with (PX4's `simulator_mavlink` does
/// not check them).
pub const HEADER: MavHeader = MavHeader {
    system_id: 1,
    component_id: 51,
    sequence: 0,
};

/// A `HIL_SENSOR` (id 107) at `time_us` \[µs\] with the inertial and magnetic reading
/// `s` and the barometer `baro`; all sensor groups updated, sensor `id` 0.
#[must_use]
pub fn hil_sensor_message(time_us: u64, s: &HilSensor, baro: &BaroReading) -> MavMessage {
    let [xacc, yacc, zacc] = s.acc_frd_m_s2.map(|v| v as f32);
    let [xgyro, ygyro, zgyro] = s.gyro_frd_rad_s.map(|v| v as f32);
    let [xmag, ymag, zmag] = s.mag_frd_gauss.map(|v| v as f32);
    MavMessage::HIL_SENSOR(HIL_SENSOR_DATA {
        time_usec: time_us,
        xacc,
        yacc,
        zacc,
        xgyro,
        ygyro,
        zgyro,
        xmag,
        ymag,
        zmag,
        abs_pressure: baro.abs_pressure_hpa as f32,
        diff_pressure: 0.0,
        pressure_alt: baro.pressure_alt_m as f32,
        temperature: baro.temperature_c as f32,
        fields_updated: HilSensorUpdatedFlags::from_bits_truncate(
            UPDATED_ACCEL | UPDATED_GYRO | UPDATED_MAG | UPDATED_BARO,
        ),
        id: 0,
    })
}

/// A value rounded into `i16` (saturating).
fn i16_sat(v: f64) -> i16 {
    v.round().clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16
}

/// A value rounded into `u16` below `u16::MAX` (saturating; `u16::MAX` means unknown).
fn u16_sat(v: f64) -> u16 {
    v.round().clamp(0.0, f64::from(u16::MAX - 1)) as u16
}

/// A value rounded into `i32` (saturating).
fn i32_sat(v: f64) -> i32 {
    v.round().clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32
}

/// A `HIL_GPS` (id 113) at `time_us` \[µs\] of `fix`: 3D fix, lat/lon in 1e-7 deg,
/// alt in mm, eph/epv in cm, velocities in cm/s, course in cdeg, `yaw` 0 (none).
#[must_use]
pub fn hil_gps_message(
    time_us: u64,
    fix: &GpsFix,
    eph_m: f64,
    epv_m: f64,
    satellites: u8,
) -> MavMessage {
    let v = &fix.velocity;
    MavMessage::HIL_GPS(HIL_GPS_DATA {
        time_usec: time_us,
        lat: i32_sat(fix.position.lat_deg * 1e7),
        lon: i32_sat(fix.position.lon_deg * 1e7),
        alt: i32_sat(fix.position.alt_m * 1e3),
        eph: u16_sat(eph_m * 100.0),
        epv: u16_sat(epv_m * 100.0),
        vel: u16_sat(v.ground_speed_m_s * 100.0),
        vn: i16_sat(v.v_ned_m_s[0] * 100.0),
        ve: i16_sat(v.v_ned_m_s[1] * 100.0),
        vd: i16_sat(v.v_ned_m_s[2] * 100.0),
        cog: u16_sat(v.course_deg * 100.0).min(35_999),
        fix_type: 3,
        satellites_visible: satellites,
        id: 0,
        yaw: 0,
    })
}

/// A `HIL_STATE_QUATERNION` (id 115) at `time_us` \[µs\] of `h` (ground truth):
/// lat/lon 1e-7 deg, alt mm, velocity cm/s, specific force in mG, airspeeds
/// `airspeed_m_s` in cm/s.
#[must_use]
pub fn hil_state_quaternion_message(
    time_us: u64,
    h: &HilStateQuaternion,
    airspeed_m_s: f64,
) -> MavMessage {
    let [rollspeed, pitchspeed, yawspeed] = h.w_frd_rad_s.map(|v| v as f32);
    let a = h.acc_frd_m_s2.map(|v| i16_sat(v / G0 * 1000.0));
    let v = h.v_ned_m_s.map(|v| i16_sat(v * 100.0));
    MavMessage::HIL_STATE_QUATERNION(HIL_STATE_QUATERNION_DATA {
        time_usec: time_us,
        attitude_quaternion: h.q_wxyz.map(|v| v as f32),
        rollspeed,
        pitchspeed,
        yawspeed,
        lat: i32_sat(h.position.lat_deg * 1e7),
        lon: i32_sat(h.position.lon_deg * 1e7),
        alt: i32_sat(h.position.alt_m * 1e3),
        vx: v[0],
        vy: v[1],
        vz: v[2],
        ind_airspeed: u16_sat(airspeed_m_s * 100.0),
        true_airspeed: u16_sat(airspeed_m_s * 100.0),
        xacc: a[0],
        yacc: a[1],
        zacc: a[2],
    })
}

/// Append `msg` as one MAVLink 2 frame with sequence number `seq` to `out`.
///
/// # Errors
/// [`LinkError::Io`] if the encoder fails (it writes into memory, so only on a
/// malformed message).
pub fn encode(msg: &MavMessage, seq: u8, out: &mut Vec<u8>) -> Result<(), LinkError> {
    let header = MavHeader {
        sequence: seq,
        ..HEADER
    };
    mavlink::write_versioned_msg(out, MavlinkVersion::V2, header, msg)
        .map(|_| ())
        .map_err(|e| LinkError::Io {
            what: "MAVLink encoding".into(),
            message: e.to_string(),
        })
}

/// A decoded `HIL_ACTUATOR_CONTROLS` (id 93).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorControls {
    /// PX4's time of the outputs \[µs\].
    pub time_us: u64,
    /// `controls[0..16]` (motors 0..1).
    pub controls: [f32; 16],
    /// `mode` has `MAV_MODE_FLAG_SAFETY_ARMED`.
    pub armed: bool,
    /// `flags` has `HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP`.
    pub lockstep: bool,
}

/// The actuator controls of `msg`, if it is a `HIL_ACTUATOR_CONTROLS`.
#[must_use]
pub fn decode_actuator_controls(msg: &MavMessage) -> Option<ActuatorControls> {
    match msg {
        MavMessage::HIL_ACTUATOR_CONTROLS(d) => Some(ActuatorControls {
            time_us: d.time_usec,
            controls: d.controls,
            armed: d.mode.contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED),
            lockstep: d
                .flags
                .contains(HilActuatorControlsFlags::HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP),
        }),
        _ => None,
    }
}

/// A `HIL_ACTUATOR_CONTROLS` as PX4 sends it (for peers and tests): `controls`,
/// armed or not, lockstep flag set.
#[must_use]
pub fn actuator_controls_message(time_us: u64, controls: [f32; 16], armed: bool) -> MavMessage {
    let mut mode = MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED;
    if armed {
        mode |= MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED;
    }
    MavMessage::HIL_ACTUATOR_CONTROLS(mavlink::dialects::common::HIL_ACTUATOR_CONTROLS_DATA {
        time_usec: time_us,
        flags: HilActuatorControlsFlags::HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP,
        controls,
        mode,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::panic)]
    use super::*;

    /// The flag groups are the common.xml bits: accel 1|2|4, gyro 8|16|32, mag
    /// 64|128|256, baro 512|2048|4096.
    #[test]
    fn updated_flags_are_the_common_xml_bits() {
        let f = |x: HilSensorUpdatedFlags| x.bits();
        assert_eq!(
            f(HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_XACC
                | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_YACC
                | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_ZACC),
            UPDATED_ACCEL
        );
        assert_eq!(
            f(HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_XGYRO
                | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_YGYRO
                | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_ZGYRO),
            UPDATED_GYRO
        );
        assert_eq!(
            f(HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_XMAG
                | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_YMAG
                | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_ZMAG),
            UPDATED_MAG
        );
        assert_eq!(
            f(HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_ABS_PRESSURE
                | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_PRESSURE_ALT
                | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_TEMPERATURE),
            UPDATED_BARO
        );
    }

    /// An actuator message survives encoding and decoding: controls bit-exact, the
    /// armed and lockstep flags read back.
    #[test]
    fn actuator_controls_round_trip() {
        let mut u = [0.0_f32; 16];
        u[0] = 0.25;
        u[3] = 0.75;
        let mut bytes = Vec::new();
        encode(&actuator_controls_message(1234, u, true), 7, &mut bytes).unwrap();
        let mut r = mavlink::MavlinkReader::new(bytes.as_slice());
        let (h, m) = r.read_any_message::<MavMessage>().unwrap();
        assert_eq!(h.sequence, 7);
        let a = decode_actuator_controls(&m).unwrap();
        assert_eq!(
            (a.time_us, a.controls, a.armed, a.lockstep),
            (1234, u, true, true)
        );
    }
}
