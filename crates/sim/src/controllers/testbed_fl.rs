//! `kind = "testbed_feedback_linearisation"`: seed 002's feedback linearisation of the
//! attitude on its 3-DOF gimbal testbed (`002_a62f4c029c233bfd.txt` §4.2, eq. 4.7–4.9,
//! with the testbed's Euler–Lagrange model of §3.3.2 as derived again in
//! docs/testbed.md), at the attitude setpoint level.
//!
//! With `q = (φ, θ, ψ)` the gimbal angles and the testbed model
//! `M(q) q̈ + c(q, q̇) = W_Cᵀ τ − b ⊙ q̇`, the law asks each axis for the double pole
//! at −λ (seed 002 §4.2: `v = −2λ q̇ − λ² (q − q_sp)`) and inverts the whole model:
//!
//! `τ = W_C⁻ᵀ (M(q) v + c(q, q̇) + b ⊙ q̇)`,
//!
//! allocated with the hover thrust (translation is locked, so the collective only
//! sets the rotor speeds' operating point). The thesis's printed eq. 4.7–4.9 carry the
//! typos of eq. 3.23–3.27; this inverts the corrected model.
//!
//! ```toml
//! [controller]
//! kind = "testbed_feedback_linearisation"
//! lambda_roll = 13.0     # rad/s; defaults: the fourth column of seed 002 Table 4.2
//! lambda_pitch = 3.5
//! lambda_yaw = 10.0
//! ```

use std::sync::Arc;

use nalgebra::Vector3;
use rotorlab_control::{
    Allocator, ControlError, Controller, Level, Measurement, Reference, RotorCommand, Telemetry,
};
use rotorlab_vehicle::GimbalTestbed;
use rotorlab_vehicle::testbed::PartInertias;
use rotorlab_vehicle::testbed::dynamics::jacobians;
use serde::Deserialize;

use super::{ControllerConfig, ControllerContext, ControllerKind, deserialize_table};
use crate::scenario::mixer_config;

/// The registry entry.
#[derive(Debug, Clone, Copy)]
pub struct TestbedFlKind;

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct TestbedFlFile {
    lambda_roll: f64,
    lambda_pitch: f64,
    lambda_yaw: f64,
}

impl Default for TestbedFlFile {
    fn default() -> Self {
        Self {
            lambda_roll: 13.0,
            lambda_pitch: 3.5,
            lambda_yaw: 10.0,
        }
    }
}

/// A validated configuration: the testbed model, the gains and the allocation.
#[derive(Debug, Clone)]
pub struct TestbedFlConfig {
    inertias: PartInertias,
    friction: Vector3<f64>,
    lambda: Vector3<f64>,
    mixer: rotorlab_control::MixerConfig,
    hover_thrust_n: f64,
}

/// The controller (module documentation).
#[derive(Debug, Clone)]
pub struct TestbedFl {
    c: TestbedFlConfig,
    allocator: Allocator,
    last: Telemetry,
}

impl ControllerConfig for TestbedFlConfig {
    fn kind(&self) -> &'static str {
        "testbed_feedback_linearisation"
    }

    fn build(&self, _dt_s: f64) -> Result<Box<dyn Controller>, ControlError> {
        Ok(Box::new(TestbedFl {
            c: self.clone(),
            allocator: Allocator::new(&self.mixer)?,
            last: Telemetry::unavailable(0.0),
        }))
    }

    fn levels(&self) -> &'static [Level] {
        &[Level::Attitude]
    }
}

impl Controller for TestbedFl {
    fn update(
        &mut self,
        meas: &Measurement,
        reference: &Reference,
    ) -> Result<RotorCommand, ControlError> {
        let Reference::Attitude(sp) = reference else {
            return Err(ControlError::UnsupportedLevel {
                controller: "testbed_feedback_linearisation",
                level: reference.level().as_str(),
            });
        };
        let (phi, theta, psi) = rotorlab_vehicle::frames::euler_zyx_from_quat(&meas.q_ned_from_frd);
        let q = Vector3::new(phi, theta, psi);
        let w_c = jacobians(phi, theta).w[2];
        // q̇ = W_C⁻¹ ω (singular only at θ = ±90°, where the gimbal locks).
        let q_dot = w_c
            .try_inverse()
            .map_or(Vector3::zeros(), |inv| inv * meas.w_frd);
        let err = Vector3::new(
            phi - sp.roll,
            theta - sp.pitch,
            rotorlab_vehicle::frames::wrap_pi(psi - sp.yaw),
        );
        let l = self.c.lambda;
        let v = Vector3::new(
            -2.0 * l.x * q_dot.x - l.x * l.x * err.x,
            -2.0 * l.y * q_dot.y - l.y * l.y * err.y,
            -2.0 * l.z * q_dot.z - l.z * l.z * err.z,
        );
        let q_gen = self.c.inertias.mass_matrix(&q) * v
            + self.c.inertias.coriolis(&q, &q_dot)
            + self.c.friction.component_mul(&q_dot);
        let tau = w_c
            .transpose()
            .try_inverse()
            .map_or(Vector3::zeros(), |inv| inv * q_gen);
        let a = self
            .allocator
            .allocate([self.c.hover_thrust_n, tau.x, tau.y, tau.z]);
        self.last = Telemetry::unavailable(meas.t);
        self.last.roll_sp = sp.roll;
        self.last.pitch_sp = sp.pitch;
        self.last.yaw_sp = sp.yaw;
        self.last.thrust_sp = self.c.hover_thrust_n;
        self.last.torque_sp_frd = tau;
        self.last.wrench_allocated = a.wrench;
        Ok(RotorCommand {
            omega_rad_s: a.omega_rad_s,
            n: self.c.mixer.n,
        })
    }

    fn accepts(&self, level: Level) -> bool {
        level == Level::Attitude
    }

    fn telemetry(&self) -> Telemetry {
        self.last
    }

    fn reset(&mut self) {
        self.last = Telemetry::unavailable(0.0);
    }
}

impl ControllerKind for TestbedFlKind {
    fn name(&self) -> &'static str {
        "testbed_feedback_linearisation"
    }

    fn configure(
        &self,
        ctx: &ControllerContext<'_>,
        table: &toml::Table,
    ) -> Result<Arc<dyn ControllerConfig>, Vec<String>> {
        let f: TestbedFlFile =
            deserialize_table("controller", table.clone()).map_err(|e| vec![e])?;
        let Some(t): Option<&GimbalTestbed> = ctx.testbed else {
            return Err(vec![
                "controller.kind: `testbed_feedback_linearisation` inverts the gimbal testbed's model; fly it on a testbed (e.g. iris-plus-testbed), or use `feedback_linearisation` on a free vehicle".into(),
            ]);
        };
        let mut problems = Vec::new();
        for (k, v) in [
            ("lambda_roll", f.lambda_roll),
            ("lambda_pitch", f.lambda_pitch),
            ("lambda_yaw", f.lambda_yaw),
        ] {
            if !(v.is_finite() && v > 0.0) {
                problems.push(format!("controller.{k}: must be > 0 rad/s, got {v}"));
            }
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        let config = TestbedFlConfig {
            inertias: *t.inertias(),
            friction: *t.friction_nm_s_per_rad(),
            lambda: Vector3::new(f.lambda_roll, f.lambda_pitch, f.lambda_yaw),
            mixer: mixer_config(t.vehicle()),
            hover_thrust_n: t.vehicle().mass_kg() * ctx.g_m_s2,
        };
        config
            .build(1e-3)
            .map_err(|e| vec![format!("controller: {e}")])?;
        Ok(Arc::new(config))
    }
}
