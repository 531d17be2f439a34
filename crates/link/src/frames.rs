//! Frame conversions between rotorlab's state and the conventions of its peers.
//!
//! Inside rotorlab (`../shared/DESIGN.md`): world NED, body FRD, `q_ned_from_frd`
//! (Hamilton, scalar first, `v_ned = q * v_frd`), SI units. Every protocol converts
//! through this module and nowhere else:
//!
//! - **ArduPilot SITL JSON** (`libraries/SITL/examples/JSON/readme.md`,
//!   `libraries/SITL/SIM_JSON.cpp`): position and velocity NED from the home, gyro and
//!   `accel_body` in the body frame FRD, `quaternion` as `[q1, q2, q3, q4]` =
//!   `[w, x, y, z]` of the body-to-earth rotation (ArduPilot's `Quaternion::rotation_matrix`
//!   gives the body-to-NED matrix), or `attitude` as ZYX `[roll, pitch, yaw]`. The
//!   accelerometer reads the specific force including gravity (at rest, level:
//!   `[0, 0, −g]`), as the backend's examples compute it
//!   (`libraries/SITL/examples/JSON/pybullet/robot.py`: velocity difference minus gravity,
//!   rotated into the body). rotorlab's frames are ArduPilot's, so the vectors pass
//!   unchanged and only the quaternion is laid out.
//! - **PX4 HIL** (MAVLink common messages `HIL_SENSOR`, `HIL_STATE_QUATERNION`, as
//!   PX4's `simulator_mavlink` reads them): `xacc..zacc` the body specific force FRD
//!   \[m/s²\] (gravity included), `xgyro..zgyro` body rates FRD \[rad/s\], `xmag..zmag`
//!   the magnetic field in the body frame FRD \[gauss\]; `HIL_STATE_QUATERNION` has the
//!   attitude `[w, x, y, z]` (body to NED), body rates `rollspeed..yawspeed` FRD, velocity
//!   NED and the geodetic position. The geodetic position comes from a [`Home`] by a
//!   **local tangent plane on the WGS-84 ellipsoid** (flat earth with the meridian and
//!   prime-vertical radii of curvature at the home latitude): exact in its inverse;
//!   against the ellipsoid its east error is about `north · east · tan φ / R` (0.16 m
//!   at 1 km north and 1 km east of a home at 45°), its north error smaller, so it
//!   suits flights within a few kilometres of home.
//! - **ENU/FLU** (ROS REP 103, Gazebo): world x east, y north, z up; body x forward,
//!   y left, z up; [`EnuFluState`].
//!
//! Body rates are a body-frame vector in every convention: they are re-expressed
//! between FRD and FLU (a fixed axis flip) and never rotated into the world frame.
//! (Sending the world-frame angular velocity where a body rate is expected is a known
//! bridge mistake; [`tests::body_rates_stay_in_the_body_frame`] guards against it.)

use nalgebra::{UnitQuaternion, Vector3};
use rotorlab_vehicle::frames::{
    enu_from_ned, euler_zyx_from_quat, flu_from_frd, ned_from_enu, q_enu_from_flu_from_ned_frd,
    q_ned_from_frd_from_enu_flu, quat_from_euler_zyx, quat_from_wxyz, wxyz,
};

use crate::LinkError;

/// WGS-84 semi-major axis \[m\] (NIMA TR8350.2).
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS-84 flattening (NIMA TR8350.2).
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

// ---------------------------------------------------------------- ArduPilot JSON

/// ArduPilot JSON `quaternion` `[w, x, y, z]` of `q_ned_from_frd`
/// (`libraries/SITL/SIM_JSON.cpp` reads it into `q1..q4`, scalar first, body to earth).
#[must_use]
pub fn ardupilot_quaternion(q_ned_from_frd: &UnitQuaternion<f64>) -> [f64; 4] {
    wxyz(q_ned_from_frd)
}

/// `q_ned_from_frd` from an ArduPilot JSON `quaternion` `[w, x, y, z]` (normalised).
#[must_use]
pub fn q_ned_from_frd_from_ardupilot(q_wxyz: [f64; 4]) -> UnitQuaternion<f64> {
    quat_from_wxyz(q_wxyz)
}

