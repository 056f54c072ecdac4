//! A planar two-link arm in the vertical plane with elastic joints (M. W. Spong, "Modeling and
//! control of elastic joint robots", 1987; paper 2, eqs. 1–2):
//!
//! ```text
//! M(q) q'' + C(q, q') q' + g(q) + K (q − θ) = 0
//! J θ''   − K (q − θ) = u
//! ```
//!
//! q are the link angles, q1 measured from the horizontal and q2 relative to link 1; θ the
//! rotor angles (after the gear); K = diag(K1, K2) the joint stiffnesses, J = diag(J1, J2).

use nalgebra::{Matrix2, Vector2};

/// Link and rotor parameters (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmParams {
    pub m: [f64; 2],
    pub l: [f64; 2],
    /// Distance of each link's centre of mass from its joint.
    pub lc: [f64; 2],
    /// Link inertia about its centre of mass.
    pub i: [f64; 2],
    /// Rotor inertias.
    pub j: [f64; 2],
    /// Joint stiffnesses.
    pub k: [f64; 2],
    pub g: f64,
}

impl ArmParams {
    /// The defaults of this project: two 1 kg, 0.4 m links (slender rods), 0.05 kg·m² rotors,
    /// 1000 N·m/rad joints.
    pub const DEFAULT: ArmParams = ArmParams {
        m: [1.0, 1.0],
        l: [0.4, 0.4],
        lc: [0.2, 0.2],
        i: [1.0 * 0.4 * 0.4 / 12.0, 1.0 * 0.4 * 0.4 / 12.0],
        j: [0.05, 0.05],
        k: [1000.0, 1000.0],
        g: 9.81,
    };

    /// The link inertia matrix M(q).
    pub fn inertia(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let [m1, m2] = self.m;
        let [l1, _] = self.l;
        let [lc1, lc2] = self.lc;
        let [i1, i2] = self.i;
        let c2 = q[1].cos();
        let m22 = m2 * lc2 * lc2 + i2;
        let m12 = m22 + m2 * l1 * lc2 * c2;
        let m11 = m1 * lc1 * lc1 + i1 + m2 * (l1 * l1 + 2.0 * l1 * lc2 * c2) + m22;
        Matrix2::new(m11, m12, m12, m22)
    }

    /// The Coriolis matrix C(q, q') in Christoffel form (so that Ṁ − 2C is skew-symmetric).
    pub fn coriolis_matrix(&self, q: &Vector2<f64>, dq: &Vector2<f64>) -> Matrix2<f64> {
        let h = -self.m[1] * self.l[0] * self.lc[1] * q[1].sin();
        Matrix2::new(h * dq[1], h * (dq[0] + dq[1]), -h * dq[0], 0.0)
    }

    /// The Coriolis and centrifugal torques C(q, q') q'.
    pub fn coriolis(&self, q: &Vector2<f64>, dq: &Vector2<f64>) -> Vector2<f64> {
        self.coriolis_matrix(q, dq) * dq
    }

    /// The rotor inertia matrix J = diag(J1, J2).
    pub fn rotor_inertia(&self) -> Matrix2<f64> {
        Matrix2::new(self.j[0], 0.0, 0.0, self.j[1])
    }

    /// The gravity torques g(q) = ∂P/∂q, with q1 from the horizontal.
    pub fn gravity(&self, q: &Vector2<f64>) -> Vector2<f64> {
        let [m1, m2] = self.m;
        let c12 = (q[0] + q[1]).cos();
        let g2 = m2 * self.lc[1] * self.g * c12;
        Vector2::new((m1 * self.lc[0] + m2 * self.l[0]) * self.g * q[0].cos() + g2, g2)
    }

    /// Potential energy P(q) (zero with both links horizontal) plus the joints' elastic energy.
    pub fn potential(&self, q: &Vector2<f64>, theta: &Vector2<f64>) -> f64 {
        let [m1, m2] = self.m;
        let y1 = self.lc[0] * q[0].sin();
        let y2 = self.l[0] * q[0].sin() + self.lc[1] * (q[0] + q[1]).sin();
        let d = q - theta;
        (m1 * y1 + m2 * y2) * self.g + 0.5 * (self.k[0] * d[0] * d[0] + self.k[1] * d[1] * d[1])
    }

