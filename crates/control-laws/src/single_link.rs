//! The control laws as plain functions of the measurements, the gains and the integrator state.
//! Sign convention throughout: e = θ_ref − θ_l (link position feedback), positive torque
//! drives the angles up.

use physics::sliding;

/// What the controller measures and is asked at one sampling instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurement {
    pub theta_ref: f64,
    pub omega_ref: f64,
    pub theta_l: f64,
    pub omega_l: f64,
    pub omega_m: f64,
}

impl Measurement {
    /// Position error e = θ_ref − θ_l.
    pub fn error(&self) -> f64 {
        self.theta_ref - self.theta_l
    }
}

/// A law's answer at one instant: the torque before saturation and the rate of its integrator
/// state (0 for a law without one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    pub torque: f64,
    pub integrand: f64,
    /// ∂torque/∂(integrator state): the sign tells whether integrating pushes the torque up.
    pub integral_gain: f64,
}

/// Nonlinear damping controller (paper 1, eqs. 4–6):
/// τ = K_p e + K_i z − (K_d + K_n Γ(e))·ω_m, Γ(e) = 1 + tanh(−β e²), z' = e.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NonlinearDamping {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    pub kn: f64,
    pub beta: f64,
}

impl NonlinearDamping {
    /// Table 2 of paper 1 (step response).
    pub const TABLE_2: Self = Self { kp: 11.237, ki: 5.503, kd: -0.436, kn: 0.467, beta: -50.553 };
    /// Table 3 of paper 1 (sine response).
    pub const TABLE_3: Self = Self { kp: 10.26, ki: 2.09e-8, kd: -6.02e-2, kn: 8.74e-2, beta: -299.92 };

    /// The damping modulation Γ(e) = 1 + tanh(−β e²): 1 at e = 0, towards 2 (β < 0) or 0 (β > 0).
    pub fn gamma(&self, e: f64) -> f64 {
        1.0 + libm::tanh(-self.beta * e * e)
    }

    pub fn command(&self, m: &Measurement, z: f64) -> Command {
        let e = m.error();
        let damping = self.kd + self.kn * self.gamma(e);
        Command { torque: self.kp * e + self.ki * z - damping * m.omega_m, integrand: e, integral_gain: self.ki }
    }
}

fmu_framework::fmi_enum! {
    /// Which velocity closes the P-PI's inner loop (the fixed parameter `velocity_feedback`).
    pub enum VelocityFeedback as "VelocityFeedback" {
        Motor = 1 => "Motor-side encoder (semi-closed inner loop)",
        Link = 2 => "Link-side encoder",
    }
}

/// Cascaded P-PI (paper 1 §5, Fig. 4): ω_ref,c = k_pp e + k_vff ω_ref,
/// τ = k_vp (ω_ref,c − ω) + k_vi ξ, ξ' = ω_ref,c − ω.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CascadePpi {
    pub kpp: f64,
    pub kvp: f64,
    pub kvi: f64,
    pub kvff: f64,
}

impl CascadePpi {
    /// Table 2 of paper 1 (step response).
    pub const TABLE_2: Self = Self { kpp: 33.453, kvp: 0.183, kvi: 0.432, kvff: 0.0 };
    /// Table 3 of paper 1 (sine response).
    pub const TABLE_3: Self = Self { kpp: 50.0, kvp: 0.194, kvi: 0.0, kvff: 0.0 };

    pub fn command(&self, m: &Measurement, feedback: VelocityFeedback, xi: f64) -> Command {
        let omega = match feedback {
            VelocityFeedback::Motor => m.omega_m,
            VelocityFeedback::Link => m.omega_l,
        };
        let velocity_error = self.kpp * m.error() + self.kvff * m.omega_ref - omega;
        Command {
            torque: self.kvp * velocity_error + self.kvi * xi,
            integrand: velocity_error,
            integral_gain: self.kvi,
        }
    }
}

