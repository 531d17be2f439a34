//! The servo packet ArduPilot's SITL sends to a JSON physics backend.
//!
//! Layout (`libraries/SITL/SIM_JSON.h`, `servo_packet_16` / `servo_packet_32`;
//! `libraries/SITL/examples/JSON/readme.md`), little-endian, no padding:
//!
//! | offset | type | field |
//! |---|---|---|
//! | 0 | `u16` | magic: 18458 (16 channels) or 29569 (32 channels, `SERVO_32_ENABLE = 1`) |
//! | 2 | `u16` | frame_rate \[Hz\]: the physics time step the autopilot asks for (`SIM_RATE_HZ`) |
//! | 4 | `u32` | frame_count: +1 per frame, 0 after the autopilot restarts |
//! | 8 | `u16 × 16` or `u16 × 32` | PWM per servo output \[µs\] (SERVO1 first) |
//!
//! so a packet is exactly 40 or 72 bytes. Anything else (wrong magic, truncated,
//! oversized, a frame rate of 0) is refused with a [`PacketError`]; [`parse`] never
//! panics on any input.

/// Magic of the 16-channel packet (`SIM_JSON.h`).
pub const MAGIC_16: u16 = 18458;
/// Magic of the 32-channel packet (`SIM_JSON.h`, `SERVO_32_ENABLE = 1`).
pub const MAGIC_32: u16 = 29569;
/// Header bytes before the PWM values.
pub const HEADER_LEN: usize = 8;
/// Size of the 16-channel packet \[bytes\].
pub const LEN_16: usize = HEADER_LEN + 2 * 16;
/// Size of the 32-channel packet \[bytes\].
pub const LEN_32: usize = HEADER_LEN + 2 * 32;

/// One decoded servo packet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ServoPacket {
    /// Physics rate the autopilot asks for \[Hz\] (never 0).
    pub frame_rate_hz: u16,
    /// Frame counter.
    pub frame_count: u32,
    /// Number of channels carried: 16 or 32.
    pub channels: usize,
    /// PWM per servo output \[µs\]; entries at `channels..` are 0.
    pub pwm_us: [u16; 32],
}

/// Why a datagram is not a servo packet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum PacketError {
    /// Too short to hold the magic.
    #[error("datagram of {len} bytes is too short for a servo packet")]
    TooShort {
        /// Bytes received.
        len: usize,
    },
    /// The magic is neither 18458 nor 29569.
    #[error("magic {magic} is not a servo packet's (18458 or 29569)")]
    WrongMagic {
        /// The first two bytes, little-endian.
        magic: u16,
    },
    /// The size does not match the magic (truncated or oversized).
    #[error("servo packet with magic {magic} has {len} bytes, expected {expected}")]
    WrongLength {
        /// The magic.
        magic: u16,
        /// Bytes received.
        len: usize,
        /// Bytes the magic implies.
        expected: usize,
    },
    /// A frame rate of 0 Hz gives no time step.
    #[error("servo packet frame rate is 0 Hz")]
    ZeroFrameRate,
}

fn u16_at(b: &[u8], i: usize) -> u16 {
    match b.get(i..i + 2) {
        Some(&[lo, hi]) => u16::from_le_bytes([lo, hi]),
        _ => 0,
    }
}

/// Decode one datagram (`SIM_JSON.h` layout; see the module docs).
///
/// # Errors
/// [`PacketError`] for anything that is not exactly a 16- or 32-channel packet.
pub fn parse(b: &[u8]) -> Result<ServoPacket, PacketError> {
    if b.len() < 2 {
        return Err(PacketError::TooShort { len: b.len() });
    }
    let magic = u16_at(b, 0);
    let (channels, expected) = match magic {
        MAGIC_16 => (16, LEN_16),
        MAGIC_32 => (32, LEN_32),
        _ => return Err(PacketError::WrongMagic { magic }),
    };
    if b.len() != expected {
        return Err(PacketError::WrongLength {
            magic,
            len: b.len(),
            expected,
        });
    }
    let frame_rate_hz = u16_at(b, 2);
    if frame_rate_hz == 0 {
        return Err(PacketError::ZeroFrameRate);
    }
    let frame_count = match b.get(4..8) {
        Some(&[a, b1, c, d]) => u32::from_le_bytes([a, b1, c, d]),
        _ => 0,
    };
    let mut pwm_us = [0u16; 32];
    for (i, p) in pwm_us.iter_mut().take(channels).enumerate() {
        *p = u16_at(b, HEADER_LEN + 2 * i);
    }
    Ok(ServoPacket {
        frame_rate_hz,
        frame_count,
        channels,
        pwm_us,
    })
}

