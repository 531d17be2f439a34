//! The scenario file as written (raw serde structures, `deny_unknown_fields`).
//!
//! ```toml
//! format = "rotorlab-scenario-1"  # optional: what the file is
//! name = "iris-step"
//! vehicle = "iris-plus"          # built-in name, or a path relative to this file
//! duration_s = 20.0
//! seed = 1                       # random seed (turbulence)
//!
//! [integration]
//! method = "rk4"                 # or "semi_implicit_euler"
//! dt_s = 0.001
//!
//! [log]
//! rate_hz = 100.0                # 1/(rate·dt) must be an integer
//!
//! [controller]                   # read by the kind's own module (crate::controllers)
//! kind = "cascade"               # or "open_loop" (with replay_csv = "file.csv")
//! [controller.gains.position]    # any subset of the cascade gains overrides
//! kp_xy = 1.0                    # the vehicle file's [controller.gains], then the defaults
//!
//! [sensor]                       # optional: delay and noise of the measurements
//! delay_s = 0.02
//!
//! [initial]
//! position_m = [0, 0, -2]        # NED (z = -2: 2 m above the ground)
//! euler_deg = [0, 0, 0]          # roll, pitch, yaw (ZYX)
//! rotors = "hover"               # "hover", "idle", or omit for hover when airborne
//!
//! [[setpoint]]                   # position/yaw steps at given times
//! t_s = 1.0
//! position_m = [10, 0, -2]
//! yaw_deg = 0
//!
//! [[setpoint]]                   # or velocity, attitude or rate references (SetpointFile)
//! t_s = 8.0
//! level = "attitude"
//! roll_deg = 20
//! z_m = -5                       # altitude held by the vertical loop (or thrust_n)
//! shape = "step"                 # or "ramp" / "doublet" with duration_s
//!
//! [[wind]]                       # constant | step | ramp | gust (velocity the air moves with, NED)
//! kind = "gust"
//! t_start_s = 5.0
//! rise_s = 1.0
//! hold_s = 4.0
//! fall_s = 1.0
//! velocity_ned_m_s = [-7, 0, 0]
//!
//! [turbulence]                   # Dryden, MIL-HDBK-1797
//! wind_speed_20ft_m_s = 5.0
//!
//! [[disturbance]]                # force (NED, N) or torque (FRD, N·m) held for a duration
//! kind = "force"
//! t_s = 8.0
//! duration_s = 0.1
//! force_ned_n = [0, 5, 0]
//!
//! [[fault]]                      # a rotor fault from t_s on (crate::fault)
//! kind = "rotor"
//! rotor = 1                      # 1-based, in the vehicle file's [[rotor]] order
//! t_s = 5.0
//! efficiency = 0.0               # thrust AND torque × efficiency, in [0, 1] (0 = dead) ...
//! # omega_max_rad_s = 600.0      # ... or exactly one of: the rotor's speed capped [rad/s]
//! detected_after_s = 0.1         # optional: the allocator is told this long after t_s
//! ```

use serde::Deserialize;

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Short name.
    pub name: String,
    /// One-line description.
    #[serde(default)]
    pub description: String,
    /// Which experiment of which paper this reproduces, and other sources.
    #[serde(default)]
    pub sources: Vec<String>,
    /// Built-in vehicle name or path to a vehicle file (relative to the scenario file).
    pub vehicle: String,
    /// Model time to simulate \[s\] (> 0).
    pub duration_s: f64,
    /// Random seed (turbulence).
    #[serde(default)]
    pub seed: u64,
    /// Integration settings.
    #[serde(default)]
    pub integration: IntegrationFile,
    /// Log settings.
    #[serde(default)]
    pub log: LogFile,
    /// What the file is (`"rotorlab-scenario-1"`; optional for older files).
    #[serde(default)]
    pub format: Option<String>,
    /// Controller settings: `kind` (default `"cascade"`) picks a kind of the
    /// controller registry ([`crate::controllers`]), which reads the rest.
    #[serde(default)]
    pub controller: toml::Table,
    /// The sensor stage between the plant's truth and the controller.
    #[serde(default)]
    pub sensor: SensorFile,
    /// Initial state.
    #[serde(default)]
    pub initial: InitialFile,
    /// Position/yaw setpoint steps.
    #[serde(default, rename = "setpoint")]
    pub setpoints: Vec<SetpointFile>,
    /// A waypoint list (instead of setpoint steps).
    #[serde(default)]
    pub waypoints: Option<WaypointsFile>,
    /// Deterministic wind components (summed).
    #[serde(default)]
    pub wind: Vec<WindFile>,
    /// Dryden turbulence.
    #[serde(default)]
    pub turbulence: Option<TurbulenceFile>,
    /// Force/torque disturbances.
    #[serde(default, rename = "disturbance")]
    pub disturbances: Vec<DisturbanceFile>,
    /// Gravity and ground.
    #[serde(default)]
    pub environment: EnvironmentFile,
    /// Rotor faults.
    #[serde(default, rename = "fault")]
    pub faults: Vec<FaultFile>,
    /// The position-data failsafe (`crate::failsafe`).
    #[serde(default)]
    pub failsafe: Option<crate::failsafe::FailsafeFile>,
    /// Estimators run beside the controller (`crate::gust`).
    #[serde(default)]
    pub estimator: crate::gust::EstimatorFile,
    /// Test signals added after the controller (`crate::injection`).
    #[serde(default, rename = "injection")]
    pub injections: Vec<crate::injection::InjectionFile>,
}