/// ArduPilot JSON `attitude` `[roll, pitch, yaw]` \[rad\], ZYX Euler angles of
/// `q_ned_from_frd` (`libraries/SITL/SIM_JSON.cpp`: `dcm.from_euler(roll, pitch, yaw)`).
#[must_use]
pub fn ardupilot_attitude(q_ned_from_frd: &UnitQuaternion<f64>) -> [f64; 3] {
    let (r, p, y) = euler_zyx_from_quat(q_ned_from_frd);
    [r, p, y]
}

/// `q_ned_from_frd` from an ArduPilot JSON `attitude` `[roll, pitch, yaw]` \[rad\].
#[must_use]
pub fn q_ned_from_frd_from_ardupilot_attitude(rpy: [f64; 3]) -> UnitQuaternion<f64> {
    quat_from_euler_zyx(rpy[0], rpy[1], rpy[2])
}

/// ArduPilot JSON `imu`: `(gyro, accel_body)` from the body rate `w_frd` \[rad/s\] and
/// the specific force `f_frd` \[m/s²\], both FRD (ArduPilot's body frame; readme.md:
/// "body frame"), passed unchanged.
#[must_use]
pub fn ardupilot_imu(w_frd: &Vector3<f64>, f_frd: &Vector3<f64>) -> ([f64; 3], [f64; 3]) {
    (arr(w_frd), arr(f_frd))
}

/// The three components of a vector.
fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

// ---------------------------------------------------------------- PX4 HIL

/// The inertial part of a MAVLink `HIL_SENSOR` message as PX4 reads it (SI, FRD).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HilSensor {
    /// `xacc, yacc, zacc`: specific force in FRD, gravity included \[m/s²\].
    pub acc_frd_m_s2: [f64; 3],
    /// `xgyro, ygyro, zgyro`: body rates in FRD \[rad/s\].
    pub gyro_frd_rad_s: [f64; 3],
    /// `xmag, ymag, zmag`: magnetic field in FRD \[gauss\].
    pub mag_frd_gauss: [f64; 3],
}

/// `HIL_SENSOR` from the specific force `f_frd` \[m/s²\], body rate `w_frd` \[rad/s\],
/// attitude `q_ned_from_frd` and the earth's field at the vehicle `mag_ned_gauss`
/// (NED \[gauss\]; 1 gauss = 100 µT).
#[must_use]
pub fn hil_sensor(
    f_frd: &Vector3<f64>,
    w_frd: &Vector3<f64>,
    q_ned_from_frd: &UnitQuaternion<f64>,
    mag_ned_gauss: &Vector3<f64>,
) -> HilSensor {
    let mag_frd = q_ned_from_frd.inverse() * mag_ned_gauss;
    HilSensor {
        acc_frd_m_s2: arr(f_frd),
        gyro_frd_rad_s: arr(w_frd),
        mag_frd_gauss: arr(&mag_frd),
    }
}

/// The earth's field NED \[gauss\] back from a `HIL_SENSOR` reading at attitude
/// `q_ned_from_frd` (the inverse of [`hil_sensor`]'s magnetometer).
#[must_use]
pub fn mag_ned_from_hil(s: &HilSensor, q_ned_from_frd: &UnitQuaternion<f64>) -> Vector3<f64> {
    q_ned_from_frd * Vector3::from(s.mag_frd_gauss)
}

/// A MAVLink `HIL_STATE_QUATERNION` in SI units (the wire's degE7, mm, cm/s and mG are
/// scalings of these, applied by the MAVLink encoder).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HilStateQuaternion {
    /// `attitude_quaternion` `[w, x, y, z]`, body FRD to NED.
    pub q_wxyz: [f64; 4],
    /// `rollspeed, pitchspeed, yawspeed`: body rates FRD \[rad/s\].
    pub w_frd_rad_s: [f64; 3],
    /// Geodetic position of the vehicle.
    pub position: Geodetic,
    /// `vx, vy, vz`: ground velocity NED \[m/s\].
    pub v_ned_m_s: [f64; 3],
    /// `xacc, yacc, zacc`: specific force FRD \[m/s²\].
    pub acc_frd_m_s2: [f64; 3],
}

/// A rotorlab state in NED/FRD (the inputs of every conversion of this module).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NedFrdState {
    /// Position from home, NED \[m\].
    pub p_ned: Vector3<f64>,
    /// Velocity, NED \[m/s\].
    pub v_ned: Vector3<f64>,
    /// Attitude, body FRD to NED.
    pub q_ned_from_frd: UnitQuaternion<f64>,
    /// Body rates, FRD \[rad/s\].
    pub w_frd: Vector3<f64>,
}

