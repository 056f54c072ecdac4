//! The profile. With τ = t − t0 (the parameter `t_start`, not FMI's startTime) and ω = 2πf,
//! for t ≥ t0:
//!
//! ```text
//! θ_ref = offset + A_step + A_sin·sin ωτ + A_cos·(1 − cos ωτ)
//! ω_ref =                   A_sin·ω cos ωτ + A_cos·ω sin ωτ
//! α_ref =                 − A_sin·ω² sin ωτ + A_cos·ω² cos ωτ
//! ```
//!
//! and θ_ref = offset, ω_ref = α_ref = 0 before t0. The profile is chosen by its amplitudes,
//! not by an enumeration (which several SSP tools ignore): a parameter set gives the others 0.
//! The outputs are functions of the FMU's current time only, so an importer that reads them at
//! t_k gets θ_ref(t_k) whatever its coupling scheme; a step's derivative is taken as 0.

use fmu_framework::{Experiment, Model, ModelError};

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Profile {
    pub offset: f64,
    pub step: f64,
    pub sine: f64,
    pub cosine: f64,
    /// Hz.
    pub frequency: f64,
    pub start_time: f64,
}

impl Profile {
    /// (θ_ref, ω_ref, α_ref) at time t.
    pub fn at(&self, t: f64) -> [f64; 3] {
        if t < self.start_time {
            return [self.offset, 0.0, 0.0];
        }
        if self.sine == 0.0 && self.cosine == 0.0 {
            // A step needs no phase, which would overflow to a NaN at times near f64::MAX.
            return [self.offset + self.step, 0.0, 0.0];
        }
        let w = 2.0 * std::f64::consts::PI * self.frequency;
        let (s, c) = libm::sincos(w * (t - self.start_time));
        [
            self.offset + self.step + self.sine * s + self.cosine * (1.0 - c),
            self.sine * w * c + self.cosine * w * s,
            -self.sine * w * w * s + self.cosine * w * w * c,
        ]
    }
}

#[derive(Clone, Debug, Default)]
pub struct Reference {
    pub profile: Profile,
    /// The FMU's current time (the end of the last step).
    pub time: f64,
    pub theta_ref: f64,
    pub omega_ref: f64,
    pub alpha_ref: f64,
}

impl Model for Reference {
    const NAME: &'static str = "FlexibleJointReference";
    const STEP_IS_ALL_OR_NOTHING: bool = true; // do_step cannot fail
    const DESCRIPTION: &'static str =
        "Reference trajectory: offset plus step, sine and (1 - cos) profiles from a start time, with its velocity and acceleration";

    fn variables() -> &'static [fmu_framework::Variable<Self>] {
        &crate::variables::VARIABLES
    }

    fn initialize(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        self.time = experiment.start_time;
        Ok(())
    }

    fn update_outputs(&mut self) {
        [self.theta_ref, self.omega_ref, self.alpha_ref] = self.profile.at(self.time);
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        // The framework's own time after the step is t + h as well.
        self.time = t + h;
        Ok(())
    }

    fn save_internal(&self, out: &mut Vec<f64>) {
        out.push(self.time);
    }

    fn restore_internal(&mut self, values: &[f64]) -> Result<(), ModelError> {
        match values {
            &[time] if time.is_finite() => {
                self.time = time;
                Ok(())
            }
            _ => Err("expected one finite time".into()),
        }
    }
}

#[cfg(test)]
#[allow(clippy::disallowed_methods)] // std's libm: an independent check of the reference's libm
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn each_profile_by_hand() {
        let step = Profile { step: 1.0, ..Profile::default() };
        assert_eq!(step.at(0.0), [1.0, 0.0, 0.0], "a step at t0 = 0 is on at t = 0");
        let late = Profile { start_time: 0.5, offset: -0.2, ..step };
        assert_eq!(late.at(0.499), [-0.2, 0.0, 0.0]);
        assert_eq!(late.at(0.5), [0.8, 0.0, 0.0]);
        let sine = Profile { sine: 2.0, frequency: 1.0, ..Profile::default() };
        let t: f64 = 0.1;
        let w = 2.0 * PI;
        let [p, v, a] = sine.at(t);
        assert!((p - 2.0 * (w * t).sin()).abs() < 1e-15);
        assert!((v - 2.0 * w * (w * t).cos()).abs() < 1e-14);
        assert!((a + 2.0 * w * w * (w * t).sin()).abs() < 1e-12);
        // The 2-link study's rise: q0 + A(1 − cos πt) with f = 0.5 Hz.
        let rise = Profile { offset: -PI / 2.0, cosine: 0.6, frequency: 0.5, ..Profile::default() };
        let [p, v, a] = rise.at(1.0);
        assert!((p - (-PI / 2.0 + 1.2)).abs() < 1e-15);
        assert!(v.abs() < 1e-15 && (a + 0.6 * PI * PI).abs() < 1e-13);
    }

    #[test]
    fn derivatives_are_those_of_the_position() {
        let p = Profile { offset: 0.1, sine: 0.7, cosine: 0.3, frequency: 1.3, start_time: 0.2, step: 0.0 };
        let d = 1e-6;
        for t in [0.25, 0.7, 1.9] {
            let [_, v, a] = p.at(t);
            let dv = (p.at(t + d)[0] - p.at(t - d)[0]) / (2.0 * d);
            let da = (p.at(t + d)[1] - p.at(t - d)[1]) / (2.0 * d);
            assert!((dv - v).abs() < 1e-7 && (da - a).abs() < 1e-6, "t = {t}: {v} vs {dv}, {a} vs {da}");
        }
    }

    #[test]
    fn outputs_follow_the_time_of_the_steps() {
        let mut r =
            Reference { profile: Profile { sine: 1.0, frequency: 1.0, ..Profile::default() }, ..Reference::default() };
        r.initialize(&Experiment { start_time: 0.25, tolerance: None }).unwrap();
        r.update_outputs();
        assert_eq!(r.theta_ref, 1.0);
        r.do_step(0.25, 0.25).unwrap();
        r.update_outputs();
        assert!(r.theta_ref.abs() < 1e-15 && (r.omega_ref + 2.0 * PI).abs() < 1e-14);
    }
}