/// One `[[fault]]`: from `t_s` on, a rotor gives `efficiency` of its thrust and
/// torque, or cannot exceed `omega_max_rad_s` (exactly one of the two).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultFile {
    /// A degraded rotor (see [`crate::fault`]).
    Rotor {
        /// Rotor number, 1-based in the vehicle file's `[[rotor]]` order.
        rotor: i64,
        /// Start of the fault \[s\] (≥ 0).
        t_s: f64,
        /// Fraction of the nominal thrust and torque, in \[0, 1\] (0: dead rotor).
        #[serde(default)]
        efficiency: Option<f64>,
        /// Speed cap \[rad/s\], in \[ω_min, ω_max\] of that rotor.
        #[serde(default)]
        omega_max_rad_s: Option<f64>,
        /// Delay after `t_s` at which the controller's allocator is told \[s\] (≥ 0);
        /// absent: never told.
        #[serde(default)]
        detected_after_s: Option<f64>,
    },
}

/// `[integration]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegrationFile {
    /// `"rk4"` (default) or `"semi_implicit_euler"`.
    pub method: rotorlab_vehicle::Integrator,
    /// Physics step \[s\] (> 0; default 0.001).
    pub dt_s: f64,
}

impl Default for IntegrationFile {
    fn default() -> Self {
        Self {
            method: rotorlab_vehicle::Integrator::Rk4,
            dt_s: 0.001,
        }
    }
}

/// `[log]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LogFile {
    /// Rows per second of model time \[Hz\] (default 100).
    pub rate_hz: f64,
}

impl Default for LogFile {
    fn default() -> Self {
        Self { rate_hz: 100.0 }
    }
}

/// How the rotors start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RotorStart {
    /// At the hover trim speeds.
    Hover,
    /// At idle (ω_min).
    Idle,
}

/// `[initial]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialFile {
    /// Position NED \[m\] (default origin: on the ground).
    #[serde(deserialize_with = "rotorlab_data::shape::array")]
    pub position_m: [f64; 3],
    /// Velocity NED [m/s].
    #[serde(deserialize_with = "rotorlab_data::shape::array")]
    pub velocity_m_s: [f64; 3],
    /// Roll, pitch, yaw (ZYX) \[deg\].
    #[serde(deserialize_with = "rotorlab_data::shape::array")]
    pub euler_deg: [f64; 3],
    /// Body rates p, q, r [deg/s].
    #[serde(deserialize_with = "rotorlab_data::shape::array")]
    pub rates_deg_s: [f64; 3],
    /// Rotor start: `"hover"` or `"idle"`; default hover when airborne (z < 0), idle on the ground.
    pub rotors: Option<RotorStart>,
}

/// Level of a `[[setpoint]]` entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LevelFile {
    /// Position + yaw (default).
    #[default]
    Position,
    /// Velocity + yaw rate.
    Velocity,
    /// Attitude + thrust or altitude.
    Attitude,
    /// Body rates + thrust.
    Rate,
    /// Descend and disarm on touchdown.
    Land,
}

/// Shape of a `[[setpoint]]` change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeFile {
    /// At once (default).
    #[default]
    Step,
    /// Linearly over `duration_s`.
    Ramp,
    /// `+Δ` then `−Δ` for half of `duration_s` each, then back.
    Doublet,
}

