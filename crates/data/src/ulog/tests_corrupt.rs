//! Hand-built logs: nested formats, text, padding, appended data, and malformed or
//! cut-off input (errors name the byte offset and message type; nothing panics).

use proptest::prelude::*;

use super::*;

fn msg(t: u8, body: &[u8]) -> Vec<u8> {
    let mut m = (body.len() as u16).to_le_bytes().to_vec();
    m.push(t);
    m.extend(body);
    m
}

fn header() -> Vec<u8> {
    let mut h = MAGIC.to_vec();
    h.push(1);
    h.extend(1_000u64.to_le_bytes());
    h
}

fn flags(incompat0: u8, appended: u64) -> Vec<u8> {
    let mut b = vec![0u8; 8];
    b.push(incompat0);
    b.extend([0u8; 7]);
    b.extend(appended.to_le_bytes());
    b.extend([0u8; 16]);
    msg(b'B', &b)
}

fn add(multi_id: u8, msg_id: u16, name: &str) -> Vec<u8> {
    let mut b = vec![multi_id];
    b.extend(msg_id.to_le_bytes());
    b.extend(name.as_bytes());
    msg(b'A', &b)
}

fn data(msg_id: u16, payload: &[u8]) -> Vec<u8> {
    let mut b = msg_id.to_le_bytes().to_vec();
    b.extend(payload);
    msg(b'D', &b)
}

/// `esc_status` with a nested array, a text field and padding, and one message.
fn nested_log() -> Vec<u8> {
    let mut f = header();
    f.extend(flags(0, 0));
    f.extend(msg(b'F', b"esc_report:int32_t rpm;float temperature;"));
    f.extend(msg(b'F', b"esc_status:uint64_t timestamp;uint8_t count;uint8_t[3] _padding0;esc_report[2] esc;char[6] label;uint8_t[2] _padding1;"));
    f.extend(add(0, 3, "esc_status"));
    let mut p = 2_000u64.to_le_bytes().to_vec();
    p.extend([2, 0, 0, 0]);
    for (rpm, temp) in [(1200i32, 35.5f32), (-1300, 36.25)] {
        p.extend(rpm.to_le_bytes());
        p.extend(temp.to_le_bytes());
    }
    p.extend(b"left\0\0");
    f.extend(data(3, &p));
    f
}

#[test]
fn nested_arrays_text_and_padding() {
    let log = Ulog::from_bytes(&nested_log()).unwrap();
    assert!(log.warnings().is_empty(), "{:?}", log.warnings());
    let t = log.table("esc_status", 0).unwrap();
    let want = [
        "t_s",
        "count",
        "esc[0].rpm",
        "esc[0].temperature",
        "esc[1].rpm",
        "esc[1].temperature",
    ];
    assert_eq!(t.columns(), want);
    assert_eq!(
        t.row(0),
        Some(&[0.002, 2.0, 1200.0, 35.5, -1300.0, 36.25][..])
    );
    assert_eq!(log.text_field("esc_status", 0, "label").unwrap(), ["left"]);
    let topic = log.topic("esc_status", 0).unwrap();
    assert_eq!(
        topic.fields.last().map(|f| f.type_name.as_str()),
        Some("char[6]")
    );
    // 8 + 1 + 3 + 2 × 8 + 6 + 2 bytes; the message carried 34 (no trailing padding).
    assert_eq!(topic.message_size, 36);
    assert!(log.text_field("esc_status", 0, "count").is_err());
    assert!(log.table("esc_status", 1).is_err());
}

#[test]
fn appended_data_is_read_after_the_main_data() {
    let mut f = header();
    let flag_at = f.len();
    f.extend(flags(1, 0));
    f.extend(msg(b'F', b"t:uint64_t timestamp;float x;"));
    f.extend(add(0, 0, "t"));
    f.extend(data(
        0,
        &[&5_000u64.to_le_bytes()[..], &1.5f32.to_le_bytes()].concat(),
    ));
    // The main data ends with a message cut by the appended offset (PX4 leaves the
    // rest of its buffer); the appended data follows.
    let offset = f.len() as u64 + 4;
    f.extend(data(0, &[0u8; 12]));
    f.truncate(offset as usize);
    f.extend(data(
        0,
        &[&6_000u64.to_le_bytes()[..], &2.5f32.to_le_bytes()].concat(),
    ));
    f[flag_at + 3 + 16..flag_at + 3 + 24].copy_from_slice(&offset.to_le_bytes());
    let log = Ulog::from_bytes(&f).unwrap();
    assert_eq!(log.table("t", 0).unwrap().column("x"), Some(vec![1.5, 2.5]));
    assert_eq!(log.flag_bits().map(|b| b.appended_offsets[0]), Some(offset));
    assert_eq!(log.warnings().len(), 1, "{:?}", log.warnings());
    assert!(log.warnings()[0].contains("crosses the start of appended data"));
}

