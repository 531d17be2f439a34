//! ULog reader (`rotorlab_data::ulog::Ulog::from_bytes_named`, flight logs): arbitrary
//! bytes must give a log or a one-line error naming the file and a byte offset,
//! never a panic; every topic of a parsed log must turn into a table.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotorlab_data::DataError;
use rotorlab_data::ulog::Ulog;

fuzz_target!(|data: &[u8]| {
    match Ulog::from_bytes_named("fuzz.ulg", data) {
        Ok(log) => {
            for t in log.topics() {
                match log.table(&t.name, t.multi_id) {
                    Ok(table) => assert_eq!(table.n_rows(), t.n_messages),
                    // A format may repeat a field name; the table refuses it.
                    Err(DataError::DuplicateColumn { .. }) => {}
                    Err(e) => panic!("listed topic does not read: {e}"),
                }
            }
            for w in log.warnings() {
                assert!(
                    !w.chars().any(char::is_control),
                    "warning is not one line: {w:?}"
                );
            }
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(
                !msg.chars().any(char::is_control),
                "error is not one line: {msg:?}"
            );
            assert!(
                msg.starts_with("fuzz.ulg: byte "),
                "error does not name the file and offset: {msg:?}"
            );
        }
    }
});