/// One `[[setpoint]]` change: from `t_s` on, a reference at `level`.
///
/// | level | keys |
/// |---|---|
/// | `position` (default) | `position_m` (NED), `yaw_deg` — each unchanged if omitted |
/// | `velocity` | `velocity_ned_m_s`, `yaw_rate_deg_s` (default 0) |
/// | `attitude` | `roll_deg`, `pitch_deg`, `yaw_deg` (default 0, 0, the current yaw) and exactly one of `thrust_n` or `z_m` (altitude held by the vertical loop), carried over from the previous attitude entry if omitted |
/// | `rate` | `rate_frd_deg_s` (FRD), `thrust_n` |
/// | `land` | `descent_m_s` (default: the controller's landing speed, PX4 `MPC_LAND_SPEED`); holds the current horizontal position and heading, the rotors stop on touchdown |
///
/// `shape = "step" | "ramp" | "doublet"` with `duration_s` for the last two.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetpointFile {
    /// Time of the change \[s\].
    pub t_s: f64,
    /// Level of the reference.
    #[serde(default)]
    pub level: LevelFile,
    /// How the change is applied.
    #[serde(default)]
    pub shape: ShapeFile,
    /// Ramp time or doublet width \[s\].
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Position setpoint NED \[m\] (position level).
    #[serde(default, deserialize_with = "rotorlab_data::shape::option_array")]
    pub position_m: Option<[f64; 3]>,
    /// Yaw setpoint \[deg\] (position and attitude levels).
    #[serde(default)]
    pub yaw_deg: Option<f64>,
    /// Velocity setpoint NED \[m/s\] (velocity level).
    #[serde(default)]
    pub velocity_ned_m_s: Option<[f64; 3]>,
    /// Yaw-rate setpoint \[deg/s\] (velocity level).
    #[serde(default)]
    pub yaw_rate_deg_s: Option<f64>,
    /// Roll setpoint \[deg\] (attitude level, ZYX).
    #[serde(default)]
    pub roll_deg: Option<f64>,
    /// Pitch setpoint \[deg\] (attitude level, ZYX).
    #[serde(default)]
    pub pitch_deg: Option<f64>,
    /// Collective thrust \[N\] (attitude and rate levels).
    #[serde(default)]
    pub thrust_n: Option<f64>,
    /// Altitude setpoint as NED z \[m\] (attitude level; altitude = −z).
    #[serde(default)]
    pub z_m: Option<f64>,
    /// Body-rate setpoint FRD \[deg/s\] (rate level).
    #[serde(default)]
    pub rate_frd_deg_s: Option<[f64; 3]>,
    /// Descent rate \[m/s\] (land level).
    #[serde(default)]
    pub descent_m_s: Option<f64>,
}

/// `[sensor]`: what the controller measures. The state sensor, optionally delayed
/// and with white Gaussian noise (each noise source draws from its own random
/// stream, see [`crate::streams`]); with `[sensor.imu]` the attitude and body rates
/// come from an IMU and a complementary filter instead (`crate::sensor`).
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorFile {
    /// Transport delay of every measurement \[s\] (a multiple of `integration.dt_s`; default 0).
    pub delay_s: f64,
    /// Standard deviation of the position noise, per NED axis \[m\].
    pub position_noise_m: f64,
    /// Standard deviation of the velocity noise, per NED axis \[m/s\].
    pub velocity_noise_m_s: f64,
    /// Standard deviation of the attitude noise, a body-frame rotation vector per axis \[deg\].
    pub attitude_noise_deg: f64,
    /// Standard deviation of the gyro noise, per FRD axis \[deg/s\].
    pub rate_noise_deg_s: f64,
    /// Onboard attitude estimation from an IMU (absent: the state sensor's attitude).
    pub imu: Option<ImuFile>,
    /// Motion capture: position, velocity (differentiated) and attitude from captures
    /// at a rate, with latency and dropouts (absent: the state sensor's).
    pub mocap: Option<MocapFile>,
    /// Barometric altimeter for the height and climb rate (absent: the inner sensor's).
    pub baro: Option<BaroFile>,
}

/// `[sensor.baro]`: barometric altitude (`crate::sensor::baro`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BaroFile {
    /// White noise per sample \[m\] (default 0).
    pub noise_m: f64,
    /// Bias \[m\] (default 0).
    pub bias_m: f64,
    /// Drift \[m/s\] (default 0).
    pub drift_m_s: f64,
    /// First-order lag \[s\] (default 0).
    pub lag_s: f64,
    /// Static-pressure error over dynamic pressure, negative for suction (default 0).
    pub airspeed_coefficient: f64,
    /// Time constant of the climb-rate differentiator \[s\] (default 0.05).
    pub velocity_filter_s: f64,
}

