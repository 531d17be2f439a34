//! The sensors PX4 reads from `HIL_SENSOR` and `HIL_GPS`, with realistic noise by
//! default (PX4's EKF2 needs noisy, consistent sensors to pass its pre-arm checks).
//!
//! | sensor | model | default | source |
//! |---|---|---|---|
//! | gyro | [`Imu`]: white noise density, bias random walk | 3.39e-4 rad/s/√Hz, 3.88e-5 rad/s²/√Hz | ADIS16448 figures used as the defaults of PX4's Gazebo Classic IMU plugin (`PX4-SITL_gazebo-classic`, `gazebo_imu_plugin.h`: 2·35 °/h/√Hz and 2·4.2e-6 ... as rad) |
//! | accelerometer | [`Imu`] | 4.0e-3 m/s²/√Hz, 6.0e-3 m/s³/√Hz | the same plugin (2·2.0e-3 and 2·3.0e-3) |
//! | magnetometer | world field NED rotated into FRD, white noise | σ = 0.4 mgauss/√Hz·√(rate) ≈ 6.3 mgauss at 250 Hz | the noise density default of the Gazebo Classic magnetometer plugin (`gazebo_magnetometer_plugin.h`, 0.4e-3 gauss/√Hz) |
//! | barometer | ISA pressure at the altitude, white noise | σ = 1.2 Pa | MS5611 datasheet, RMS resolution 0.012 mbar at OSR 4096 |
//! | GPS | truth + white noise, a latency, at a rate | 10 Hz; σ 0.3 m horizontal, 0.5 m vertical, 0.05 m/s; eph 0.9 m, epv 1.4 m; no latency | typical u-blox M8 figures; EKF2 accepts eph < EKF2_REQ_EPH = 3 m, epv < EKF2_REQ_EPV = 5 m |
//!
//! The world field default is for the default home (Zurich, 47.397742° N, 8.545594° E,
//! 488 m, PX4's SITL home): the World Magnetic Model (WMM2025) gives there a total
//! intensity of about 48.3 µT, inclination about 63.6° down and declination about
//! 2.9° east (rounded; NOAA's WMM calculator for 2025), i.e. NED ≈ (0.2145, 0.0109,
//! 0.4326) gauss. PX4 compares the measured field with its own WMM tables
//! (`COM_ARM_MAG_STR`), so another home needs its own field (`mag_ned_gauss`).
//!
//! The accelerometer saturates at ±16 g per axis ([`ACCEL_RANGE_M_S2`]), as PX4's
//! simulated one does: PX4's `SimulatorMavlink` stores the reading as an int16 at g/2048
//! per count (a ±16 g range) without clamping, so a larger value wraps round and changes
//! sign. A touchdown faster than about 0.59 m/s stops the vehicle within one physics
//! step, and the mean specific force over a 4 ms frame then exceeds 16 g: unclamped, PX4
//! read −18.2 g as +13.8 g, its height estimate jumped and the vehicle bounced.
//!
//! ISA troposphere (ICAO Doc 7488, up to 11 km): `T = 288.15 K − 0.0065 K/m · h`,
//! `p = 101 325 Pa · (T/288.15 K)^5.255 88` (the exponent `g₀M/(R L)` = 9.806 65 ·
//! 0.028 964 4 / (8.314 32 · 0.0065)).

use std::collections::VecDeque;

use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rotorlab_sim::sensor::ImuSpec;

use crate::LinkError;

/// Range of the simulated accelerometer per axis: ±16 g [m/s²] (module documentation).
pub const ACCEL_RANGE_M_S2: f64 = 16.0 * 9.80665;

/// The accelerometer reading saturated at ±[`ACCEL_RANGE_M_S2`] per axis.
#[must_use]
pub fn saturate_accel(f_frd: &Vector3<f64>) -> Vector3<f64> {
    f_frd.map(|a| a.clamp(-ACCEL_RANGE_M_S2, ACCEL_RANGE_M_S2))
}
use crate::frames::{Geodetic, GpsVelocity, Home, hil_gps_velocity};

/// ISA sea-level pressure \[Pa\].
pub const ISA_P0_PA: f64 = 101_325.0;
/// ISA sea-level temperature \[K\].
pub const ISA_T0_K: f64 = 288.15;
/// ISA troposphere lapse rate \[K/m\].
pub const ISA_LAPSE_K_PER_M: f64 = 0.0065;
/// ISA pressure exponent `g₀ M / (R L)` \[-\].
pub const ISA_EXPONENT: f64 = 5.255_88;