/// Variable-structure controller for one link (paper 2, eqs. 3–8, n = 1):
/// τ = k_p e + k_v ė + sat(s/φ)(γ0 + γ1‖x‖₁ + γ2‖x‖₁²) − K2 (ω_m − ω_l),
/// x = (e, ė), ė = ω_ref − ω_l, s = α e + ė, α = k_p/k_v; φ = 0 switches with sgn(s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SlidingMode {
    pub kp: f64,
    pub kv: f64,
    pub gamma: [f64; 3],
    pub phi: f64,
    pub k2: f64,
}

impl SlidingMode {
    /// This project's defaults for the single link (paper 2 gives none).
    pub const DEFAULT: Self = Self { kp: 2.0, kv: 0.1, gamma: [0.05, 0.0, 0.0], phi: 0.0, k2: 0.1 };

    /// Sliding variable s = α e + ė.
    pub fn surface(&self, m: &Measurement) -> f64 {
        (self.kp / self.kv) * m.error() + (m.omega_ref - m.omega_l)
    }

    pub fn command(&self, m: &Measurement) -> Command {
        let e = m.error();
        let e_dot = m.omega_ref - m.omega_l;
        let s = self.surface(m);
        let norm = e.abs() + e_dot.abs();
        let switching = sliding::switching(s, self.phi);
        let robust = switching * (self.gamma[0] + self.gamma[1] * norm + self.gamma[2] * norm * norm);
        let fast_damping = self.k2 * (m.omega_m - m.omega_l);
        Command { torque: self.kp * e + self.kv * e_dot + robust - fast_damping, integrand: 0.0, integral_gain: 0.0 }
    }
}

/// Symmetric saturation; `limit` 0 means no limit.
pub fn saturate(torque: f64, limit: f64) -> f64 {
    if limit > 0.0 {
        torque.clamp(-limit, limit)
    } else {
        torque
    }
}

