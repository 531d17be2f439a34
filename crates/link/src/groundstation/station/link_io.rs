//! The ground station's side of the MAVLink link: sending, polling (with its own
//! heartbeat and the motion-capture link), waiting, commands with retries,
//! parameters, modes and RC overrides.

use std::time::{Duration, Instant};

use mavlink::MavHeader;
use mavlink::dialects::common::{
    COMMAND_LONG_DATA, HEARTBEAT_DATA, MavAutopilot, MavCmd, MavMessage, MavModeFlag, MavState,
    MavType, PARAM_SET_DATA, RC_CHANNELS_OVERRIDE_DATA,
};
use nalgebra::{UnitQuaternion, Vector3};

use super::{GroundStation, Pose, io};
use crate::LinkError;

impl GroundStation<'_> {
    pub(super) fn send(&self, m: &MavMessage) -> Result<(), LinkError> {
        let h = MavHeader {
            system_id: 255,
            component_id: 190,
            sequence: 0,
        };
        self.conn.send(&h, m).map(|_| ()).map_err(|e| io("send", e))
    }

    /// Read one message (blocking up to the link's own timeout), keep the state,
    /// send our heartbeat once a second; the message.
    pub(super) fn poll(&mut self) -> Result<Option<MavMessage>, LinkError> {
        if self.last_heartbeat.elapsed() > Duration::from_secs(1) {
            self.last_heartbeat = Instant::now();
            self.send(&MavMessage::HEARTBEAT(HEARTBEAT_DATA {
                custom_mode: 0,
                mavtype: MavType::MAV_TYPE_GCS,
                autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
                base_mode: MavModeFlag::empty(),
                system_status: MavState::MAV_STATE_ACTIVE,
                mavlink_version: 3,
            }))?;
        }
        self.poll_mocap();
        let m = match self.conn.try_recv() {
            Ok((_, m)) => m,
            Err(mavlink::error::MessageReadError::Io(e))
                if e.kind() == std::io::ErrorKind::WouldBlock =>
            {
                std::thread::sleep(Duration::from_micros(500));
                return Ok(None);
            }
            Err(_) => return Ok(None),
        };
        match &m {
            MavMessage::HEARTBEAT(h) if h.mavtype != MavType::MAV_TYPE_GCS => {
                self.ardupilot = h.autopilot == MavAutopilot::MAV_AUTOPILOT_ARDUPILOTMEGA;
                self.armed = h
                    .base_mode
                    .contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED);
            }
            MavMessage::ATTITUDE_QUATERNION(a) => {
                self.q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    f64::from(a.q1),
                    f64::from(a.q2),
                    f64::from(a.q3),
                    f64::from(a.q4),
                ));
                self.w_frd = Vector3::new(
                    f64::from(a.rollspeed),
                    f64::from(a.pitchspeed),
                    f64::from(a.yawspeed),
                );
            }
            MavMessage::ATTITUDE(a) => self.att = (f64::from(a.roll), f64::from(a.pitch)),
            MavMessage::LOCAL_POSITION_NED(p) => {
                self.vz = f64::from(p.vz);
                self.pose = Some(Pose {
                    t_s: f64::from(p.time_boot_ms) / 1e3,
                    p_ned: Vector3::new(f64::from(p.x), f64::from(p.y), f64::from(p.z)),
                    q_ned_from_frd: self.q,
                });
            }
            MavMessage::STATUSTEXT(t) => {
                self.texts.push(t.text.to_str().unwrap_or("").to_string());
            }
            _ => {}
        }
        Ok(Some(m))
    }

    /// Take every pose waiting on the motion-capture link.
    pub(super) fn poll_mocap(&mut self) {
        let Some(c) = self.mocap_conn.as_ref() else {
            return;
        };
        while let Ok((_, m)) = c.try_recv() {
            let pose = match m {
                MavMessage::ATT_POS_MOCAP(a) => Some((
                    Vector3::new(f64::from(a.x), f64::from(a.y), f64::from(a.z)),
                    nalgebra::Quaternion::new(
                        f64::from(a.q[0]),
                        f64::from(a.q[1]),
                        f64::from(a.q[2]),
                        f64::from(a.q[3]),
                    ),
                )),
                MavMessage::VISION_POSITION_ESTIMATE(v) => Some((
                    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z)),
                    *UnitQuaternion::from_euler_angles(
                        f64::from(v.roll),
                        f64::from(v.pitch),
                        f64::from(v.yaw),
                    )
                    .quaternion(),
                )),
                _ => None,
            };
            // A pose with a non-finite number or a zero quaternion is no capture at all.
            if let Some((p, q)) = pose
                && p.iter().chain(q.coords.iter()).all(|x| x.is_finite())
                && q.norm() > 1e-6
            {
                self.external = Some((p, UnitQuaternion::from_quaternion(q)));
                self.external_count += 1;
            }
        }
    }

    pub(super) fn wait(
        &mut self,
        what: &str,
        mut done: impl FnMut(&Self, &MavMessage) -> bool,
    ) -> Result<(), LinkError> {
        let end = Instant::now() + Duration::from_secs_f64(self.options.step_timeout_s);
        while Instant::now() < end {
            if let Some(m) = self.poll()?
                && done(self, &m)
            {
                return Ok(());
            }
        }
        Err(io(
            what,
            format!("no answer within {} s", self.options.step_timeout_s),
        ))
    }

    pub(super) fn command(&mut self, cmd: MavCmd, p: [f32; 7]) -> Result<(), LinkError> {
        for _ in 0..5 {
            self.send(&MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
                param1: p[0],
                param2: p[1],
                param3: p[2],
                param4: p[3],
                param5: p[4],
                param6: p[5],
                param7: p[6],
                command: cmd,
                target_system: 1,
                target_component: 1,
                confirmation: 0,
            }))?;
            let end = Instant::now() + Duration::from_secs(1);
            while Instant::now() < end {
                if let Some(MavMessage::COMMAND_ACK(a)) = self.poll()?
                    && a.command == cmd
                {
                    return if a.result == mavlink::dialects::common::MavResult::MAV_RESULT_ACCEPTED
                    {
                        Ok(())
                    } else {
                        let why = self
                            .texts
                            .last()
                            .map_or(String::new(), |t| format!(" ({t})"));
                        Err(io(
                            &format!("{cmd:?}"),
                            format!("refused: {:?}{why}", a.result),
                        ))
                    };
                }
            }
        }
        Err(io(&format!("{cmd:?}"), "never acknowledged"))
    }

    pub(super) fn param(&mut self, id: &str, v: f32) -> Result<(), LinkError> {
        self.send(&MavMessage::PARAM_SET(PARAM_SET_DATA {
            param_value: v,
            target_system: 1,
            target_component: 1,
            param_id: id.into(),
            param_type: mavlink::dialects::common::MavParamType::MAV_PARAM_TYPE_REAL32,
        }))?;
        self.wait(&format!("PARAM_SET {id}"), |_, m| matches!(m, MavMessage::PARAM_VALUE(p) if p.param_id.to_str().unwrap_or("") == id))
    }

    /// Mode by name: PX4 (main, sub) or ArduCopter numbers.
    pub(super) fn set_mode(&mut self, mode: &str) -> Result<(), LinkError> {
        let (main, sub) = match (self.ardupilot, mode) {
            (false, "stabilized") => (7.0, 0.0),
            (false, "rtl") => (4.0, 5.0),
            (false, "hold") => (4.0, 3.0),
            (true, "stabilized") => (0.0, 0.0),
            (true, "guided") => (4.0, 0.0),
            (true, "rtl") => (6.0, 0.0),
            (true, "hold") => (5.0, 0.0),
            _ => return Err(io("mode", format!("no mode {mode}"))),
        };
        self.command(
            MavCmd::MAV_CMD_DO_SET_MODE,
            [1.0, main, sub, 0.0, 0.0, 0.0, 0.0],
        )
    }

    pub(super) fn rc(&self, ch: [u16; 4]) -> Result<(), LinkError> {
        self.send(&MavMessage::RC_CHANNELS_OVERRIDE(
            RC_CHANNELS_OVERRIDE_DATA {
                chan1_raw: ch[0],
                chan2_raw: ch[1],
                chan3_raw: ch[2],
                chan4_raw: ch[3],
                chan5_raw: u16::MAX,
                chan6_raw: u16::MAX,
                chan7_raw: u16::MAX,
                chan8_raw: u16::MAX,
                target_system: 1,
                target_component: 1,
                ..Default::default()
            },
        ))
    }
}
