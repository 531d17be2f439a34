//! The state reply: one JSON object per line, what ArduPilot's `SIM_JSON.cpp` reads.
//!
//! Fields (`libraries/SITL/examples/JSON/readme.md`; key table in
//! `libraries/SITL/SIM_JSON.h`): `timestamp` physics time \[s\] (absolute, not the
//! step; ArduPilot advances its clock by the difference of successive timestamps),
//! `imu.gyro` body rates FRD \[rad/s\], `imu.accel_body` specific force FRD \[m/s²\]
//! (gravity included), `position` NED from home \[m\], `velocity` NED \[m/s\],
//! `quaternion` `[w, x, y, z]` body to NED (used in preference to `attitude`), and
//! optionally `airspeed` \[m/s\] (else ArduPilot takes the ground speed's norm).
//!
//! ArduPilot's reader is not a general JSON parser: it finds each key by substring
//! search and reads the value right after `"key":`, and it parses the text between the
//! last two newlines of its buffer. So the line is written compact (serde_json, no
//! spaces), framed as `\n{...}\n`, with keys that are not substrings of one another,
//! and every number finite (JSON has no NaN; a non-finite value is an error here).

use serde::Serialize;

use crate::LinkError;

/// The `imu` object of the reply.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImuReply {
    /// Body rates FRD \[rad/s\].
    pub gyro: [f64; 3],
    /// Specific force FRD \[m/s²\], gravity included (level at rest: `[0, 0, −g]`).
    pub accel_body: [f64; 3],
}

/// One state reply (`SIM_JSON.h` key table; see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StateReply {
    /// Physics time \[s\].
    pub timestamp: f64,
    /// Gyro and accelerometer.
    pub imu: ImuReply,
    /// Position from home, NED \[m\].
    pub position: [f64; 3],
    /// Velocity, NED \[m/s\].
    pub velocity: [f64; 3],
    /// Attitude `[w, x, y, z]`, body FRD to NED.
    pub quaternion: [f64; 4],
    /// Airspeed \[m/s\] (the norm of the velocity relative to the air), if sent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub airspeed: Option<f64>,
}

impl StateReply {
    /// The first non-finite field, if any.
    fn non_finite(&self) -> Option<&'static str> {
        let fin = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !self.timestamp.is_finite() {
            Some("timestamp")
        } else if !fin(&self.imu.gyro) {
            Some("imu.gyro")
        } else if !fin(&self.imu.accel_body) {
            Some("imu.accel_body")
        } else if !fin(&self.position) {
            Some("position")
        } else if !fin(&self.velocity) {
            Some("velocity")
        } else if !fin(&self.quaternion) {
            Some("quaternion")
        } else if self.airspeed.is_some_and(|a| !a.is_finite()) {
            Some("airspeed")
        } else {
            None
        }
    }

    /// Write the reply into `out` (cleared first) as `\n{json}\n`.
    ///
    /// # Errors
    /// [`LinkError::NonFinite`] naming the first non-finite field (nothing is written);
    /// [`LinkError::Json`] if serialisation fails.
    pub fn encode(&self, out: &mut Vec<u8>) -> Result<(), LinkError> {
        out.clear();
        if let Some(field) = self.non_finite() {
            return Err(LinkError::NonFinite {
                t: self.timestamp,
                field,
            });
        }
        out.push(b'\n');
        serde_json::to_writer(&mut *out, self).map_err(|e| LinkError::Json(e.to_string()))?;
        out.push(b'\n');
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn reply() -> StateReply {
        StateReply {
            timestamp: 2.5,
            imu: ImuReply {
                gyro: [0.01, -0.02, 0.5],
                accel_body: [0.0, 0.0, -9.80665],
            },
            position: [1.0, -2.0, -3.25],
            velocity: [0.1, 0.0, -0.2],
            quaternion: [1.0, 0.0, 0.0, 0.0],
            airspeed: None,
        }
    }

    /// The line is framed by newlines, compact (`"key":value`, no spaces, as
    /// ArduPilot's substring reader needs), and parses back to the same numbers.
    #[test]
    fn encodes_one_compact_line() {
        let mut out = Vec::new();
        reply().encode(&mut out).unwrap();
        let text = std::str::from_utf8(&out).unwrap();
        assert!(text.starts_with("\n{") && text.ends_with("}\n"), "{text}");
        assert_eq!(text.matches('\n').count(), 2);
        assert!(!text.contains(' '), "{text}");
        for key in [
            "\"timestamp\":2.5",
            "\"gyro\":[0.01,-0.02,0.5]",
            "\"accel_body\":[0.0,0.0,-9.80665]",
            "\"position\":[1.0,-2.0,-3.25]",
            "\"quaternion\":[1.0,0.0,0.0,0.0]",
        ] {
            assert!(text.contains(key), "{key} in {text}");
        }
        assert!(!text.contains("airspeed"));
        let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
        assert_eq!(v["velocity"][2].as_f64(), Some(-0.2));
        let with = StateReply {
            airspeed: Some(3.5),
            ..reply()
        };
        with.encode(&mut out).unwrap();
        assert!(
            std::str::from_utf8(&out)
                .unwrap()
                .contains("\"airspeed\":3.5")
        );
    }

    /// A non-finite number is refused with its field and nothing is written.
    #[test]
    fn non_finite_is_refused() {
        let mut out = vec![1, 2, 3];
        let mut r = reply();
        r.imu.accel_body[1] = f64::NAN;
        let e = r.encode(&mut out).unwrap_err().to_string();
        assert!(e.contains("imu.accel_body"), "{e}");
        assert!(out.is_empty());
    }
}