impl ServoPacket {
    /// A 16-channel packet (for peers and tests); `pwm_us` beyond 16 entries is ignored.
    #[must_use]
    pub fn new16(frame_rate_hz: u16, frame_count: u32, pwm_us: &[u16]) -> Self {
        let mut p = [0u16; 32];
        for (d, s) in p.iter_mut().take(16).zip(pwm_us) {
            *d = *s;
        }
        Self {
            frame_rate_hz,
            frame_count,
            channels: 16,
            pwm_us: p,
        }
    }

    /// The packet's bytes, as ArduPilot sends them (the inverse of [`parse`]; a
    /// `channels` other than 32 is written as 16).
    #[must_use]
    pub fn to_bytes(&self) -> Vec<u8> {
        let (magic, n) = if self.channels == 32 {
            (MAGIC_32, 32)
        } else {
            (MAGIC_16, 16)
        };
        let mut b = Vec::with_capacity(HEADER_LEN + 2 * n);
        b.extend_from_slice(&magic.to_le_bytes());
        b.extend_from_slice(&self.frame_rate_hz.to_le_bytes());
        b.extend_from_slice(&self.frame_count.to_le_bytes());
        for p in self.pwm_us.iter().take(n) {
            b.extend_from_slice(&p.to_le_bytes());
        }
        b
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// Both sizes round-trip; the fields sit at the documented offsets
    /// (frame_count 0x01020304 little-endian at bytes 4..8).
    #[test]
    fn round_trip_both_sizes() {
        let p = ServoPacket::new16(1200, 0x0102_0304, &[1000, 1500, 2000, 1100]);
        let b = p.to_bytes();
        assert_eq!(b.len(), 40);
        assert_eq!(&b[0..2], &18458u16.to_le_bytes());
        assert_eq!(&b[4..8], &[4, 3, 2, 1]);
        assert_eq!(parse(&b).unwrap(), p);
        let mut q = p;
        q.channels = 32;
        q.pwm_us[31] = 1999;
        let b = q.to_bytes();
        assert_eq!(b.len(), 72);
        assert_eq!(parse(&b).unwrap(), q);
    }

    /// Every malformed shape is refused with its reason: empty, one byte, a wrong
    /// magic, each truncation and an oversize of both variants, a zero frame rate.
    #[test]
    fn malformed_datagrams_are_refused() {
        assert_eq!(parse(&[]), Err(PacketError::TooShort { len: 0 }));
        assert_eq!(parse(&[0x1a]), Err(PacketError::TooShort { len: 1 }));
        assert_eq!(
            parse(&[0, 0, 1, 0]),
            Err(PacketError::WrongMagic { magic: 0 })
        );
        for full in [
            ServoPacket::new16(400, 7, &[1500; 16]).to_bytes(),
            ServoPacket {
                channels: 32,
                ..ServoPacket::new16(400, 7, &[1500; 16])
            }
            .to_bytes(),
        ] {
            for cut in 2..full.len() {
                assert!(matches!(
                    parse(&full[..cut]),
                    Err(PacketError::WrongLength { .. })
                ));
            }
            let mut long = full.clone();
            long.push(0);
            assert!(matches!(parse(&long), Err(PacketError::WrongLength { .. })));
        }
        let zero = ServoPacket::new16(0, 1, &[1500; 4]).to_bytes();
        assert_eq!(parse(&zero), Err(PacketError::ZeroFrameRate));
    }

    /// A deterministic sweep of pseudo-random datagrams of every length up to 100
    /// bytes (both magics forced in half of them): no panic, and whatever parses has a
    /// valid size.
    #[test]
    fn arbitrary_bytes_never_panic() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for i in 0..20_000usize {
            let len = i % 101;
            let mut b: Vec<u8> = (0..len)
                .map(|_| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    (x & 0xff) as u8
                })
                .collect();
            if len >= 2 && i % 2 == 0 {
                let m = if i % 4 == 0 { MAGIC_16 } else { MAGIC_32 };
                b[..2].copy_from_slice(&m.to_le_bytes());
            }
            if let Ok(p) = parse(&b) {
                assert!(matches!((p.channels, len), (16, 40) | (32, 72)));
                assert!(p.frame_rate_hz > 0);
            }
        }
    }
}
