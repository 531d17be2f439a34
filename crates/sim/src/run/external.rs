//! Stepping with a reference decided outside the scenario: a vehicle endpoint's
//! flight modes (take-off, hold, offboard setpoints, return, land) choose the
//! reference every step, the scenario's controller flies it.
//!
//! The scenario's schedule and its position-data failsafe are then not used: the
//! reference given is the one flown and the one logged. Injections still add to the
//! controller's command.

use rotorlab_control::{Controller, Reference, RotorCommand};
use rotorlab_vehicle::Plant;

use super::{Simulation, StepRecord};
use crate::error::SimError;

impl<P: Plant> Simulation<'_, P> {
    /// One physics step with the scenario's controller flying `reference` (not the
    /// schedule's).
    ///
    /// # Errors
    /// As [`Simulation::advance`].
    pub fn advance_with_reference(
        &mut self,
        reference: &Reference,
    ) -> Result<StepRecord, SimError> {
        self.ensure_pending();
        let Some(p) = self.pending.as_mut() else {
            return Err(self.no_pending());
        };
        p.reference = *reference;
        let meas = p.meas;
        let source = &self.scenario.source_name;
        let mut cmd =
            self.controller
                .update(&meas, reference)
                .map_err(|e| SimError::Controller {
                    source_name: source.clone(),
                    message: format!("t = {} s: {e}", meas.t),
                })?;
        if !self.scenario.injections.is_empty() {
            self.inject(&mut cmd);
        }
        self.step_with(&cmd)
    }

    /// One physics step with the rotors stopped (a disarmed vehicle), logging
    /// `reference`; the controller is not consulted.
    ///
    /// # Errors
    /// As [`Simulation::step_with`].
    pub fn step_idle(&mut self, reference: &Reference) -> Result<StepRecord, SimError> {
        self.ensure_pending();
        if let Some(p) = self.pending.as_mut() {
            p.reference = *reference;
        }
        let n = self.plant.n_inputs();
        self.step_with(&RotorCommand::zeros(n))
    }

    /// Replace the controller (new gains from a ground station); the new one starts
    /// in its initial state.
    pub fn replace_controller(&mut self, controller: Box<dyn Controller>) {
        self.controller = controller;
    }

    /// Back to the controller's initial state (integrators, filters) — at arming.
    pub fn reset_controller(&mut self) {
        self.controller.reset();
    }
}
