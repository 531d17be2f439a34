//! MAVLink's parameter protocol on the endpoint: the flight-mode settings
//! ([`super::params::NAMES`]) then the controller's gains (ids from
//! [`super::params::gain_param_id`]), all as REAL32.
//!
//! A gain changes only while disarmed: the controller is rebuilt from its initial
//! state, which in flight would drop its integrators and filters.
//!
//! PARAM_REQUEST_LIST answers every parameter with its index and the count;
//! PARAM_REQUEST_READ one, by id or by index; PARAM_SET checks the value, applies it
//! (a gain rebuilds the controller, [`super::protocol::Effect::Controller`]) and
//! answers the value now held — the old value when refused, with a STATUSTEXT
//! giving the reason (the protocol has no NACK).

use mavlink::dialects::common::{MavMessage, MavParamType, PARAM_VALUE_DATA};

use super::params::{NAMES, gain_param_id};
use super::protocol::{Effect, Endpoint};

impl Endpoint {
    /// The parameters as `(id, gain key or None, value)`, in index order.
    fn param_list(&self) -> Vec<(String, Option<String>, f64)> {
        let mut out: Vec<(String, Option<String>, f64)> = NAMES
            .iter()
            .filter_map(|n| {
                self.autopilot
                    .params
                    .get(n)
                    .map(|v| ((*n).to_string(), None, v))
            })
            .collect();
        let mut gains: Vec<(String, Option<String>, f64)> = self
            .controller
            .tunables()
            .into_iter()
            .filter_map(|(k, v)| gain_param_id(&k).map(|id| (id, Some(k), v)))
            .collect();
        gains.sort_by(|a, b| a.0.cmp(&b.0));
        out.extend(gains);
        out
    }

    fn param_value(id: &str, value: f64, index: usize, count: usize) -> Effect {
        Effect::send(MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
            param_value: value as f32,
            param_count: u16::try_from(count).unwrap_or(u16::MAX),
            param_index: u16::try_from(index).unwrap_or(u16::MAX),
            param_id: id.into(),
            param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
        }))
    }

    pub(super) fn param_message(&mut self, msg: &MavMessage) -> Vec<Effect> {
        let list = self.param_list();
        let n = list.len();
        match msg {
            MavMessage::PARAM_REQUEST_LIST(_) => list
                .iter()
                .enumerate()
                .map(|(i, (id, _, v))| Self::param_value(id, *v, i, n))
                .collect(),
            MavMessage::PARAM_REQUEST_READ(r) => {
                let id = r.param_id.to_str().unwrap_or("");
                let found = if r.param_index >= 0 {
                    list.get(r.param_index as usize)
                        .map(|x| (r.param_index as usize, x))
                } else {
                    list.iter().enumerate().find(|(_, x)| x.0 == id)
                };
                match found {
                    Some((i, (id, _, v))) => vec![Self::param_value(id, *v, i, n)],
                    None => {
                        self.counters.refused += 1;
                        vec![Effect::text(
                            format!("no parameter {id} (index {})", r.param_index),
                            true,
                        )]
                    }
                }
            }
            MavMessage::PARAM_SET(s) => {
                let id = s.param_id.to_str().unwrap_or("").to_string();
                let value = f64::from(s.param_value);
                let Some((i, (_, key, old))) = list.iter().enumerate().find(|(_, x)| x.0 == id)
                else {
                    self.counters.refused += 1;
                    return vec![Effect::text(format!("no parameter {id}"), true)];
                };
                let result = match key {
                    None => self.autopilot.params.set(&id, value).map(|()| None),
                    // A new controller starts from its initial state (on the ground).
                    Some(_) if self.autopilot.armed() => {
                        Err(format!("{id}: gains change only while disarmed"))
                    }
                    Some(k) => self.controller.with_tunable(k, value).map(Some),
                };
                match result {
                    Ok(new_controller) => {
                        let mut out = Vec::new();
                        if let Some(c) = new_controller {
                            self.controller = c.clone();
                            out.push(Effect::Controller(c));
                        }
                        let now = self.param_list().get(i).map_or(value, |x| x.2);
                        out.push(Self::param_value(&id, now, i, n));
                        out
                    }
                    Err(reason) => {
                        self.counters.refused += 1;
                        vec![
                            Effect::text(&reason, true),
                            Self::param_value(&id, *old, i, n),
                        ]
                    }
                }
            }
            _ => Vec::new(),
        }
    }
}
