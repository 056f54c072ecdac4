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
        let c2 = libm::cos(q[1]);
        let m22 = m2 * lc2 * lc2 + i2;
        let m12 = m22 + m2 * l1 * lc2 * c2;
        let m11 = m1 * lc1 * lc1 + i1 + m2 * (l1 * l1 + 2.0 * l1 * lc2 * c2) + m22;
        Matrix2::new(m11, m12, m12, m22)
    }

    /// The Coriolis matrix C(q, q') in Christoffel form (so that Ṁ − 2C is skew-symmetric).
    pub fn coriolis_matrix(&self, q: &Vector2<f64>, dq: &Vector2<f64>) -> Matrix2<f64> {
        let h = -self.m[1] * self.l[0] * self.lc[1] * libm::sin(q[1]);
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
        let c12 = libm::cos(q[0] + q[1]);
        let g2 = m2 * self.lc[1] * self.g * c12;
        Vector2::new((m1 * self.lc[0] + m2 * self.l[0]) * self.g * libm::cos(q[0]) + g2, g2)
    }

    /// Potential energy P(q) (zero with both links horizontal) plus the joints' elastic energy.
    pub fn potential(&self, q: &Vector2<f64>, theta: &Vector2<f64>) -> f64 {
        let [m1, m2] = self.m;
        let y1 = self.lc[0] * libm::sin(q[0]);
        let y2 = self.l[0] * libm::sin(q[0]) + self.lc[1] * libm::sin(q[0] + q[1]);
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

impl ArmParams {
    /// The Jacobian of [`ArmParams::derivatives`]: (∂f/∂y, ∂f/∂u), exact, for the state
    /// y = [q1, q2, q1', q2', θ1, θ2, θ1', θ2'] and the motor torques u.
    ///
    /// With q'' = M(q)⁻¹ r(y), r = −C(q, q')q' − g(q) − K(q − θ), each column z is
    /// ∂q''/∂z = M⁻¹ (∂r/∂z − (∂M/∂z) q''), and M depends on q2 only. Gravity enters through
    /// ∂g/∂q; the rotor side is linear: θ'' = (u + K(q − θ))/J.
    pub fn jacobian(&self, y: &[f64; 8], u: &Vector2<f64>) -> ([[f64; 8]; 8], [[f64; 2]; 8]) {
        let x = State::from_array(y);
        let [_, m2] = self.m;
        let [l1, _] = self.l;
        let [_, lc2] = self.lc;
        let [k1, k2] = self.k;
        let [j1, j2] = self.j;
        let (s2, c2) = libm::sincos(x.q[1]);
        let s12 = libm::sin(x.q[0] + x.q[1]);
        let (dq1, dq2) = (x.dq[0], x.dq[1]);
        // C(q, q')q' = (−h(2q1'q2' + q2'²), h q1'²) with h = m2·l1·lc2·sin q2.
        let h = m2 * l1 * lc2 * s2;
        let dh = m2 * l1 * lc2 * c2;
        // g = (a cos q1 + b cos(q1 + q2), b cos(q1 + q2)).
        let a = (self.m[0] * self.lc[0] + m2 * l1) * self.g;
        let b = m2 * lc2 * self.g;
        // ∂r/∂z for z over the state (columns 0..8); r does not depend on θ' or u.
        let mut dr = [[0.0; 8]; 2];
        dr[0][0] = a * libm::sin(x.q[0]) + b * s12 - k1;
        dr[0][1] = dh * (2.0 * dq1 * dq2 + dq2 * dq2) + b * s12;
        dr[0][2] = 2.0 * h * dq2;
        dr[0][3] = 2.0 * h * (dq1 + dq2);
        dr[0][4] = k1;
        dr[1][0] = b * s12;
        dr[1][1] = -dh * dq1 * dq1 + b * s12 - k2;
        dr[1][2] = -2.0 * h * dq1;
        dr[1][5] = k2;
        let m = self.inertia(&x.q);
        let (ddq, _) = self.accelerations(&x, u);
        // ∂M/∂q2 = −m2·l1·lc2·sin q2 · [[2, 1], [1, 0]].
        let dm_dq2 = Matrix2::new(-2.0 * m2 * l1 * lc2 * s2, -m2 * l1 * lc2 * s2, -m2 * l1 * lc2 * s2, 0.0);
        let chol = m.cholesky();
        let mut jac = [[0.0; 8]; 8];
        for z in 0..8 {
            let mut rhs = Vector2::new(dr[0][z], dr[1][z]);
            if z == 1 {
                rhs -= dm_dq2 * ddq;
            }
            let col = chol.as_ref().map(|c| c.solve(&rhs)).unwrap_or_else(|| Vector2::repeat(f64::NAN));
            jac[2][z] = col[0];
            jac[3][z] = col[1];
        }
        jac[0][2] = 1.0;
        jac[1][3] = 1.0;
        jac[4][6] = 1.0;
        jac[5][7] = 1.0;
        jac[6][0] = k1 / j1;
        jac[6][4] = -k1 / j1;
        jac[7][1] = k2 / j2;
        jac[7][5] = -k2 / j2;
        let mut input = [[0.0; 2]; 8];
        input[6][0] = 1.0 / j1;
        input[7][1] = 1.0 / j2;
        (jac, input)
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

    /// Central differences of `derivatives` against the analytic Jacobian, with gravity, at
    /// moving states away from any equilibrium (Coriolis terms and ∂M/∂q2 active).
    #[test]
    fn jacobian_matches_finite_differences() {
        for p in [P, ArmParams { g: 0.0, m: [2.0, 0.7], lc: [0.15, 0.3], ..P }] {
            for y in [
                [0.3, -1.1, 1.7, -2.4, 0.25, -1.05, 0.4, 3.0],
                [-0.8, 0.6, 0.9, 0.1, -0.3, 0.7, -0.5, 0.2],
                [0.1, 0.2, -0.9, 0.95, 0.6, -0.4, 0.3, -0.7],
            ] {
                let u = Vector2::new(0.8, -1.5);
                let (a, b) = p.jacobian(&y, &u);
                // Five-point central differences, order 4: with accelerations of order 10⁴ from the
                // stiff joints, a step of 1e-3 keeps both rounding (ε·|f|/h) and truncation
                // (h⁴·f⁽⁵⁾) errors near 1e-10.
                let eps = 1e-3;
                let stencil = |f: &dyn Fn(f64) -> [f64; 8], i: usize| {
                    (-f(2.0 * eps)[i] + 8.0 * f(eps)[i] - 8.0 * f(-eps)[i] + f(-2.0 * eps)[i]) / (12.0 * eps)
                };
                let close = |analytic: f64, fd: f64| (analytic - fd).abs() <= 1e-7 * analytic.abs().max(1.0);
                for j in 0..8 {
                    let f = |by: f64| {
                        let mut z = y;
                        z[j] += by;
                        p.derivatives(&z, &u)
                    };
                    for (i, row) in a.iter().enumerate() {
                        let numeric = stencil(&f, i);
                        assert!(close(row[j], numeric), "A[{i}][{j}] = {} vs {numeric}", row[j]);
                    }
                }
                for j in 0..2 {
                    let f = |by: f64| {
                        let mut v = u;
                        v[j] += by;
                        p.derivatives(&y, &v)
                    };
                    for (i, row) in b.iter().enumerate() {
                        assert!(close(row[j], stencil(&f, i)), "B[{i}][{j}]");
                    }
                }
            }
        }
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
