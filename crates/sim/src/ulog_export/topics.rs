//! The PX4 uORB topics the export writes: names, fields and types as PX4's
//! `msg/*.msg` define them (only the fields filled, in PX4's order, `timestamp` first).

/// `vehicle_attitude` (`VehicleAttitude.msg`).
pub(super) const ATTITUDE: (&str, &[(&str, &str)]) = (
    "vehicle_attitude",
    &[
        ("timestamp", "uint64_t"),
        ("timestamp_sample", "uint64_t"),
        ("q", "float[4]"),
    ],
);

/// `vehicle_angular_velocity` (`VehicleAngularVelocity.msg`).
pub(super) const ANGULAR_VELOCITY: (&str, &[(&str, &str)]) = (
    "vehicle_angular_velocity",
    &[
        ("timestamp", "uint64_t"),
        ("timestamp_sample", "uint64_t"),
        ("xyz", "float[3]"),
    ],
);

/// `vehicle_local_position` (`VehicleLocalPosition.msg`).
pub(super) const LOCAL_POSITION: (&str, &[(&str, &str)]) = (
    "vehicle_local_position",
    &[
        ("timestamp", "uint64_t"),
        ("timestamp_sample", "uint64_t"),
        ("xy_valid", "bool"),
        ("z_valid", "bool"),
        ("v_xy_valid", "bool"),
        ("v_z_valid", "bool"),
        ("x", "float"),
        ("y", "float"),
        ("z", "float"),
        ("vx", "float"),
        ("vy", "float"),
        ("vz", "float"),
        ("z_deriv", "float"),
        ("heading", "float"),
        ("xy_global", "bool"),
        ("z_global", "bool"),
        ("dist_bottom_valid", "bool"),
        ("dist_bottom", "float"),
    ],
);

/// `vehicle_local_position_setpoint` (`VehicleLocalPositionSetpoint.msg`).
pub(super) const LOCAL_POSITION_SETPOINT: (&str, &[(&str, &str)]) = (
    "vehicle_local_position_setpoint",
    &[
        ("timestamp", "uint64_t"),
        ("x", "float"),
        ("y", "float"),
        ("z", "float"),
        ("yaw", "float"),
        ("yawspeed", "float"),
        ("vx", "float"),
        ("vy", "float"),
        ("vz", "float"),
    ],
);

/// `trajectory_setpoint` (`TrajectorySetpoint.msg`).
pub(super) const TRAJECTORY_SETPOINT: (&str, &[(&str, &str)]) = (
    "trajectory_setpoint",
    &[
        ("timestamp", "uint64_t"),
        ("position", "float[3]"),
        ("velocity", "float[3]"),
        ("yaw", "float"),
        ("yawspeed", "float"),
    ],
);

/// `vehicle_attitude_setpoint` (`VehicleAttitudeSetpoint.msg`).
pub(super) const ATTITUDE_SETPOINT: (&str, &[(&str, &str)]) = (
    "vehicle_attitude_setpoint",
    &[
        ("timestamp", "uint64_t"),
        ("q_d", "float[4]"),
        ("thrust_body", "float[3]"),
    ],
);

/// `vehicle_rates_setpoint` (`VehicleRatesSetpoint.msg`).
pub(super) const RATES_SETPOINT: (&str, &[(&str, &str)]) = (
    "vehicle_rates_setpoint",
    &[
        ("timestamp", "uint64_t"),
        ("roll", "float"),
        ("pitch", "float"),
        ("yaw", "float"),
        ("thrust_body", "float[3]"),
    ],
);

/// `actuator_outputs` (`ActuatorOutputs.msg`: `uint8 noutputs`, `float32[16] output`).
pub(super) const ACTUATOR_OUTPUTS: (&str, &[(&str, &str)]) = (
    "actuator_outputs",
    &[
        ("timestamp", "uint64_t"),
        ("noutputs", "uint8_t"),
        ("output", "float[16]"),
    ],
);

/// Number of entries of `actuator_outputs.output`.
pub(super) const N_OUTPUTS: usize = 16;

/// `vehicle_status` (`VehicleStatus.msg`).
pub(super) const STATUS: (&str, &[(&str, &str)]) = (
    "vehicle_status",
    &[
        ("timestamp", "uint64_t"),
        ("armed_time", "uint64_t"),
        ("takeoff_time", "uint64_t"),
        ("arming_state", "uint8_t"),
        ("nav_state_timestamp", "uint64_t"),
        ("nav_state_user_intention", "uint8_t"),
        ("nav_state", "uint8_t"),
        ("vehicle_type", "uint8_t"),
        ("is_vtol", "bool"),
        ("system_type", "uint8_t"),
    ],
);

/// `vehicle_land_detected` (`VehicleLandDetected.msg`).
pub(super) const LAND_DETECTED: (&str, &[(&str, &str)]) = (
    "vehicle_land_detected",
    &[
        ("timestamp", "uint64_t"),
        ("ground_contact", "bool"),
        ("maybe_landed", "bool"),
        ("landed", "bool"),
    ],
);

/// `vehicle_status.arming_state`: `ARMING_STATE_ARMED`.
pub(super) const ARMING_STATE_ARMED: f64 = 2.0;
/// `vehicle_status.nav_state`: `NAVIGATION_STATE_OFFBOARD`.
pub(super) const NAVIGATION_STATE_OFFBOARD: f64 = 14.0;
/// `vehicle_status.vehicle_type`: `VEHICLE_TYPE_ROTARY_WING`.
pub(super) const VEHICLE_TYPE_ROTARY_WING: f64 = 1.0;

/// MAVLink `MAV_TYPE` of a multirotor with `n` rotors (`vehicle_status.system_type`,
/// parameter `MAV_TYPE`): quadrotor 2, hexarotor 13, octorotor 14, tricopter 15,
/// otherwise the generic 0.
pub(super) fn mav_type(n_rotors: usize) -> i64 {
    match n_rotors {
        3 => 15,
        4 => 2,
        6 => 13,
        8 => 14,
        _ => 0,
    }
}