fn error_of(bytes: &[u8]) -> String {
    Ulog::from_bytes(bytes).unwrap_err().to_string()
}

#[test]
fn malformed_input_is_a_one_line_error_with_offset_and_type() {
    assert_eq!(
        error_of(b""),
        "ulog: byte 0: file header: file is 0 bytes, shorter than the 16-byte header"
    );
    assert_eq!(
        error_of(b"PK\x03\x04 this is a zip file"),
        "ulog: byte 0: file header: not a ULog file (the first 7 bytes are not `ULog` 01 12 35)"
    );
    let mut f = header();
    f.extend(flags(2, 0));
    assert!(
        error_of(&f)
            .starts_with("ulog: byte 16: message 'B' (flag bits): unknown incompatible flags")
    );

    let mut f = header();
    f.extend(msg(b'F', b"t:uint64_t timestamp;float x;"));
    f.extend(add(0, 0, "t"));
    let at = f.len();
    f.extend(data(1, &[0; 12]));
    assert_eq!(
        error_of(&f),
        format!(
            "ulog: byte {at}: message 'D' (data): data for message id 1, which no subscription added"
        )
    );
    f.truncate(at);
    f.extend(data(0, &[0; 9]));
    assert_eq!(
        error_of(&f),
        format!(
            "ulog: byte {at}: message 'D' (data): data of `t` (multi_id 0) is 9 bytes, expected 12..=12"
        )
    );

    let mut f = header();
    f.extend(msg(b'F', b"t:uint64_t timestamp;nope x;"));
    let at = f.len();
    f.extend(add(0, 0, "t"));
    assert_eq!(
        error_of(&f),
        format!("ulog: byte {at}: message 'A' (add subscription): type `nope` has no format")
    );

    let mut f = header();
    f.extend(msg(b'F', b"t:uint64_t timestamp;float[x] x;"));
    assert!(error_of(&f).starts_with(
        "ulog: byte 16: message 'F' (format): format `t`: field `x`: bad array length"
    ));
    let mut f = header();
    f.extend(msg(b'I', &[200, b'a']));
    assert_eq!(
        error_of(&f),
        "ulog: byte 16: message 'I' (info): key runs past the end of the message"
    );
    let mut f = header();
    f.extend(msg(b'S', &[1, 2, 3, 4, 5, 6, 7, 8]));
    assert!(error_of(&f).contains("message 'S' (sync): sync bytes are not"));
    let named = Ulog::from_bytes_named("a\nb.ulg", b"")
        .unwrap_err()
        .to_string();
    assert!(named.starts_with("a\\nb.ulg: byte 0:"), "{named}");
}

#[test]
fn unknown_types_are_skipped_and_a_cut_end_is_a_warning() {
    let mut f = nested_log();
    f.extend(msg(b'Z', &[1, 2, 3]));
    let complete = f.len();
    f.extend(msg(b'L', b"6\x10\x27\0\0\0\0\0\0cut here"));
    f.truncate(f.len() - 4);
    let log = Ulog::from_bytes(&f).unwrap();
    assert_eq!(log.table("esc_status", 0).unwrap().n_rows(), 1);
    assert_eq!(
        log.warnings(),
        [
            format!(
                "byte {}: unknown message 0x5a of 3 bytes skipped",
                complete - 6
            ),
            format!(
                "byte {complete}: message 'L' (logged string) cut off: 13 of 17 bytes present (the log ends inside it); the messages before it are kept"
            ),
        ]
    );
    let mut zeros = f[..complete].to_vec();
    zeros.extend([0u8; 4096]);
    let log = Ulog::from_bytes(&zeros).unwrap();
    assert_eq!(
        log.warnings()[1],
        format!("byte {complete}: the rest of the log (4096 bytes) is zeros; ignored")
    );
    let log = Ulog::from_bytes(&f[..complete + 2]).unwrap();
    assert_eq!(
        log.warnings()[1],
        format!(
            "byte {complete}: the log ends inside a message header (2 bytes); the messages before it are kept"
        )
    );
}