/// `HIL_STATE_QUATERNION` of state `x` with specific force `f_frd` \[m/s²\], its
/// position from `home`.
#[must_use]
pub fn hil_state_quaternion(
    x: &NedFrdState,
    f_frd: &Vector3<f64>,
    home: &Home,
) -> HilStateQuaternion {
    HilStateQuaternion {
        q_wxyz: wxyz(&x.q_ned_from_frd),
        w_frd_rad_s: arr(&x.w_frd),
        position: home.geodetic_from_ned(&x.p_ned),
        v_ned_m_s: arr(&x.v_ned),
        acc_frd_m_s2: arr(f_frd),
    }
}

/// The state back from a `HIL_STATE_QUATERNION` (positions relative to `home`).
#[must_use]
pub fn state_from_hil(h: &HilStateQuaternion, home: &Home) -> NedFrdState {
    NedFrdState {
        p_ned: home.ned_from_geodetic(&h.position),
        v_ned: Vector3::from(h.v_ned_m_s),
        q_ned_from_frd: quat_from_wxyz(h.q_wxyz),
        w_frd: Vector3::from(h.w_frd_rad_s),
    }
}

/// The velocity part of a MAVLink `HIL_GPS` in SI units: ground speed, course over
/// ground and the NED components (the wire's cm/s and cdeg are scalings of these).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsVelocity {
    /// `vel`: horizontal ground speed \[m/s\] (≥ 0).
    pub ground_speed_m_s: f64,
    /// `cog`: course over ground \[deg\], clockwise from true north, in \[0, 360).
    /// 0 when the vehicle does not move horizontally.
    pub course_deg: f64,
    /// `vn, ve, vd`: velocity NED \[m/s\].
    pub v_ned_m_s: [f64; 3],
}

/// `HIL_GPS` velocity of `v_ned` \[m/s\]: `vel = √(vn² + ve²)`,
/// `cog = atan2(ve, vn)` wrapped into \[0°, 360°) (common.xml `HIL_GPS`: "Course over
/// ground (NOT heading, but direction of movement)").
#[must_use]
pub fn hil_gps_velocity(v_ned: &Vector3<f64>) -> GpsVelocity {
    let speed = v_ned.x.hypot(v_ned.y);
    let course = if speed > 0.0 {
        v_ned.y.atan2(v_ned.x).to_degrees().rem_euclid(360.0)
    } else {
        0.0
    };
    GpsVelocity {
        ground_speed_m_s: speed,
        course_deg: if course >= 360.0 { 0.0 } else { course },
        v_ned_m_s: arr(v_ned),
    }
}

/// The horizontal velocity NED \[m/s\] back from a ground speed and course (the
/// inverse of [`hil_gps_velocity`]'s `vel` and `cog`), with `vd` from `v_down_m_s`.
#[must_use]
pub fn v_ned_from_speed_course(
    ground_speed_m_s: f64,
    course_deg: f64,
    v_down_m_s: f64,
) -> Vector3<f64> {
    let c = course_deg.to_radians();
    Vector3::new(
        ground_speed_m_s * c.cos(),
        ground_speed_m_s * c.sin(),
        v_down_m_s,
    )
}

/// Geodetic coordinates: latitude, longitude \[deg\], altitude above the ellipsoid (or
/// mean sea level, as the home's is) \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Latitude \[deg\], north positive.
    pub lat_deg: f64,
    /// Longitude \[deg\], east positive, in (−180, 180].
    pub lon_deg: f64,
    /// Altitude \[m\], up positive.
    pub alt_m: f64,
}

/// The origin of the local NED frame on the earth, with the local tangent plane's
/// radii (WGS-84 meridian radius `M` and prime-vertical radius `N` at its latitude).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Home {
    origin: Geodetic,
    /// Metres per radian of latitude: `M + h`.
    m_per_rad_lat: f64,
    /// Metres per radian of longitude: `(N + h) cos φ`.
    m_per_rad_lon: f64,
}