/// ISA temperature \[K\] at altitude `alt_m` \[m\] above mean sea level.
#[must_use]
pub fn isa_temperature_k(alt_m: f64) -> f64 {
    ISA_T0_K - ISA_LAPSE_K_PER_M * alt_m
}

/// ISA static pressure \[Pa\] at altitude `alt_m` \[m\] (troposphere, module docs).
#[must_use]
pub fn isa_pressure_pa(alt_m: f64) -> f64 {
    ISA_P0_PA * (isa_temperature_k(alt_m) / ISA_T0_K).powf(ISA_EXPONENT)
}

/// The ISA altitude \[m\] of static pressure `p_pa` \[Pa\] (the inverse of
/// [`isa_pressure_pa`]).
#[must_use]
pub fn isa_altitude_m(p_pa: f64) -> f64 {
    (ISA_T0_K / ISA_LAPSE_K_PER_M) * (1.0 - (p_pa / ISA_P0_PA).powf(1.0 / ISA_EXPONENT))
}

/// The GPS model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsSpec {
    /// Fix rate \[Hz\] (PX4's simulated receivers run at 5–10 Hz).
    pub rate_hz: f64,
    /// White noise of the horizontal position, per axis \[m\].
    pub noise_horizontal_m: f64,
    /// White noise of the altitude \[m\].
    pub noise_vertical_m: f64,
    /// White noise of each velocity component \[m/s\].
    pub noise_velocity_m_s: f64,
    /// Latency: a fix describes the vehicle this long before it is sent \[s\].
    pub latency_s: f64,
    /// Reported horizontal accuracy `eph` \[m\].
    pub eph_m: f64,
    /// Reported vertical accuracy `epv` \[m\].
    pub epv_m: f64,
    /// Satellites visible.
    pub satellites: u8,
}

impl Default for GpsSpec {
    fn default() -> Self {
        Self {
            rate_hz: 10.0,
            noise_horizontal_m: 0.3,
            noise_vertical_m: 0.5,
            noise_velocity_m_s: 0.05,
            latency_s: 0.0,
            eph_m: 0.9,
            epv_m: 1.4,
            satellites: 10,
        }
    }
}

/// All sensor settings of the PX4 link (module docs for the defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorSpec {
    /// Gyro and accelerometer errors (a scenario's `[sensor.imu]` replaces it).
    pub imu: ImuSpec,
    /// The earth's field at home, NED \[gauss\].
    pub mag_ned_gauss: Vector3<f64>,
    /// Magnetometer white-noise density \[gauss/√Hz\].
    pub mag_noise_density: f64,
    /// Barometer white noise per sample \[Pa\].
    pub baro_noise_pa: f64,
    /// The GPS.
    pub gps: GpsSpec,
}

impl Default for SensorSpec {
    fn default() -> Self {
        Self {
            imu: ImuSpec {
                gyro_noise_density: 3.394e-4,
                gyro_bias_walk: 3.8785e-5,
                accel_noise_density: 4.0e-3,
                accel_bias_walk: 6.0e-3,
                ..ImuSpec::default()
            },
            mag_ned_gauss: Vector3::new(0.2145, 0.0109, 0.4326),
            mag_noise_density: 0.4e-3,
            baro_noise_pa: 1.2,
            gps: GpsSpec::default(),
        }
    }
}

impl SensorSpec {
    /// Check that every number is finite and every noise non-negative.
    ///
    /// # Errors
    /// [`LinkError::Px4`] naming the first bad setting.
    pub fn validate(&self) -> Result<(), LinkError> {
        let g = &self.gps;
        let checks = [
            ("mag_noise_density", self.mag_noise_density),
            ("baro_noise_pa", self.baro_noise_pa),
            ("gps noise_horizontal_m", g.noise_horizontal_m),
            ("gps noise_vertical_m", g.noise_vertical_m),
            ("gps noise_velocity_m_s", g.noise_velocity_m_s),
            ("gps latency_s", g.latency_s),
            ("gps eph_m", g.eph_m),
            ("gps epv_m", g.epv_m),
        ];
        for (name, v) in checks {
            if !(v.is_finite() && v >= 0.0) {
                return Err(LinkError::Px4(format!(
                    "{name} must be a finite number ≥ 0 (got {v})"
                )));
            }
        }
        if !(g.rate_hz.is_finite() && g.rate_hz > 0.0) {
            return Err(LinkError::Px4(format!(
                "GPS rate must be a positive number of Hz (got {})",
                g.rate_hz
            )));
        }
        if !self.mag_ned_gauss.iter().all(|v| v.is_finite()) {
            return Err(LinkError::Px4("the magnetic field must be finite".into()));
        }
        Ok(())
    }
}

