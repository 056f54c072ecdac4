//! The two-mass model of a flexible joint and its integration between communication points.
//!
//! States x = (θ_l, ω_l, θ_m, ω_m):
//!
//! ```text
//! J_l ω_l' = K(θ_m − θ_l) + C(ω_m − ω_l) − m·g·(d/2)·sin θ_l − τ_l
//! J_m ω_m' = τ_m − K(θ_m − θ_l) − C(ω_m − ω_l)
//! ```

use fmu_framework::ode::{self, Affine, Ode, Seed, Solver};

pub use physics::single_link::Params;

use crate::variables::vr;
use fmu_framework::{Experiment, Model, ModelError};

fmu_framework::fmi_enum! {
    /// How Co-Simulation steps the plant (the fixed parameter `stepping`).
    pub enum Stepping as "Stepping" {
        ExactWhenLinear = 1 => "Exact steps (matrix exponential) while the plant is linear (m_link = 0), DOP853 with gravity",
        Dop853 = 2 => "DOP853 at the experiment's tolerance always",
    }
}

/// The plant FMU's model: inputs, parameters, state, and integrator memory.
#[derive(Clone, Debug, Default)]
pub struct Plant {
    pub tau_m: f64,
    pub tau_l: f64,
    /// (θ_l, ω_l, θ_m, ω_m): the state and four of the outputs.
    pub x: [f64; 4],
    pub tau_s: f64,
    /// dx/dt at the current state and inputs (the `der(...)` variables).
    pub dx: [f64; 4],
    pub p: Params,
    /// Initial state (θ_l, ω_l, θ_m, ω_m).
    pub x_start: [f64; 4],
    pub stepping: Stepping,
    solver: Solver,
}

impl Model for Plant {
    const NAME: &'static str = "FlexibleJointPlant";
    /// Both interfaces from the one ODE, with its exact Jacobian.
    const CAPABILITIES: fmu_framework::Capabilities = fmu_framework::Capabilities::ODE;
    const DESCRIPTION: &'static str =
        "Single-link robot arm with a flexible joint: two-mass model (motor and link inertia, shaft stiffness and damping, gravity, load torque)";

    fn variables() -> &'static [fmu_framework::Variable<Self>] {
        &crate::variables::VARIABLES
    }

    fn initialize(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        self.x = self.x_start;
        ode::start(self, experiment);
        Ok(())
    }

    /// The plant is autonomous: its derivatives do not depend on time.
    fn update_outputs(&mut self) {
        self.tau_s = self.p.shaft_torque(&self.x);
        self.dx = Ode::derivatives(self, 0.0, &self.x);
    }

    fmu_framework::ode_model_methods!();
}

impl Ode<4> for Plant {
    fn state(&self) -> [f64; 4] {
        self.x
    }

    fn set_state(&mut self, x: [f64; 4]) {
        self.x = x;
    }

    fn derivatives(&self, _t: f64, x: &[f64; 4]) -> [f64; 4] {
        self.p.derivatives(x, self.tau_m, self.tau_l)
    }

    /// J_f · seed, with the seed's components along τ_m, τ_l, C and m_link.
    fn derivatives_direction(&self, _t: f64, x: &[f64; 4], seed: &Seed<'_, 4>) -> [f64; 4] {
        let (a, b) = self.p.jacobian(x);
        let dp = self.p.parameter_jacobian(x);
        let du = [seed.of(vr::TAU_M), seed.of(vr::TAU_L)];
        let dq = [seed.of(vr::C), seed.of(vr::M_LINK)];
        std::array::from_fn(|i| {
            (0..4).map(|j| a[i][j] * seed.x[j]).sum::<f64>()
                + (0..2).map(|j| b[i][j] * du[j] + dp[i][j] * dq[j]).sum::<f64>()
        })
    }

    /// The outputs are the states and τ_s = K(θ_m − θ_l) + C(ω_m − ω_l).
    fn output_direction(&self, _t: f64, x: &[f64; 4], seed: &Seed<'_, 4>, output: u32) -> f64 {
        let s = &seed.x;
        match output {
            vr::THETA_L => s[0],
            vr::OMEGA_L => s[1],
            vr::THETA_M => s[2],
            vr::OMEGA_M => s[3],
            vr::TAU_S => self.p.k * (s[2] - s[0]) + self.p.c * (s[3] - s[1]) + (x[3] - x[1]) * seed.of(vr::C),
            _ => unreachable!("vr {output} is not an output of the plant"),
        }
    }

