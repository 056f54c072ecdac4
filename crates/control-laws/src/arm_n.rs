//! Paper 2's law (eqs. 3–8 and 22) for an arm of any number n of elastic joints, on the generic
//! chain (`physics::chain`): the law of [`crate::arm2`] written for n joints, with the same gains
//! and options. Per joint i:
//!
//! ```text
//! e = q_ref − q,  α = k_p / k_v,  s = α e + e',  ‖x‖₁ = Σ_j |e_j| + |e_j'|
//! v_i = sat(s_i / φ) · (γ0 + γ1 ‖x‖₁ + γ2 ‖x‖₁²)                  (φ = 0: sgn(s_i))
//! u_s = k_p e + k_v e' + v  [+ (M̂(q) + Ĵ)(q_ref'' + α e') + Ĉ(q, q')(q_ref' + α e) + ĝ(q)]
//! u   = u_s − K2 (θ' − q')
//! ```
//!
//! M̂, Ĉ (Christoffel form) and ĝ come from the chain's recursive algorithms; at n = 2 they equal
//! FlexibleJointArm2's hand-expanded formulas to rounding (tested), not to the bit.

use crate::arm2::Gains;
use physics::chain::{Chain, MAX_LINKS};
use physics::sliding;

/// Inputs at one sampling instant, n values each.
#[derive(Clone, Copy, Debug)]
pub struct Inputs<'a> {
    pub q_ref: &'a [f64],
    pub dq_ref: &'a [f64],
    pub ddq_ref: &'a [f64],
    pub q: &'a [f64],
    pub dq: &'a [f64],
    pub dtheta: &'a [f64],
}

/// The n motor torques into `u`; `nominal` adds the model-based term of eq. 22 with that model.
pub fn torques(g: &Gains, i: &Inputs<'_>, nominal: Option<&Chain>, u: &mut [f64]) {
    let n = u.len();
    assert!(n <= MAX_LINKS, "at most {MAX_LINKS} joints");
    for x in [i.q_ref, i.dq_ref, i.ddq_ref, i.q, i.dq, i.dtheta] {
        assert_eq!(x.len(), n, "every input has one value per joint");
    }
    let mut e = [0.0; MAX_LINKS];
    let mut de = [0.0; MAX_LINKS];
    let mut norm = 0.0;
    for k in 0..n {
        e[k] = i.q_ref[k] - i.q[k];
        de[k] = i.dq_ref[k] - i.dq[k];
        norm += e[k].abs() + de[k].abs();
    }
    let alpha = g.kp / g.kv;
    let rho = g.gamma[0] + g.gamma[1] * norm + g.gamma[2] * norm * norm;
    for k in 0..n {
        let s = alpha * e[k] + de[k];
        u[k] = g.kp * e[k] + g.kv * de[k] + sliding::switching(s, g.phi) * rho;
    }
    if let Some(model) = nominal {
        assert_eq!(model.n(), n, "the nominal model has one link per joint");
        let mut m = [0.0; MAX_LINKS * MAX_LINKS];
        let mut c = [0.0; MAX_LINKS * MAX_LINKS];
        let mut grav = [0.0; MAX_LINKS];
        model.mass_matrix(i.q, &mut m[..n * n]);
        model.coriolis_matrix(i.q, i.dq, &mut c[..n * n]);
        model.gravity(i.q, &mut grav[..n]);
        for r in 0..n {
            let mut x = grav[r] + model.links[r].j * (i.ddq_ref[r] + alpha * de[r]);
            for col in 0..n {
                x += m[r * n + col] * (i.ddq_ref[col] + alpha * de[col])
                    + c[r * n + col] * (i.dq_ref[col] + alpha * e[col]);
            }
            u[r] += x;
        }
    }
    for (k, uk) in u.iter_mut().enumerate() {
        *uk -= g.k2 * (i.dtheta[k] - i.dq[k]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm2;
    use physics::arm2::ArmParams;

    fn values(seed: u64, n: usize) -> Vec<f64> {
        // a fixed, varied sequence (an LCG): the tests' inputs
        let mut x = seed;
        (0..n)
            .map(|_| {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((x >> 11) as f64 / (1u64 << 53) as f64) * 3.0 - 1.5
            })
            .collect()
    }

    #[test]
    fn two_joints_equal_the_arm2_law() {
        let chain = Chain::uniform(2);
        for (k, gains) in [
            Gains::DEFAULT,
            Gains { kp: 40.0, kv: 7.0, gamma: [0.8, 0.3, 0.05], phi: 0.2, k2: 4.0 },
            Gains { phi: 0.0, ..Gains::DEFAULT },
        ]
        .iter()
        .enumerate()
        {
            for seed in 0..40 {
                let v = values(seed * 7 + k as u64, 12);
                let inputs = Inputs {
                    q_ref: &v[0..2],
                    dq_ref: &v[2..4],
                    ddq_ref: &v[4..6],
                    q: &v[6..8],
                    dq: &v[8..10],
                    dtheta: &v[10..12],
                };
                let two = arm2::Inputs {
                    q_ref: [v[0], v[1]],
                    dq_ref: [v[2], v[3]],
                    ddq_ref: [v[4], v[5]],
                    q: [v[6], v[7]],
                    dq: [v[8], v[9]],
                    dtheta: [v[10], v[11]],
                };
                for model_based in [false, true] {
                    let mut u = [0.0; 2];
                    torques(gains, &inputs, model_based.then_some(&chain), &mut u);
                    let reference = arm2::torques(gains, &two, model_based.then_some(&ArmParams::DEFAULT));
                    for j in 0..2 {
                        let tol = 1e-12 * reference[j].abs().max(1.0);
                        assert!((u[j] - reference[j]).abs() <= tol, "{u:?} vs {reference:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_model_based_term_holds_a_three_link_pose_against_gravity() {
        let chain = Chain::uniform(3);
        let g = Gains { kp: 10.0, kv: 2.0, gamma: [0.5, 0.0, 0.0], phi: 0.1, k2: 1.0 };
        let q = [0.3, 0.4, -0.2];
        let zero = [0.0; 3];
        let inputs = Inputs { q_ref: &q, dq_ref: &zero, ddq_ref: &zero, q: &q, dq: &zero, dtheta: &zero };
        let mut u = [0.0; 3];
        torques(&g, &inputs, Some(&chain), &mut u);
        let mut gravity = [0.0; 3];
        chain.gravity(&q, &mut gravity);
        assert!(u.iter().zip(&gravity).all(|(a, b)| (a - b).abs() < 1e-12), "{u:?} vs {gravity:?}");
        torques(&g, &inputs, None, &mut u);
        assert!(u.iter().all(|x| x.abs() < 1e-15), "without the term: nothing to correct");
    }
}