/// One standard normal draw.
fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

/// A barometer reading in the units of `HIL_SENSOR`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaroReading {
    /// `abs_pressure` \[hPa\].
    pub abs_pressure_hpa: f64,
    /// `pressure_alt`: ISA altitude of the measured pressure \[m\].
    pub pressure_alt_m: f64,
    /// `temperature` \[°C\] (ISA at the altitude).
    pub temperature_c: f64,
}

/// The barometer: ISA pressure at the altitude plus white noise.
#[derive(Debug, Clone)]
pub struct Baro {
    noise_pa: f64,
    rng: ChaCha8Rng,
}

impl Baro {
    /// A barometer with white noise `noise_pa` \[Pa\], drawing from `rng`.
    #[must_use]
    pub fn new(noise_pa: f64, rng: ChaCha8Rng) -> Self {
        Self { noise_pa, rng }
    }

    /// The reading at altitude `alt_m` \[m\] above mean sea level.
    pub fn sample(&mut self, alt_m: f64) -> BaroReading {
        let p = isa_pressure_pa(alt_m) + self.noise_pa * gauss(&mut self.rng);
        BaroReading {
            abs_pressure_hpa: p / 100.0,
            pressure_alt_m: isa_altitude_m(p),
            temperature_c: isa_temperature_k(alt_m) - 273.15,
        }
    }
}

/// The magnetometer: the world field rotated into the body plus white noise.
#[derive(Debug, Clone)]
pub struct Mag {
    field_ned_gauss: Vector3<f64>,
    sigma_gauss: f64,
    rng: ChaCha8Rng,
}

impl Mag {
    /// A magnetometer in field `field_ned_gauss`, sampled every `dt_s` \[s\] with
    /// noise density `density` \[gauss/√Hz\] (σ = density/√dt), drawing from `rng`.
    #[must_use]
    pub fn new(field_ned_gauss: Vector3<f64>, density: f64, dt_s: f64, rng: ChaCha8Rng) -> Self {
        let sigma = if dt_s > 0.0 {
            density / dt_s.sqrt()
        } else {
            0.0
        };
        Self {
            field_ned_gauss,
            sigma_gauss: sigma,
            rng,
        }
    }

    /// The world field NED \[gauss\] (noise-free, for the frame conversion).
    #[must_use]
    pub fn field_ned_gauss(&self) -> Vector3<f64> {
        self.field_ned_gauss
    }

    /// The field NED plus one noise draw \[gauss\]; [`crate::frames::hil_sensor`]
    /// rotates it into the body (the noise is isotropic, so adding it before the
    /// rotation is the same in distribution).
    pub fn sample_ned(&mut self) -> Vector3<f64> {
        let n = Vector3::new(
            gauss(&mut self.rng),
            gauss(&mut self.rng),
            gauss(&mut self.rng),
        );
        self.field_ned_gauss + n * self.sigma_gauss
    }
}

/// A GPS fix in SI units (the wire's degE7, mm and cm/s are scalings of these).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsFix {
    /// When the fix describes the vehicle \[s\].
    pub t_s: f64,
    /// Position.
    pub position: Geodetic,
    /// Velocity, ground speed and course.
    pub velocity: GpsVelocity,
}

/// The GPS receiver: fixes at its rate, noise, and the latency queue.
#[derive(Debug, Clone)]
pub struct Gps {
    spec: GpsSpec,
    rng: ChaCha8Rng,
    next_fix_s: f64,
    queue: VecDeque<GpsFix>,
}

impl Gps {
    /// A receiver with `spec`, drawing from `rng`; its first fix is at t = 0.
    #[must_use]
    pub fn new(spec: GpsSpec, rng: ChaCha8Rng) -> Self {
        Self {
            spec,
            rng,
            next_fix_s: 0.0,
            queue: VecDeque::new(),
        }
    }

