//! Running Python ground-station peers (pymavlink, MAVSDK) against the built
//! `rotorlab serve --mavlink`, shared by the peer tests.
//!
//! The interpreter is `$ROTORLAB_PYTHON` (`.ci/run` makes a virtual environment
//! with the pinned packages and sets it), else `python3`. A machine without the
//! package skips the test with a printed reason; under CI (`$CI` set) a missing
//! package fails it, so a broken install step cannot pass unnoticed.
#![allow(dead_code, clippy::expect_used, clippy::unwrap_used, clippy::panic)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The Python interpreter that can import `module`, or `None` (after printing why
/// the test is skipped). Panics under CI.
pub fn python_with(module: &str) -> Option<String> {
    let py = std::env::var("ROTORLAB_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let ok = Command::new(&py)
        .args(["-c", &format!("import {module}")])
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        return Some(py);
    }
    let why = format!("`{py} -c 'import {module}'` failed");
    assert!(
        std::env::var_os("CI").is_none(),
        "{why}: CI must provide it (.ci/run installs the pinned Python peers)"
    );
    eprintln!("skipped: {why}; install it (see .ci/run) or set ROTORLAB_PYTHON");
    None
}

/// A started peer: the child and its stdout lines.
pub struct Peer {
    pub child: Child,
    pub lines: mpsc::Receiver<String>,
}

impl Peer {
    /// Start `python script args...` in the repository root, stdout read line by line.
    pub fn start(python: &str, script: &str, args: &[&str]) -> Self {
        let mut child = Command::new(python)
            .arg(repo().join("crates/cli/tests/peers").join(script))
            .args(args)
            .current_dir(repo())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start the Python peer");
        let out = child.stdout.take().expect("peer stdout");
        let (tx, lines) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    return;
                }
            }
        });
        Self { child, lines }
    }

    /// The next line starting with `prefix` within `timeout`.
    pub fn line_starting(&self, prefix: &str, timeout: Duration) -> String {
        let end = Instant::now() + timeout;
        loop {
            let left = end.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(l) if l.starts_with(prefix) => return l,
                Ok(l) => eprintln!("peer: {l}"),
                Err(_) => panic!("no `{prefix}` line from the peer in {timeout:?}"),
            }
        }
    }

    /// Wait for the peer to exit (killing it after `timeout`); all its lines.
    pub fn finish(mut self, timeout: Duration) -> (bool, Vec<String>) {
        let end = Instant::now() + timeout;
        let status = loop {
            if let Some(s) = self.child.try_wait().expect("peer status") {
                break Some(s);
            }
            if Instant::now() > end {
                let _ = self.child.kill();
                break None;
            }
            std::thread::sleep(Duration::from_millis(100));
        };
        let lines: Vec<String> = self.lines.try_iter().collect();
        (status.is_some_and(|s| s.success()), lines)
    }
}

/// Start `rotorlab serve SCENARIO --mavlink ADDR extra...` in the repository root.
pub fn serve(scenario: &str, address: &str, extra: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_rotorlab"))
        .args(["serve", scenario, "--mavlink", address])
        .args(extra)
        .current_dir(repo())
        .stdout(Stdio::inherit())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start rotorlab serve")
}

/// Wait for `rotorlab serve` to end (killing it after `timeout`); success and stderr.
pub fn finish_serve(mut child: Child, timeout: Duration) -> (bool, String) {
    let end = Instant::now() + timeout;
    let status = loop {
        if let Some(s) = child.try_wait().expect("serve status") {
            break Some(s);
        }
        if Instant::now() > end {
            let _ = child.kill();
            break None;
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut err);
    }
    (status.is_some_and(|s| s.success()), err)
}

/// A log as columns by name.
pub struct Log {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Log {
    pub fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).expect("read the log");
        let mut lines = text.lines();
        let names: Vec<String> = lines
            .next()
            .expect("header")
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
            .collect();
        Self { names, rows }
    }

    pub fn col(&self, name: &str) -> Vec<f64> {
        let i = self.names.iter().position(|n| n == name).expect("column");
        self.rows.iter().map(|r| r[i]).collect()
    }

    /// Column `name` linearly interpolated at time `t`.
    pub fn at(&self, name: &str, t: f64) -> f64 {
        let ts = self.col("t");
        let v = self.col(name);
        let k = ts.partition_point(|x| *x < t).clamp(1, ts.len() - 1);
        let (t0, t1) = (ts[k - 1], ts[k]);
        let w = if t1 > t0 {
            ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        v[k - 1] + w * (v[k] - v[k - 1])
    }
}