impl Home {
    /// A home at `origin`.
    ///
    /// # Errors
    /// [`LinkError::Home`] for a non-finite coordinate, a latitude beyond ±89° (the
    /// tangent plane's east scale vanishes at the poles) or a longitude outside ±180°.
    pub fn new(origin: Geodetic) -> Result<Self, LinkError> {
        let Geodetic {
            lat_deg,
            lon_deg,
            alt_m,
        } = origin;
        if !(lat_deg.is_finite() && lon_deg.is_finite() && alt_m.is_finite()) {
            return Err(LinkError::Home(format!(
                "coordinates must be finite (got {lat_deg}, {lon_deg}, {alt_m})"
            )));
        }
        if lat_deg.abs() > 89.0 || lon_deg.abs() > 180.0 {
            return Err(LinkError::Home(format!(
                "latitude must be within ±89° and longitude within ±180° (got {lat_deg}°, {lon_deg}°)"
            )));
        }
        let e2 = WGS84_F * (2.0 - WGS84_F);
        let phi = lat_deg.to_radians();
        let w = (1.0 - e2 * phi.sin().powi(2)).sqrt();
        let m = WGS84_A_M * (1.0 - e2) / (w * w * w);
        let n = WGS84_A_M / w;
        Ok(Self {
            origin,
            m_per_rad_lat: m + alt_m,
            m_per_rad_lon: (n + alt_m) * phi.cos(),
        })
    }

    /// The home's coordinates.
    #[must_use]
    pub fn origin(&self) -> Geodetic {
        self.origin
    }

    /// Geodetic position of `p_ned` \[m\] from home (local tangent plane).
    #[must_use]
    pub fn geodetic_from_ned(&self, p_ned: &Vector3<f64>) -> Geodetic {
        let o = self.origin;
        let lon = o.lon_deg + (p_ned.y / self.m_per_rad_lon).to_degrees();
        Geodetic {
            lat_deg: o.lat_deg + (p_ned.x / self.m_per_rad_lat).to_degrees(),
            lon_deg: wrap_deg(lon),
            alt_m: o.alt_m - p_ned.z,
        }
    }

    /// NED position \[m\] from home of geodetic `g` (the inverse of
    /// [`Home::geodetic_from_ned`]).
    #[must_use]
    pub fn ned_from_geodetic(&self, g: &Geodetic) -> Vector3<f64> {
        let o = self.origin;
        Vector3::new(
            (g.lat_deg - o.lat_deg).to_radians() * self.m_per_rad_lat,
            wrap_deg(g.lon_deg - o.lon_deg).to_radians() * self.m_per_rad_lon,
            o.alt_m - g.alt_m,
        )
    }
}

/// An angle in degrees wrapped into (−180, 180].
fn wrap_deg(a: f64) -> f64 {
    let w = (a + 180.0).rem_euclid(360.0) - 180.0;
    if w == -180.0 { 180.0 } else { w }
}

// ---------------------------------------------------------------- ENU/FLU

/// A state in ENU/FLU (ROS REP 103, Gazebo): world x east, y north, z up; body x
/// forward, y left, z up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnuFluState {
    /// Position ENU \[m\].
    pub p_enu: Vector3<f64>,
    /// Velocity ENU \[m/s\].
    pub v_enu: Vector3<f64>,
    /// Attitude, body FLU to ENU.
    pub q_enu_from_flu: UnitQuaternion<f64>,
    /// Body rates FLU \[rad/s\] (a body vector: the FRD rates with y and z negated).
    pub w_flu: Vector3<f64>,
}

/// ENU/FLU of a NED/FRD state.
#[must_use]
pub fn enu_flu_from_ned_frd(x: &NedFrdState) -> EnuFluState {
    EnuFluState {
        p_enu: enu_from_ned(&x.p_ned),
        v_enu: enu_from_ned(&x.v_ned),
        q_enu_from_flu: q_enu_from_flu_from_ned_frd(&x.q_ned_from_frd),
        w_flu: flu_from_frd(&x.w_frd),
    }
}

/// NED/FRD of an ENU/FLU state (the inverse of [`enu_flu_from_ned_frd`]).
#[must_use]
pub fn ned_frd_from_enu_flu(x: &EnuFluState) -> NedFrdState {
    NedFrdState {
        p_ned: ned_from_enu(&x.p_enu),
        v_ned: ned_from_enu(&x.v_enu),
        q_ned_from_frd: q_ned_from_frd_from_enu_flu(&x.q_enu_from_flu),
        // FLU → FRD is the same axis flip as FRD → FLU.
        w_frd: flu_from_frd(&x.w_flu),
    }
}

#[cfg(test)]
#[path = "frames_tests.rs"]
mod tests;