    /// The receiver's settings.
    #[must_use]
    pub fn spec(&self) -> &GpsSpec {
        &self.spec
    }

    /// At time `t_s` with the vehicle at `p_ned`, `v_ned` from `home`: take a fix if one
    /// is due, and return the fix to send now (the oldest fix at least the latency old),
    /// if any.
    pub fn update(
        &mut self,
        t_s: f64,
        p_ned: &Vector3<f64>,
        v_ned: &Vector3<f64>,
        home: &Home,
    ) -> Option<GpsFix> {
        let s = self.spec;
        // A fix is due at the first frame at or after each 1/rate tick (1 ns slack).
        if t_s + 1e-9 >= self.next_fix_s {
            let noise_p = Vector3::new(
                s.noise_horizontal_m * gauss(&mut self.rng),
                s.noise_horizontal_m * gauss(&mut self.rng),
                s.noise_vertical_m * gauss(&mut self.rng),
            );
            let noise_v = Vector3::new(
                gauss(&mut self.rng),
                gauss(&mut self.rng),
                gauss(&mut self.rng),
            ) * s.noise_velocity_m_s;
            self.queue.push_back(GpsFix {
                t_s,
                position: home.geodetic_from_ned(&(p_ned + noise_p)),
                velocity: hil_gps_velocity(&(v_ned + noise_v)),
            });
            while self.next_fix_s <= t_s + 1e-9 {
                self.next_fix_s += 1.0 / s.rate_hz;
            }
        }
        match self.queue.front() {
            Some(f) if f.t_s + s.latency_s <= t_s + 1e-9 => self.queue.pop_front(),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn the_accelerometer_saturates_at_sixteen_g() {
        // A touchdown spike of −18.2 g (a 0.67 m/s touchdown in a 4 ms frame) reads −16 g.
        let f = saturate_accel(&Vector3::new(0.5, -200.0, -178.5));
        assert_eq!(f, Vector3::new(0.5, -156.9064, -156.9064));
    }

    /// ISA reference values (ICAO Doc 7488 table): 1000 m → 89 874.6 Pa and 281.65 K;
    /// 500 m → 95 461 Pa (within 1 Pa); altitude back from pressure within 1 mm.
    #[test]
    fn isa_reference_values_and_inverse() {
        assert!((isa_pressure_pa(0.0) - 101_325.0).abs() < 1e-9);
        assert!((isa_pressure_pa(1000.0) - 89_874.6).abs() < 1.0);
        assert!((isa_temperature_k(1000.0) - 281.65).abs() < 1e-12);
        assert!(
            (isa_pressure_pa(500.0) - 95_461.0).abs() < 1.0,
            "{}",
            isa_pressure_pa(500.0)
        );
        for h in [-100.0, 0.0, 488.0, 3000.0, 10_000.0] {
            assert!((isa_altitude_m(isa_pressure_pa(h)) - h).abs() < 1e-3);
        }
    }

    /// Fixes at 10 Hz with 20 ms frames arrive every fifth frame; with 100 ms
    /// latency each fix is sent 100 ms after it was taken, describing the vehicle then.
    #[test]
    fn gps_rate_and_latency() {
        let home = Home::new(Geodetic {
            lat_deg: 47.0,
            lon_deg: 8.0,
            alt_m: 400.0,
        })
        .unwrap();
        let spec = GpsSpec {
            noise_horizontal_m: 0.0,
            noise_vertical_m: 0.0,
            noise_velocity_m_s: 0.0,
            latency_s: 0.1,
            ..GpsSpec::default()
        };
        let mut gps = Gps::new(spec, rotorlab_sim::streams::stream(1, "gps"));
        let mut sent = Vec::new();
        for k in 0..50 {
            let t = f64::from(k) * 0.02;
            let p = Vector3::new(t, 0.0, 0.0);
            if let Some(f) = gps.update(t, &p, &Vector3::zeros(), &home) {
                sent.push((t, f));
            }
        }
        assert_eq!(sent.len(), 9, "fixes at 0..0.8 s are sent at 0.1..0.9 s");
        for (t, f) in &sent {
            assert!((t - f.t_s - 0.1).abs() < 1e-9);
            let north = home.ned_from_geodetic(&f.position).x;
            assert!((north - f.t_s).abs() < 1e-6, "{north} {}", f.t_s);
        }
    }
}
