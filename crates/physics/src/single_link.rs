//! The two-mass model of a flexible joint (paper 1; docs/model.md §1). States x = (θ_l, ω_l, θ_m, ω_m):
//!
//! ```text
//! J_l ω_l' = K(θ_m − θ_l) + C(ω_m − ω_l) − m·g·(d/2)·sin θ_l − τ_l
//! J_m ω_m' = τ_m − K(θ_m − θ_l) − C(ω_m − ω_l)
//! ```

/// Physical parameters (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Params {
    pub j_m: f64,
    pub j_l: f64,
    pub k: f64,
    pub c: f64,
    pub m_link: f64,
    pub d_link: f64,
    pub g: f64,
}

impl Params {
    /// Table 1 of paper 1, horizontal arm, no damping.
    pub const TABLE_1: Params =
        Params { j_m: 0.00143, j_l: 0.00173, k: 10.658, c: 0.0, m_link: 0.0, d_link: 0.5, g: 9.81 };

    /// Amplitude of the gravity torque, m·g·d/2.
    pub fn gravity_torque(&self) -> f64 {
        self.m_link * self.g * self.d_link / 2.0
    }

    /// Shaft torque K(θ_m − θ_l) + C(ω_m − ω_l).
    pub fn shaft_torque(&self, x: &[f64; 4]) -> f64 {
        self.k * (x[2] - x[0]) + self.c * (x[3] - x[1])
    }

    /// dx/dt for motor torque `tau_m` and load torque `tau_l`.
    pub fn derivatives(&self, x: &[f64; 4], tau_m: f64, tau_l: f64) -> [f64; 4] {
        let tau_s = self.shaft_torque(x);
        let gravity = if self.m_link == 0.0 { 0.0 } else { self.gravity_torque() * libm::sin(x[0]) };
        [x[1], (tau_s - gravity - tau_l) / self.j_l, x[3], (tau_m - tau_s) / self.j_m]
    }

    /// The Jacobian of [`Params::derivatives`]: (∂f/∂x, ∂f/∂(τ_m, τ_l)), exact. Gravity enters
    /// ∂ω_l'/∂θ_l as −(m·g·d/2)·cos θ_l / J_l; everything else is constant in the state.
    pub fn jacobian(&self, x: &[f64; 4]) -> ([[f64; 4]; 4], [[f64; 2]; 4]) {
        let (k, c, jl, jm) = (self.k, self.c, self.j_l, self.j_m);
        let gravity = if self.m_link == 0.0 { 0.0 } else { self.gravity_torque() * libm::cos(x[0]) };
        let a = [
            [0.0, 1.0, 0.0, 0.0],
            [-(k + gravity) / jl, -c / jl, k / jl, c / jl],
            [0.0, 0.0, 0.0, 1.0],
            [k / jm, c / jm, -k / jm, -c / jm],
        ];
        let b = [[0.0, 0.0], [0.0, -1.0 / jl], [0.0, 0.0], [1.0 / jm, 0.0]];
        (a, b)
    }

    /// ∂f/∂(C, m_link), the tunable parameters, exact.
    pub fn parameter_jacobian(&self, x: &[f64; 4]) -> [[f64; 2]; 4] {
        let deflection_rate = x[3] - x[1];
        let d_gravity_d_mass = self.g * self.d_link / 2.0 * libm::sin(x[0]);
        [
            [0.0, 0.0],
            [deflection_rate / self.j_l, -d_gravity_d_mass / self.j_l],
            [0.0, 0.0],
            [-deflection_rate / self.j_m, 0.0],
        ]
    }

    /// Natural resonance of the free joint, (1/2π)·sqrt(K(1/J_m + 1/J_l)) in Hz (paper 1, eq. 3).
    pub fn resonance_hz(&self) -> f64 {
        (self.k * (1.0 / self.j_m + 1.0 / self.j_l)).sqrt() / (2.0 * std::f64::consts::PI)
    }

    /// Kinetic + elastic + gravitational energy (paper 1, eq. 19), zero at rest at θ = 0.
    pub fn energy(&self, x: &[f64; 4]) -> f64 {
        0.5 * self.j_l * x[1] * x[1]
            + 0.5 * self.j_m * x[3] * x[3]
            + 0.5 * self.k * (x[2] - x[0]).powi(2)
            + self.gravity_torque() * (1.0 - libm::cos(x[0]))
    }
}
