//! Write → read: a log written by [`UlogWriter`] reads back with the same info,
//! parameters, topics, values (bit for bit where the value fits its type) and
//! logged strings, in timestamp order.

use super::*;

fn sample_writer() -> UlogWriter {
    let mut w = UlogWriter::new(5_000_000);
    w.info("sys_name", UlogValue::Text("rotorlab".into()))
        .unwrap();
    w.info("ver_hw", UlogValue::Text("ROTORLAB_SIM".into()))
        .unwrap();
    w.info("ver_sw_release", UlogValue::UInt(17_760_256))
        .unwrap();
    w.parameter("MC_ROLLRATE_P", UlogValue::Float(0.15))
        .unwrap();
    w.parameter("SYS_AUTOSTART", UlogValue::Int(4001)).unwrap();
    w
}

#[test]
fn written_log_reads_back_identically() {
    let mut w = sample_writer();
    let av = TopicDef::parse(
        "vehicle_angular_velocity:uint64_t timestamp;uint64_t timestamp_sample;float[3] xyz;",
    )
    .unwrap();
    assert_eq!(
        av.columns(),
        ["timestamp_sample", "xyz[0]", "xyz[1]", "xyz[2]"]
    );
    let av = w.add_topic(av, 0).unwrap();
    let status = TopicDef::new(
        "vehicle_status",
        &[
            ("timestamp", "uint64_t"),
            ("arming_state", "uint8_t"),
            ("failsafe", "bool"),
            ("_padding0", "uint8_t[6]"),
        ],
    )
    .unwrap();
    let status = w.add_topic(status, 0).unwrap();
    let motors = TopicDef::new(
        "actuator_motors",
        &[
            ("timestamp", "uint64_t"),
            ("control", "float[4]"),
            ("reversible", "int16_t"),
        ],
    )
    .unwrap();
    let m0 = w.add_topic(motors.clone(), 0).unwrap();
    let m1 = w.add_topic(motors, 1).unwrap();
    // Rows given out of time order; the file must hold them sorted.
    let rows: Vec<(u64, [f64; 4])> = (0..50u64)
        .rev()
        .map(|i| {
            let t = 5_000_000 + i * 4_000;
            (
                t,
                [
                    t as f64 - 100.0,
                    f64::from(0.01f32) * i as f64,
                    -0.5,
                    1.0 / 1024.0 * i as f64,
                ],
            )
        })
        .collect();
    for (t, v) in &rows {
        // float fields: store what f32 holds, so the read value is bit-equal.
        let v32: Vec<f64> = v
            .iter()
            .enumerate()
            .map(|(j, x)| if j == 0 { *x } else { f64::from(*x as f32) })
            .collect();
        w.push(av, *t, &v32).unwrap();
    }
    w.push(status, 5_100_000, &[1.0, 0.0]).unwrap();
    w.push(status, 5_050_000, &[2.0, 1.0]).unwrap();
    w.push(m0, 5_060_000, &[0.25, 0.5, 0.75, 1.0, -3.0])
        .unwrap();
    w.push(m1, 5_060_000, &[0.0, -0.125, 0.0, 0.0, 7.0])
        .unwrap();
    w.log_message(
        LogLevel::Info,
        None,
        5_050_000,
        "[commander] Armed by internal command",
    )
    .unwrap();
    w.log_message(LogLevel::Warning, Some(7), 5_000_000, "tagged")
        .unwrap();

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rt.ulg");
    w.write(&path).unwrap();
    let log = Ulog::read(&path).unwrap();
    assert!(log.warnings().is_empty(), "{:?}", log.warnings());
    assert_eq!(log.version(), 1);
    assert_eq!(log.start_timestamp_us(), 5_000_000);
    assert_eq!(log.last_timestamp_us(), 5_196_000);
    assert_eq!(log.info_text("sys_name"), Some("rotorlab"));
    assert_eq!(log.info_text("ver_hw"), Some("ROTORLAB_SIM"));
    assert_eq!(
        log.info().get("ver_sw_release"),
        Some(&UlogValue::UInt(17_760_256))
    );
    assert_eq!(log.parameter("MC_ROLLRATE_P"), Some(f64::from(0.15f32)));
    assert_eq!(
        log.parameters().get("SYS_AUTOSTART"),
        Some(&UlogValue::Int(4001))
    );
    assert_eq!(log.topics().len(), 4);

    let t = log.table("vehicle_angular_velocity", 0).unwrap();
    assert_eq!(
        t.columns(),
        ["t_s", "timestamp_sample", "xyz[0]", "xyz[1]", "xyz[2]"]
    );
    assert_eq!(t.n_rows(), 50);
    let stamps = log.timestamps_us("vehicle_angular_velocity", 0).unwrap();
    assert!(
        stamps.windows(2).all(|p| p[0] < p[1]),
        "sorted by timestamp"
    );
    for (k, (ts, v)) in rows.iter().rev().enumerate() {
        let row = t.row(k).unwrap();
        assert_eq!(row[0], *ts as f64 / 1e6);
        assert_eq!(row[1], v[0]);
        for j in 1..4 {
            assert_eq!(
                row[j + 1].to_bits(),
                f64::from(v[j] as f32).to_bits(),
                "row {k} col {j}"
            );
        }
    }
    let s = log.table("vehicle_status", 0).unwrap();
    assert_eq!(s.columns(), ["t_s", "arming_state", "failsafe"]);
    assert_eq!(s.row(0), Some(&[5.05, 2.0, 1.0][..]));
    assert_eq!(s.row(1), Some(&[5.1, 1.0, 0.0][..]));
    assert_eq!(log.topic("vehicle_status", 0).unwrap().message_size, 16);
    let m1 = log.table("actuator_motors", 1).unwrap();
    assert_eq!(m1.row(0), Some(&[5.06, 0.0, -0.125, 0.0, 0.0, 7.0][..]));
    assert_eq!(
        log.table("actuator_motors", 0).unwrap().row(0).unwrap()[5],
        -3.0
    );
    let m = log.messages();
    assert_eq!(m.len(), 2);
    assert_eq!(
        (m[0].level, m[0].tag, m[0].timestamp_us, m[0].text.as_str()),
        (LogLevel::Warning, Some(7), 5_000_000, "tagged")
    );
    assert_eq!(
        (m[1].level, m[1].tag, m[1].timestamp_us),
        (LogLevel::Info, None, 5_050_000)
    );
    assert_eq!(m[1].text, "[commander] Armed by internal command");
}