impl Default for BaroFile {
    fn default() -> Self {
        Self {
            noise_m: 0.0,
            bias_m: 0.0,
            drift_m_s: 0.0,
            lag_s: 0.0,
            airspeed_coefficient: 0.0,
            velocity_filter_s: 0.05,
        }
    }
}

/// `[sensor.mocap]`: motion capture (seed 001 ch. 2, `crate::sensor::mocap`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MocapFile {
    /// Capture rate \[Hz\] (default 100, seed 001's Vicon stream); 1/(rate·dt) must be whole.
    pub rate_hz: f64,
    /// Position noise per NED axis \[m\] (default 0).
    pub position_noise_m: f64,
    /// Attitude noise per body axis \[deg\] (default 0).
    pub attitude_noise_deg: f64,
    /// Latency \[s\] (a multiple of `integration.dt_s`; default 0).
    pub latency_s: f64,
    /// Time constant of the velocity differentiator s/(τs+1) \[s\] (default 0.05).
    pub velocity_filter_s: f64,
    /// Windows `[start_s, end_s]` without captures (default none).
    pub dropouts: Vec<[f64; 2]>,
}

impl Default for MocapFile {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            position_noise_m: 0.0,
            attitude_noise_deg: 0.0,
            latency_s: 0.0,
            velocity_filter_s: 0.05,
            dropouts: Vec::new(),
        }
    }
}

/// `[sensor.imu]`: the IMU's error model and the complementary filter's gains
/// (`crate::sensor::imu`, `crate::sensor::attitude_filter`). Typical MEMS values,
/// for scale: gyro noise density 0.005–0.015 deg/s/√Hz, accelerometer 100–300 µg/√Hz
/// (0.001–0.003 m/s²/√Hz), turn-on gyro bias up to a few deg/s.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuFile {
    /// Gyro white-noise density \[deg/s/√Hz\] (default 0).
    pub gyro_noise_density_deg_s_sqrt_hz: f64,
    /// Gyro bias at the start, FRD \[deg/s\] (default 0).
    pub gyro_bias_deg_s: [f64; 3],
    /// Gyro bias random walk \[deg/s²/√Hz\] (default 0).
    pub gyro_bias_walk_deg_s2_sqrt_hz: f64,
    /// Accelerometer white-noise density \[m/s²/√Hz\] (default 0).
    pub accel_noise_density_m_s2_sqrt_hz: f64,
    /// Accelerometer bias at the start, FRD \[m/s²\] (default 0).
    pub accel_bias_m_s2: [f64; 3],
    /// Accelerometer bias random walk \[m/s³/√Hz\] (default 0).
    pub accel_bias_walk_m_s3_sqrt_hz: f64,
    /// White noise of the heading reference per sample \[deg\] (default 0).
    pub heading_noise_deg: f64,
    /// Filter proportional gain \[1/s\] (default 1).
    pub filter_kp: f64,
    /// Filter integral gain, gyro-bias estimation \[1/s²\] (default 0.1).
    pub filter_ki: f64,
    /// Low-pass time constant of the velocity derivative \[s\] (default 0.05).
    pub accel_lowpass_s: f64,
    /// Position and velocity from a Kalman filter on the accelerometer and the position
    /// fixes (`crate::sensor::position_kf`) instead of the inner sensor's (default false).
    pub position_kf: bool,
    /// The filter's acceleration noise density \[m/s²/√Hz\] (default 0.05: the
    /// accelerometer's noise and the attitude estimate's error times g).
    pub kf_accel_noise_m_s2_sqrt_hz: f64,
    /// The filter's position-fix noise \[m\] (default 0.001).
    pub kf_fix_noise_m: f64,
}

impl Default for ImuFile {
    fn default() -> Self {
        Self {
            gyro_noise_density_deg_s_sqrt_hz: 0.0,
            gyro_bias_deg_s: [0.0; 3],
            gyro_bias_walk_deg_s2_sqrt_hz: 0.0,
            accel_noise_density_m_s2_sqrt_hz: 0.0,
            accel_bias_m_s2: [0.0; 3],
            accel_bias_walk_m_s3_sqrt_hz: 0.0,
            heading_noise_deg: 0.0,
            filter_kp: 1.0,
            filter_ki: 0.1,
            accel_lowpass_s: 0.05,
            position_kf: false,
            kf_accel_noise_m_s2_sqrt_hz: 0.05,
            kf_fix_noise_m: 0.001,
        }
    }
}

