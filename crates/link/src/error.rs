//! The link's errors: one enum, each variant one line of text with its data.

/// What can go wrong on a link.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// A socket operation failed (bind, receive, send, timeout setting).
    #[error("{what}: {message}")]
    Io {
        /// The operation and its address.
        what: String,
        /// The operating system's message.
        message: String,
    },
    /// The vehicle cannot be driven by servo PWM as configured.
    #[error("motor map: {0}")]
    MotorMap(String),
    /// The PX4 simulator link cannot run as configured (frame period, rates, noise,
    /// actuator map).
    #[error("PX4 link: {0}")]
    Px4(String),
    /// A home position outside the range of the local tangent approximation.
    #[error("home: {0}")]
    Home(String),
    /// A state to send has a non-finite number (the JSON reply must be finite).
    #[error("state to send has a non-finite {field} at t = {t} s")]
    NonFinite {
        /// Model time \[s\].
        t: f64,
        /// The reply field.
        field: &'static str,
    },
    /// JSON encoding failed.
    #[error("JSON encoding: {0}")]
    Json(String),
    /// The simulation failed (divergence, controller construction).
    #[error(transparent)]
    Sim(#[from] rotorlab_sim::SimError),
}

impl LinkError {
    /// An [`LinkError::Io`] for operation `what`.
    pub(crate) fn io(what: impl Into<String>, e: &std::io::Error) -> Self {
        Self::Io {
            what: what.into(),
            message: e.to_string(),
        }
    }
}