/// Anti-windup by conditional integration: while the torque is saturated, the integrator
/// holds whenever integrating would push the torque further into the limit; it still
/// integrates when that brings the torque back.
pub fn integrates(command: &Command, limit: f64) -> bool {
    let saturated = limit > 0.0 && command.torque.abs() > limit;
    !(saturated && command.integral_gain * command.integrand * command.torque > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(theta_ref: f64, theta_l: f64) -> Measurement {
        Measurement { theta_ref, theta_l, ..Measurement::default() }
    }

    #[test]
    fn gamma_is_one_at_zero_error_and_tends_to_two_for_negative_beta() {
        let c = NonlinearDamping::TABLE_2;
        assert_eq!(c.gamma(0.0), 1.0);
        assert!((c.gamma(1.0) - 2.0).abs() < 1e-15);
        assert!((c.gamma(-1.0) - 2.0).abs() < 1e-15);
        assert!(c.gamma(0.05) > 1.0 && c.gamma(0.05) < 2.0);
        let positive = NonlinearDamping { beta: 4.0, ..c };
        assert!(positive.gamma(2.0) < 1e-6, "β > 0 drives Γ to 0");
    }

    #[test]
    fn ndc_torque_by_hand() {
        let c = NonlinearDamping::TABLE_2;
        let m = Measurement { theta_ref: 1.0, theta_l: 0.9, omega_m: 2.0, ..Measurement::default() };
        let e: f64 = 0.1;
        let gamma = 1.0 + libm::tanh(50.553 * e * e);
        let expected = 11.237 * e + 5.503 * 0.3 - (-0.436 + 0.467 * gamma) * 2.0;
        let cmd = c.command(&m, 0.3);
        assert!((cmd.torque - expected).abs() < 1e-14, "{} vs {expected}", cmd.torque);
        assert!((cmd.integrand - e).abs() < 1e-15);
        // At e = 0 the damping is K_d + K_n, at large |e| K_d + 2 K_n.
        let still = Measurement { omega_m: 1.0, ..at(0.0, 0.0) };
        assert!((c.command(&still, 0.0).torque + (c.kd + c.kn)).abs() < 1e-15);
        let far = Measurement { omega_m: 1.0, ..at(10.0, 0.0) };
        assert!((c.command(&far, 0.0).torque - (c.kp * 10.0 - (c.kd + 2.0 * c.kn))).abs() < 1e-12);
    }

    #[test]
    fn positive_error_gives_positive_torque() {
        let m = at(1.0, 0.0);
        assert!(NonlinearDamping::TABLE_2.command(&m, 0.0).torque > 0.0);
        assert!(CascadePpi::TABLE_2.command(&m, VelocityFeedback::Motor, 0.0).torque > 0.0);
        let smc = SlidingMode { kp: 5.0, kv: 6.0, gamma: [0.1, 0.0, 0.0], phi: 0.0, k2: 0.0 };
        assert!(smc.command(&m).torque > 0.0);
    }

    #[test]
    fn ppi_by_hand_with_both_feedbacks() {
        let c = CascadePpi { kpp: 33.453, kvp: 0.183, kvi: 0.432, kvff: 0.5 };
        let m = Measurement { theta_ref: 1.0, omega_ref: 2.0, theta_l: 0.8, omega_l: 3.0, omega_m: 4.0 };
        let w_ref = 33.453 * 0.2 + 0.5 * 2.0;
        let motor = c.command(&m, VelocityFeedback::Motor, 0.7);
        assert!((motor.torque - (0.183 * (w_ref - 4.0) + 0.432 * 0.7)).abs() < 1e-14);
        assert!((motor.integrand - (w_ref - 4.0)).abs() < 1e-14);
        let link = c.command(&m, VelocityFeedback::Link, 0.7);
        assert!((link.torque - (0.183 * (w_ref - 3.0) + 0.432 * 0.7)).abs() < 1e-14);
    }

    #[test]
    fn sliding_mode_by_hand() {
        let c = SlidingMode { kp: 4.0, kv: 8.0, gamma: [0.5, 0.2, 0.1], phi: 0.0, k2: 0.3 };
        let m = Measurement { theta_ref: 1.0, omega_ref: 0.5, theta_l: 0.75, omega_l: 1.0, omega_m: 2.0 };
        let (e, e_dot) = (0.25, -0.5);
        let s: f64 = 0.5 * e + e_dot; // −0.375
        let norm: f64 = 0.75;
        let robust = s.signum() * (0.5 + 0.2 * norm + 0.1 * norm * norm);
        let expected = 4.0 * e + 8.0 * e_dot + robust - 0.3 * (2.0 - 1.0);
        assert!((c.command(&m).torque - expected).abs() < 1e-14);
        assert!((c.surface(&m) - s).abs() < 1e-15);
    }

    #[test]
    fn boundary_layer_is_linear_inside_and_switches_outside() {
        let base = SlidingMode { kp: 1.0, kv: 1.0, gamma: [1.0, 0.0, 0.0], phi: 0.0, k2: 0.0 };
        let layered = SlidingMode { phi: 0.1, ..base };
        // Inside the layer (|s| < φ) the switching term is s/φ; outside it is ±1, like sgn.
        let small = at(0.01, 0.0); // s = 0.01
        let robust = |c: &SlidingMode, m: &Measurement| c.command(m).torque - (c.kp * m.error());
        assert!((robust(&layered, &small) - 0.1).abs() < 1e-12);
        assert!((robust(&base, &small) - 1.0).abs() < 1e-12);
        let large = at(0.5, 0.0);
        assert!((robust(&layered, &large) - robust(&base, &large)).abs() < 1e-12);
    }

    #[test]
    fn saturation_and_anti_windup() {
        assert_eq!(saturate(5.0, 2.0), 2.0);
        assert_eq!(saturate(-5.0, 2.0), -2.0);
        assert_eq!(saturate(5.0, 0.0), 5.0, "0 means no limit");
        // Saturated high with a positive error: integrating would push further up → hold.
        let up = Command { torque: 5.0, integrand: 0.1, integral_gain: 1.0 };
        assert!(!integrates(&up, 2.0));
        // Saturated high but the error turned negative: integrating brings it back → integrate.
        assert!(integrates(&Command { integrand: -0.1, ..up }, 2.0));
        // Not saturated, or no limit: always integrate.
        assert!(integrates(&Command { torque: 1.0, ..up }, 2.0));
        assert!(integrates(&up, 0.0));
        // A negative integral gain flips the direction.
        assert!(integrates(&Command { integral_gain: -1.0, ..up }, 2.0));
    }
}