    /// Total energy: link and rotor kinetic energy plus potential energy.
    pub fn energy(&self, x: &State) -> f64 {
        let kinetic_links = 0.5 * x.dq.dot(&(self.inertia(&x.q) * x.dq));
        let kinetic_rotors = 0.5 * (self.j[0] * x.dtheta[0].powi(2) + self.j[1] * x.dtheta[1].powi(2));
        kinetic_links + kinetic_rotors + self.potential(&x.q, &x.theta)
    }

    /// Accelerations (q'', θ'') for motor torques `u`.
    pub fn accelerations(&self, x: &State, u: &Vector2<f64>) -> (Vector2<f64>, Vector2<f64>) {
        let spring = Vector2::new(self.k[0] * (x.q[0] - x.theta[0]), self.k[1] * (x.q[1] - x.theta[1]));
        let rhs = -self.coriolis(&x.q, &x.dq) - self.gravity(&x.q) - spring;
        // M(q) is symmetric positive definite for positive masses and inertias.
        let m = self.inertia(&x.q);
        let ddq = m.cholesky().map(|c| c.solve(&rhs)).unwrap_or_else(|| Vector2::repeat(f64::NAN));
        let ddtheta = Vector2::new((u[0] + spring[0]) / self.j[0], (u[1] + spring[1]) / self.j[1]);
        (ddq, ddtheta)
    }

    /// dx/dt of the state vector [q1, q2, q1', q2', θ1, θ2, θ1', θ2'].
    pub fn derivatives(&self, y: &[f64; 8], u: &Vector2<f64>) -> [f64; 8] {
        let x = State::from_array(y);
        let (ddq, ddtheta) = self.accelerations(&x, u);
        [y[2], y[3], ddq[0], ddq[1], y[6], y[7], ddtheta[0], ddtheta[1]]
    }
}

/// Positions and velocities of links and rotors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub q: Vector2<f64>,
    pub dq: Vector2<f64>,
    pub theta: Vector2<f64>,
    pub dtheta: Vector2<f64>,
}

impl State {
    pub fn from_array(y: &[f64; 8]) -> State {
        State {
            q: Vector2::new(y[0], y[1]),
            dq: Vector2::new(y[2], y[3]),
            theta: Vector2::new(y[4], y[5]),
            dtheta: Vector2::new(y[6], y[7]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: ArmParams = ArmParams::DEFAULT;

    #[test]
    fn hanging_pose_is_an_equilibrium() {
        let y = [-std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, -std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0];
        let dy = P.derivatives(&y, &Vector2::zeros());
        assert!(dy.iter().all(|v| v.abs() < 1e-12), "{dy:?}");
    }

    #[test]
    fn gravity_is_the_gradient_of_the_potential() {
        let q = Vector2::new(0.3, -0.7);
        let theta = q;
        let eps = 1e-6;
        for i in 0..2 {
            let mut a = q;
            let mut b = q;
            a[i] += eps;
            b[i] -= eps;
            // Move θ with q so that only the gravitational part of P changes.
            let numeric = (P.potential(&a, &(theta + (a - q))) - P.potential(&b, &(theta + (b - q)))) / (2.0 * eps);
            assert!((numeric - P.gravity(&q)[i]).abs() < 1e-7, "joint {i}: {numeric} vs {}", P.gravity(&q)[i]);
        }
    }

    #[test]
    fn coriolis_makes_dm_minus_2c_skew() {
        // The passivity property: q'ᵀ (Ṁ − 2C) q' = 0, i.e. q'ᵀ C q' = ½ q'ᵀ Ṁ q'.
        let q = Vector2::new(0.4, 1.1);
        let dq = Vector2::new(-0.8, 2.3);
        let eps = 1e-7;
        let m_dot = (P.inertia(&(q + dq * eps)) - P.inertia(&(q - dq * eps))) / (2.0 * eps);
        let lhs = dq.dot(&P.coriolis(&q, &dq));
        let rhs = 0.5 * dq.dot(&(m_dot * dq));
        assert!((lhs - rhs).abs() < 1e-7, "{lhs} vs {rhs}");
    }

    #[test]
    fn inertia_matrix_is_positive_definite_everywhere() {
        for k in 0..64 {
            let q2 = k as f64 * 0.1;
            let m = P.inertia(&Vector2::new(0.0, q2));
            assert!(m[(0, 0)] > 0.0 && m.determinant() > 0.0);
        }
    }
}
