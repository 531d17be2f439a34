//! ArduPilot SITL JSON servo packet (`rotorlab_link::ardupilot_json::parse`, UDP
//! datagrams from the autopilot): arbitrary bytes must give a packet of exactly 40 or
//! 72 bytes with a non-zero frame rate, or an error — never a panic; a parsed packet
//! must encode back to the same bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotorlab_link::ardupilot_json::parse;

fuzz_target!(|data: &[u8]| {
    match parse(data) {
        Ok(p) => {
            assert!(matches!((p.channels, data.len()), (16, 40) | (32, 72)));
            assert!(p.frame_rate_hz > 0);
            assert_eq!(p.to_bytes(), data);
        }
        Err(e) => {
            assert!(!e.to_string().contains('\n'));
        }
    }
});
