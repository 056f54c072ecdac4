//! Integration of the 2-link elastic-joint arm between communication points.

use fmu_framework::ode::{self, Ode, Seed, Solver};
use fmu_framework::{Experiment, Model, ModelError};
use nalgebra::Vector2;
use physics::arm2::ArmParams;

use crate::variables::vr;

#[derive(Clone, Debug)]
pub struct Arm2 {
    pub tau_m: [f64; 2],
    /// [q1, q2, q1', q2', θ1, θ2, θ1', θ2']: the state and the outputs.
    pub x: [f64; 8],
    /// dx/dt at the current state and inputs (the `der(...)` variables).
    pub dx: [f64; 8],
    pub x_start: [f64; 8],
    pub p: ArmParams,
    solver: Solver,
}

impl Default for Arm2 {
    fn default() -> Self {
        Arm2 {
            tau_m: [0.0; 2],
            x: [0.0; 8],
            dx: [0.0; 8],
            x_start: [0.0; 8],
            p: ArmParams::DEFAULT,
            solver: Solver::default(),
        }
    }
}

impl Model for Arm2 {
    const NAME: &'static str = "FlexibleJointArm2";
    /// Both interfaces from the one ODE, with its exact Jacobian (physics::arm2).
    const CAPABILITIES: fmu_framework::Capabilities = fmu_framework::Capabilities::ODE;
    const DESCRIPTION: &'static str =
        "Planar two-link arm in the vertical plane with elastic joints (Spong's model): link and rotor inertias, joint stiffnesses, gravity";

    fn variables() -> &'static [fmu_framework::Variable<Self>] {
        &crate::variables::VARIABLES
    }

    /// M(q) must be positive definite for every q: its determinant is concave in cos q2, so
    /// checking cos q2 = ±1 suffices.
    fn validate(&self) -> Result<(), ModelError> {
        for q2 in [0.0, std::f64::consts::PI] {
            let m = self.p.inertia(&Vector2::new(0.0, q2));
            if !(m[(1, 1)] > 0.0 && m.determinant() > 0.0) {
                return Err("the link inertia matrix is singular: give the links mass and inertia".into());
            }
        }
        Ok(())
    }

    fn initialize(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        self.x = self.x_start;
        ode::start(self, experiment);
        Ok(())
    }

    /// The outputs are the state itself; only the derivatives are computed (autonomous: time
    /// does not enter).
    fn update_outputs(&mut self) {
        self.dx = Ode::derivatives(self, 0.0, &self.x);
    }

    fmu_framework::ode_model_methods!();
}

impl Ode<8> for Arm2 {
    fn state(&self) -> [f64; 8] {
        self.x
    }

    fn set_state(&mut self, x: [f64; 8]) {
        self.x = x;
    }

    fn derivatives(&self, _t: f64, x: &[f64; 8]) -> [f64; 8] {
        self.p.derivatives(x, &Vector2::new(self.tau_m[0], self.tau_m[1]))
    }

    /// J_f · seed from the analytic Jacobian; the parameters are all fixed, so the seed's
    /// other components are the two motor torques.
    fn derivatives_direction(&self, _t: f64, x: &[f64; 8], seed: &Seed<'_, 8>) -> [f64; 8] {
        let (a, b) = self.p.jacobian(x, &Vector2::new(self.tau_m[0], self.tau_m[1]));
        let du = [seed.of(vr::TAU_M1), seed.of(vr::TAU_M2)];
        std::array::from_fn(|i| (0..8).map(|j| a[i][j] * seed.x[j]).sum::<f64>() + b[i][0] * du[0] + b[i][1] * du[1])
    }

    /// Each output is a state: its direction is the seed's component along it.
    fn output_direction(&self, _t: f64, _x: &[f64; 8], seed: &Seed<'_, 8>, output: u32) -> f64 {
        match output {
            vr::Q1..=vr::DTHETA2 => seed.x[(output - vr::Q1) as usize],
            _ => unreachable!("vr {output} is not an output of the arm"),
        }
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
    use fmu_framework::instance::Core;
    use physics::arm2::State;

    #[test]
    fn free_motion_conserves_energy() {
        let mut arm = Core::<Arm2>::fresh().model;
        arm.x_start = [-1.0, 0.5, 0.0, 0.0, -0.98, 0.49, 0.0, 0.0];
        arm.initialize(&Experiment { start_time: 0.0, tolerance: Some(1e-12) }).unwrap();
        let e0 = arm.p.energy(&State::from_array(&arm.x));
        for k in 0..2000 {
            arm.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        let e1 = arm.p.energy(&State::from_array(&arm.x));
        assert!(((e1 - e0) / e0.abs()).abs() < 1e-9, "{e0} → {e1}");
        assert!(arm.x.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn starts_hanging_at_rest() {
        let mut arm = Core::<Arm2>::fresh().model;
        arm.initialize(&Experiment { start_time: 0.0, tolerance: None }).unwrap();
        arm.do_step(0.0, 0.1).unwrap();
        assert!((arm.x[0] + std::f64::consts::FRAC_PI_2).abs() < 1e-12 && arm.x[1].abs() < 1e-12);
    }
}