/// A small valid log from the writer, for the mutation property.
fn small_log() -> Vec<u8> {
    let mut w = UlogWriter::new(1_000);
    w.info("sys_name", UlogValue::Text("PX4".into())).unwrap();
    w.parameter("MC_ROLLRATE_P", UlogValue::Float(0.15))
        .unwrap();
    let id = w
        .add_topic(
            TopicDef::parse("rates:uint64_t timestamp;float[3] xyz;bool reset;").unwrap(),
            0,
        )
        .unwrap();
    for i in 0..4u32 {
        w.push(
            id,
            1_000 + u64::from(i) * 10,
            &[f64::from(i), -1.0, 0.5, 1.0],
        )
        .unwrap();
    }
    w.log_message(LogLevel::Info, None, 1_010, "hello").unwrap();
    let mut b = w.to_bytes().unwrap();
    // Then the nested log's messages after its header (16 bytes) and flag bits (43).
    b.extend(&nested_log()[16 + 43..]);
    b
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Random byte changes, cuts and insertions in a valid log never panic; an
    /// error is one line naming a byte offset, and every topic still reads as a table.
    #[test]
    fn mutated_logs_never_panic(
        edits in proptest::collection::vec((any::<usize>(), any::<u8>(), 0u8..3), 1..8),
        cut in any::<usize>(),
    ) {
        let mut b = small_log();
        for (at, byte, kind) in edits {
            let i = at % b.len();
            match kind {
                0 => b[i] = byte,
                1 => b.insert(i, byte),
                _ => { b.remove(i); }
            }
        }
        b.truncate(cut % (b.len() + 1));
        match Ulog::from_bytes(&b) {
            Ok(log) => {
                for t in log.topics() {
                    let table = log.table(&t.name, t.multi_id);
                    let ok = table.is_ok() || matches!(table, Err(crate::DataError::DuplicateColumn { .. }));
                    prop_assert!(ok, "{:?}", t);
                }
                prop_assert!(log.warnings().iter().all(|w| !w.contains('\n')));
            }
            Err(e) => {
                let m = e.to_string();
                prop_assert!(!m.chars().any(char::is_control), "{m:?}");
                prop_assert!(m.starts_with("ulog: byte "), "{m}");
            }
        }
    }
}

/// The fuzz seeds (`fuzz/seeds/ulog_reader/`) are valid logs: they read without a
/// warning, and the hand-made one holds one message of every type (values as
/// written by the script that made it, and as pyulog's `ulog_info` lists them).
#[test]
fn fuzz_seeds_read_cleanly() {
    let dir =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds/ulog_reader");
    let log = Ulog::read(&dir.join("writer-four-topics.ulg")).unwrap();
    assert!(log.warnings().is_empty(), "{:?}", log.warnings());
    assert_eq!(log.topics().len(), 4);
    let log = Ulog::read(&dir.join("nested-every-message.ulg")).unwrap();
    assert!(log.warnings().is_empty(), "{:?}", log.warnings());
    assert_eq!(log.info_text("sys_name"), Some("PX4"));
    assert_eq!(
        log.multi_info()["boot_console_output"],
        [UlogValue::Text("boot done!".into())]
    );
    let q = &log.default_parameters()[0];
    assert_eq!(
        (q.name.as_str(), q.system_default, q.config_default),
        ("SYS_AUTOSTART", true, true)
    );
    assert_eq!(log.parameter("MC_ROLLRATE_P"), Some(f64::from(0.15f32)));
    let c = &log.changed_parameters()[0];
    assert_eq!(
        (c.timestamp_us, c.value.as_f64()),
        (2_000, Some(f64::from(0.2f32)))
    );
    assert_eq!(
        log.dropouts(),
        [Dropout {
            timestamp_us: 2_000,
            duration_ms: 30
        }]
    );
    assert_eq!(log.sync_count(), 1);
    let m = log.messages();
    assert_eq!(
        (m[0].level, m[0].tag, m[0].text.as_str()),
        (LogLevel::Info, None, "[commander] Takeoff detected")
    );
    assert_eq!(
        (m[1].level, m[1].tag, m[1].timestamp_us),
        (LogLevel::Warning, Some(7), 2_100)
    );
    assert_eq!(
        log.table("esc_status", 0).unwrap().row(0).unwrap()[2],
        1200.0
    );
}
