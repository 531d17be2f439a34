//! The state of the gimbal testbed: three gimbal angles, their rates and the rotor
//! speeds (seed `002_a62f4c029c233bfd.txt` §3.3.2, generalised coordinates of
//! eq. 3.21).

use crate::MAX_ROTORS;

/// Gimbal angles, their rates and rotor speeds.
///
/// `psi_a` is ring A's yaw about the vertical (NED z), `theta_b` ring B's pitch
/// relative to A about A's y axis, `phi_c` the vehicle C's roll relative to B about
/// B's x axis, so `R_ned_from_frd = Rz(ψ) Ry(θ) Rx(φ)`: the three angles are exactly
/// the ZYX Euler angles of C (seed 002 eq. 3.10–3.11).
///
/// Flat layout ([`TestbedState::labels`], [`TestbedState::to_vec`]):
/// `[phi, theta, psi, phi_dot, theta_dot, psi_dot, omega_1 .. omega_N]`
/// = roll, pitch, yaw \[rad\], their rates \[rad/s\], rotor speeds \[rad/s\];
/// the generalised coordinates are ordered `q = (φ, θ, ψ)` everywhere in
/// [`crate::testbed`] (the thesis's i = 1, 2, 3 of eq. 3.22–3.27).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TestbedState {
    /// Roll φ of the vehicle C relative to ring B \[rad\].
    pub phi_c: f64,
    /// Pitch θ of ring B relative to ring A \[rad\].
    pub theta_b: f64,
    /// Yaw ψ of ring A about the vertical \[rad\] (not wrapped).
    pub psi_a: f64,
    /// φ̇ \[rad/s\].
    pub phi_c_dot: f64,
    /// θ̇ \[rad/s\].
    pub theta_b_dot: f64,
    /// ψ̇ \[rad/s\].
    pub psi_a_dot: f64,
    /// Rotor speeds \[rad/s\]; entries beyond the rotor count are 0.
    pub omega_rad_s: [f64; MAX_ROTORS],
}

/// The six gimbal labels of the flat layout: seed 002's φ, θ, ψ (eq. 3.11) and rates.
pub const GIMBAL_LABELS: [&str; 6] = ["phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot"];

impl TestbedState {
    /// Labels of the flat layout for `n_rotors` rotors.
    #[must_use]
    pub fn labels(n_rotors: usize) -> Vec<String> {
        let mut l: Vec<String> = GIMBAL_LABELS.iter().map(|s| (*s).to_string()).collect();
        l.extend((1..=n_rotors).map(|i| format!("omega_{i}")));
        l
    }

    /// Flatten to `6 + n_rotors` numbers in the layout of [`TestbedState::labels`].
    #[must_use]
    pub fn to_vec(&self, n_rotors: usize) -> Vec<f64> {
        let mut v = vec![
            self.phi_c,
            self.theta_b,
            self.psi_a,
            self.phi_c_dot,
            self.theta_b_dot,
            self.psi_a_dot,
        ];
        v.extend_from_slice(&self.omega_rad_s[..n_rotors.min(MAX_ROTORS)]);
        v
    }

    /// Generalised coordinates `q = (φ, θ, ψ)` \[rad\].
    #[must_use]
    pub fn q(&self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.phi_c, self.theta_b, self.psi_a)
    }

    /// Generalised rates `q̇ = (φ̇, θ̇, ψ̇)` \[rad/s\].
    #[must_use]
    pub fn q_dot(&self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.phi_c_dot, self.theta_b_dot, self.psi_a_dot)
    }

    /// Name of the first non-finite entry of the flat layout, if any.
    #[must_use]
    pub fn first_non_finite(&self, n_rotors: usize) -> Option<String> {
        let v = self.to_vec(n_rotors);
        let i = v.iter().position(|x| !x.is_finite())?;
        Self::labels(n_rotors).into_iter().nth(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Layout and labels agree entry by entry, and a NaN is named by its label
    /// (the layout documented on [`TestbedState`]).
    #[test]
    fn layout_and_labels_agree() {
        let mut s = TestbedState {
            phi_c: 1.0,
            theta_b: 2.0,
            psi_a: 3.0,
            phi_c_dot: 4.0,
            theta_b_dot: 5.0,
            psi_a_dot: 6.0,
            ..TestbedState::default()
        };
        s.omega_rad_s[..4].copy_from_slice(&[7.0, 8.0, 9.0, 10.0]);
        let v = s.to_vec(4);
        assert_eq!(v, (1..=10).map(f64::from).collect::<Vec<_>>());
        assert_eq!(TestbedState::labels(4)[9], "omega_4");
        assert_eq!(s.first_non_finite(4), None);
        s.omega_rad_s[2] = f64::NAN;
        assert_eq!(s.first_non_finite(4).as_deref(), Some("omega_3"));
    }
}
