//! Helpers shared by the integration tests of `rotorlab-sim`, one module per family
//! of tests.
#![allow(dead_code)] // each test binary uses the helpers of its own family only

pub mod frf;
pub mod hover;
pub mod loader;