    /// Without gravity the plant is linear: dx/dt = A·x + B·(τ_m, τ_l), A and B constant.
    fn affine(&self) -> Option<Affine<4>> {
        if self.stepping != Stepping::ExactWhenLinear || self.p.m_link != 0.0 {
            return None;
        }
        // The Jacobian's entries, with two divisions instead of its eight: A is only the key and
        // the matrix of the exact step here (ME's directional derivatives use `jacobian`).
        let Params { k, c, j_l, j_m, .. } = self.p;
        let (il, im) = (1.0 / j_l, 1.0 / j_m);
        let (kl, cl, km, cm) = (k * il, c * il, k * im, c * im);
        let a = [[0.0, 1.0, 0.0, 0.0], [-kl, -cl, kl, cl], [0.0, 0.0, 0.0, 1.0], [km, cm, -km, -cm]];
        Some(Affine { a, c: [0.0, -self.tau_l * il, 0.0, self.tau_m * im] })
    }

    fn solver(&self) -> &Solver {
        &self.solver
    }

    fn solver_mut(&mut self) -> &mut Solver {
        &mut self.solver
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plant_with(p: Params, x0: [f64; 4]) -> Plant {
        let mut plant = Plant { p, x_start: x0, ..Plant::default() };
        plant.initialize(&Experiment { start_time: 0.0, tolerance: Some(1e-12) }).unwrap();
        plant
    }

    #[test]
    fn resonance_of_table_1_is_18_57_hz() {
        let f = Params::TABLE_1.resonance_hz();
        assert!((f - 18.57).abs() < 0.005, "resonance {f} Hz");
    }

    #[test]
    fn linearisation_oscillates_at_the_resonance() {
        // With no input and no damping, a twisted shaft oscillates at the resonance around a
        // fixed centre of mass: the deflection crosses zero every half period.
        let p = Params::TABLE_1;
        let mut plant = plant_with(p, [0.0, 0.0, 0.01, 0.0]);
        let h = 1e-5;
        let mut crossings = Vec::new();
        let mut prev = plant.x[2] - plant.x[0];
        for k in 0..20_000 {
            plant.do_step(k as f64 * h, h).unwrap();
            let d = plant.x[2] - plant.x[0];
            if prev.signum() != d.signum() {
                crossings.push(k as f64 * h);
            }
            prev = d;
        }
        let periods = (crossings.len() - 1) as f64 / 2.0;
        let f = periods / (crossings.last().unwrap() - crossings[0]);
        assert!((f - p.resonance_hz()).abs() < 0.01, "measured {f} Hz, expected {}", p.resonance_hz());
    }

    #[test]
    fn energy_is_conserved_without_damping_and_input() {
        for m_link in [0.0, 0.8] {
            let p = Params { m_link, ..Params::TABLE_1 };
            let mut plant = plant_with(p, [0.4, -1.0, 0.5, 2.0]);
            let e0 = p.energy(&plant.x);
            for k in 0..2000 {
                plant.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            }
            let e1 = p.energy(&plant.x);
            assert!(((e1 - e0) / e0).abs() < 1e-9, "energy {e0} → {e1} (m_link = {m_link})");
        }
    }

    #[test]
    fn damping_dissipates_energy() {
        let p = Params { c: 0.01, ..Params::TABLE_1 };
        let mut plant = plant_with(p, [0.0, 0.0, 0.05, 0.0]);
        let e0 = p.energy(&plant.x);
        let mut last = e0;
        for k in 0..500 {
            plant.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            let e = p.energy(&plant.x);
            assert!(e <= last * (1.0 + 1e-12), "energy rose from {last} to {e}");
            last = e;
        }
        assert!(last < 0.5 * e0);
    }

    #[test]
    fn static_equilibrium_under_gravity_and_torque() {
        // Holding torque m g d/2 sin θ at θ_l = θ: nothing moves, the shaft carries the load.
        let p = Params { m_link: 1.0, ..Params::TABLE_1 };
        let theta: f64 = 0.3;
        let hold = p.gravity_torque() * libm::sin(theta);
        let x = [theta, 0.0, theta + hold / p.k, 0.0];
        let dx = p.derivatives(&x, hold, 0.0);
        assert!(dx.iter().all(|v| v.abs() < 1e-12), "{dx:?}");
        assert!((p.shaft_torque(&x) - hold).abs() < 1e-15);
    }

    #[test]
    fn load_torque_opposes_the_link() {
        let dx = Params::TABLE_1.derivatives(&[0.0; 4], 0.0, 0.1);
        assert!(dx[1] < 0.0 && dx[3] == 0.0);
    }

    /// Central differences of `derivatives` against the analytic Jacobian, with and without
    /// gravity and damping, at states away from equilibrium.
    #[test]
    fn jacobian_matches_finite_differences() {
        for (m_link, c) in [(0.0, 0.0), (0.7, 0.02)] {
            let p = Params { m_link, c, ..Params::TABLE_1 };
            let x = [0.4, -1.3, 0.9, 2.1];
            let (u, tl) = (0.3, -0.2);
            let (a, b) = p.jacobian(&x);
            let dp = p.parameter_jacobian(&x);
            let eps = 1e-6;
            let close = |analytic: f64, fd: f64| (analytic - fd).abs() <= 1e-7 * analytic.abs().max(1.0);
            for j in 0..4 {
                let (mut up, mut down) = (x, x);
                up[j] += eps;
                down[j] -= eps;
                let (fu, fdn) = (p.derivatives(&up, u, tl), p.derivatives(&down, u, tl));
                for i in 0..4 {
                    let fd = (fu[i] - fdn[i]) / (2.0 * eps);
                    assert!(close(a[i][j], fd), "A[{i}][{j}] = {} vs {fd} (m_link {m_link})", a[i][j]);
                }
            }
            for (j, (du, dl)) in [(eps, 0.0), (0.0, eps)].into_iter().enumerate() {
                let (fu, fdn) = (p.derivatives(&x, u + du, tl + dl), p.derivatives(&x, u - du, tl - dl));
                for i in 0..4 {
                    assert!(close(b[i][j], (fu[i] - fdn[i]) / (2.0 * eps)), "B[{i}][{j}]");
                }
            }
            for j in 0..2 {
                let nudged = |by: f64| {
                    let mut q = p;
                    if j == 0 {
                        q.c += by
                    } else {
                        q.m_link += by
                    }
                    q.derivatives(&x, u, tl)
                };
                let (fu, fdn) = (nudged(eps), nudged(-eps));
                for (i, row) in dp.iter().enumerate() {
                    assert!(close(row[j], (fu[i] - fdn[i]) / (2.0 * eps)), "dP[{i}][{j}]");
                }
            }
        }
    }

    /// Without gravity the plant is linear: the Jacobian is the closed-form A, B, exactly.
    #[test]
    fn linear_plant_jacobian_is_the_closed_form() {
        let p = Params { c: 0.01, ..Params::TABLE_1 };
        let (a, b) = p.jacobian(&[0.3, 1.0, -0.2, 4.0]);
        let (k, c, jl, jm) = (p.k, p.c, p.j_l, p.j_m);
        assert_eq!(
            a,
            [
                [0.0, 1.0, 0.0, 0.0],
                [-k / jl, -c / jl, k / jl, c / jl],
                [0.0, 0.0, 0.0, 1.0],
                [k / jm, c / jm, -k / jm, -c / jm]
            ]
        );
        assert_eq!(b, [[0.0, 0.0], [0.0, -1.0 / jl], [0.0, 0.0], [1.0 / jm, 0.0]]);
    }

    /// The closed form of the linear plant (C = 0, no gravity) for a torque τ from rest: with
    /// J = J_m + J_l and ω² = K(1/J_m + 1/J_l), the centre angle φ = τt²/(2J) and the deflection
    /// δ = τ/(J_m ω²)(1 − cos ωt) give θ_l = φ − (J_m/J)δ and θ_m = φ + (J_l/J)δ.
    fn closed_form(p: &Params, tau: f64, t: f64) -> (f64, f64) {
        let j = p.j_m + p.j_l;
        let w2 = p.k * (1.0 / p.j_m + 1.0 / p.j_l);
        let phi = tau * t * t / (2.0 * j);
        let delta = tau / (p.j_m * w2) * (1.0 - libm::cos(libm::sqrt(w2) * t));
        (phi - p.j_m / j * delta, phi + p.j_l / j * delta)
    }

    /// Exact steps of any size land on the closed form to rounding, and DOP853 (forced) agrees.
    #[test]
    fn exact_steps_follow_the_closed_form_for_any_step_size() {
        let p = Params::TABLE_1;
        for h in [1e-4f64, 1e-3, 7.3e-3, 0.05, 0.5] {
            let mut worst = [0.0f64; 2];
            for (k, stepping) in [Stepping::ExactWhenLinear, Stepping::Dop853].into_iter().enumerate() {
                let mut plant = plant_with(p, [0.0; 4]);
                plant.stepping = stepping;
                plant.tau_m = 0.1;
                let mut cache = fmu_framework::lti::StepCache::default();
                let n = (2.0 / h).round() as usize;
                for i in 0..n {
                    plant.do_step_cached(i as f64 * h, h, &mut cache).unwrap();
                    let (l, m) = closed_form(&p, 0.1, (i + 1) as f64 * h);
                    worst[k] = worst[k].max((plant.x[0] - l).abs()).max((plant.x[2] - m).abs());
                }
                let computed = if stepping == Stepping::ExactWhenLinear { 1 } else { 0 };
                assert_eq!(cache.computed, computed, "Φ and Γ are computed once per (h, parameters)");
            }
            eprintln!("h = {h}: exact {:.2e}, DOP853 {:.2e}", worst[0], worst[1]);
            // The angles reach 2.3 rad; measured: exact 2.4e-11 (h = 0.1 ms, 20 000 steps of
            // about an ulp each), 3.0e-12 (1 ms), 1.4e-11 (0.5 s); DOP853 7e-12 to 1.6e-11.
            assert!(worst[0] <= 4e-11, "exact steps of {h} s: {:.2e} rad from the closed form", worst[0]);
            assert!(worst[1] <= 4e-11, "DOP853 steps of {h} s: {:.2e} rad from the closed form", worst[1]);
            if h == 1e-3 {
                assert!(worst[0] <= 5e-12, "exact steps of 1 ms: {:.2e} rad", worst[0]);
            }
        }
    }

    /// Gravity makes the plant nonlinear: no exact steps; so does `stepping = Dop853`.
    #[test]
    fn only_the_linear_plant_offers_exact_steps() {
        let linear = plant_with(Params::TABLE_1, [0.1, 0.0, 0.0, 0.0]);
        assert!(linear.affine().is_some());
        let heavy = plant_with(Params { m_link: 0.2, ..Params::TABLE_1 }, [0.1, 0.0, 0.0, 0.0]);
        assert!(heavy.affine().is_none());
        let forced = Plant { stepping: Stepping::Dop853, ..linear.clone() };
        assert!(forced.affine().is_none());
        // A·x + c is the derivative, to rounding.
        let mut driven = linear;
        (driven.tau_m, driven.tau_l) = (0.3, -0.2);
        driven.x = [0.4, -1.3, 0.9, 2.1];
        let affine = driven.affine().unwrap();
        let f = Ode::derivatives(&driven, 0.0, &driven.x);
        for (i, fi) in f.iter().enumerate() {
            let ax: f64 = (0..4).map(|j| affine.a[i][j] * driven.x[j]).sum::<f64>() + affine.c[i];
            assert!((ax - fi).abs() <= 1e-12 * fi.abs().max(1.0), "row {i}: {ax} vs {fi}");
        }
    }

    #[test]
    fn internal_state_round_trip() {
        let mut plant = plant_with(Params::TABLE_1, [0.0; 4]);
        plant.tau_m = 0.1;
        plant.do_step(0.0, 1e-3).unwrap();
        let mut v = Vec::new();
        plant.save_internal(&mut v);
        let mut other = Plant::default();
        other.restore_internal(&v).unwrap();
        assert_eq!(other.solver, plant.solver);
        assert!(other.restore_internal(&v[..2]).is_err());
    }
}