/// `[waypoints]`: visit points in order; the next is commanded once the vehicle
/// has stayed within `acceptance_radius_m` of the current one for `hold_s`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointsFile {
    /// Time the first waypoint is commanded \[s\] (default 0).
    #[serde(default)]
    pub start_s: f64,
    /// Acceptance radius \[m\] (default 0.3).
    #[serde(default = "default_radius")]
    pub acceptance_radius_m: f64,
    /// Time to stay inside the radius before moving on \[s\] (default 0).
    #[serde(default)]
    pub hold_s: f64,
    /// The points, NED \[m\].
    #[serde(deserialize_with = "rotorlab_data::shape::vec_of_arrays")]
    pub points_m: Vec<[f64; 3]>,
    /// Yaw at every waypoint \[deg\] (default: the initial yaw).
    #[serde(default)]
    pub yaw_deg: Option<f64>,
}

fn default_radius() -> f64 {
    0.3
}

/// One `[[wind]]` component; velocities are the air's velocity over the ground, NED [m/s].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum WindFile {
    /// Constant wind.
    Constant {
        /// Wind velocity NED [m/s].
        #[serde(deserialize_with = "rotorlab_data::shape::array")]
        velocity_ned_m_s: [f64; 3],
    },
    /// Wind switched on at `t_s`.
    Step {
        /// Start \[s\].
        t_s: f64,
        /// Wind velocity NED [m/s].
        #[serde(deserialize_with = "rotorlab_data::shape::array")]
        velocity_ned_m_s: [f64; 3],
    },
    /// Linear ramp from zero to the velocity, then held.
    Ramp {
        /// Ramp start \[s\].
        t_start_s: f64,
        /// Ramp end \[s\].
        t_end_s: f64,
        /// Final wind velocity NED [m/s].
        #[serde(deserialize_with = "rotorlab_data::shape::array")]
        velocity_ned_m_s: [f64; 3],
    },
    /// Gust pulse (1 − cos rise and fall), e.g. a fan (seed 001 §5.4, ≈ 7 m/s).
    Gust {
        /// Rise start \[s\].
        t_start_s: f64,
        /// Rise duration \[s\].
        rise_s: f64,
        /// Full-strength duration \[s\].
        hold_s: f64,
        /// Fall duration \[s\].
        fall_s: f64,
        /// Peak wind velocity NED [m/s].
        #[serde(deserialize_with = "rotorlab_data::shape::array")]
        velocity_ned_m_s: [f64; 3],
    },
}

/// `[turbulence]`: Dryden turbulence (MIL-HDBK-1797 low altitude).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceFile {
    /// Wind speed at 20 ft (6.1 m) [m/s]: σ_w = 0.1 W₂₀.
    pub wind_speed_20ft_m_s: f64,
    /// Altitude for the scale lengths \[m\] (default: the initial altitude, at least 3.05 m).
    #[serde(default)]
    pub altitude_m: Option<f64>,
    /// Airspeed converting scales to time [m/s] (default: mean wind speed, at least 1 m/s).
    #[serde(default)]
    pub airspeed_m_s: Option<f64>,
}

/// One `[[disturbance]]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DisturbanceFile {
    /// A force on the centre of mass, NED \[N\], for `duration_s` from `t_s`.
    Force {
        /// Start \[s\].
        t_s: f64,
        /// Duration \[s\] (> 0).
        duration_s: f64,
        /// Force NED \[N\].
        #[serde(deserialize_with = "rotorlab_data::shape::array")]
        force_ned_n: [f64; 3],
    },
    /// A torque on the body, FRD [N·m], for `duration_s` from `t_s`.
    Torque {
        /// Start \[s\].
        t_s: f64,
        /// Duration \[s\] (> 0).
        duration_s: f64,
        /// Torque FRD [N·m].
        #[serde(deserialize_with = "rotorlab_data::shape::array")]
        torque_frd_nm: [f64; 3],
    },
}

/// `[environment]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvironmentFile {
    /// Gravitational acceleration [m/s²] (default 9.80665).
    pub g_m_s2: f64,
    /// Ground plane at z = 0 (default true).
    pub ground: bool,
}

impl Default for EnvironmentFile {
    fn default() -> Self {
        Self {
            g_m_s2: rotorlab_vehicle::G_STANDARD,
            ground: true,
        }
    }
}