#[test]
fn writer_refuses_what_it_cannot_write() {
    let e = TopicDef::parse("a:float x;uint64_t timestamp;")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "ulog: topic `a`: the first field must be `uint64_t timestamp`"
    );
    let e = TopicDef::parse("a:uint64_t timestamp;b x;")
        .unwrap_err()
        .to_string();
    assert_eq!(e, "ulog: topic `a`: nested field `x` cannot be written");
    let e = TopicDef::parse("a:uint64_t timestamp;char[4] x;")
        .unwrap_err()
        .to_string();
    assert_eq!(e, "ulog: topic `a`: text field `x` cannot be written");
    assert!(TopicDef::parse("a:uint64_t timestamp;uint8_t[65530] x;").is_err());
    let mut w = sample_writer();
    let def = TopicDef::parse("a:uint64_t timestamp;float x;").unwrap();
    let id = w.add_topic(def.clone(), 0).unwrap();
    assert!(w.add_topic(def, 0).is_err(), "same instance twice");
    let other = TopicDef::parse("a:uint64_t timestamp;double x;").unwrap();
    assert!(w.add_topic(other, 1).is_err(), "same name, other format");
    let e = w.push(id, 1, &[1.0, 2.0]).unwrap_err().to_string();
    assert_eq!(e, "ulog: topic `a` takes 1 values, got 2");
    assert!(w.parameter("X", UlogValue::Int(1 << 40)).is_err());
    assert!(w.parameter("X", UlogValue::Text("no".into())).is_err());
    assert!(w.info("bad key", UlogValue::Int(1)).is_err());
}
