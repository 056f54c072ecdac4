//! Exact steps of linear time-invariant models.
//!
//! A model that is linear at its current parameters, dx/dt = A·x + c with c constant over a
//! step (B·u with the inputs held, plus any constant term), moves over a step of length h as
//!
//! ```text
//! x(t + h) = Φ·x(t) + Γ·c,   Φ = e^{A·h},   Γ = ∫₀ʰ e^{A·s} ds
//! ```
//!
//! with no truncation error at all: only the rounding of Φ, Γ and of the product. Φ and Γ are
//! computed once per (h, A) and kept in the instance's [`StepCache`], which belongs to no FMU
//! state and is never serialized: it is a pure function of its key, so a restored state steps
//! with the same bits whether its entry is still there or is computed again.
//!
//! The matrix functions are computed by balancing A (a diagonal similarity by powers of two),
//! then by scaling and squaring: h is halved s times, until
//! ‖A‖₁·τ ≤ 1/2 with τ = h/2^s; there the Taylor series of e^{Aτ} and of τ·φ₁(Aτ) = Σ (Aτ)^k τ/(k+1)!
//! are summed to 20 terms (the first term left out is below 2^-21/21! ≈ 1e-26 relative), and the
//! step is doubled back s times with the exact identities
//!
//! ```text
//! Φ(2τ) = Φ(τ)²,   Γ(2τ) = Γ(τ) + Φ(τ)·Γ(τ)
//! ```
//!
//! (the second because ∫₀^{2τ} = ∫₀^τ + e^{Aτ}·∫₀^τ). Only +, × and / by constants: the same
//! bits on every platform.

// Matrix code: the loops index rows and columns of several matrices at once.
#![allow(clippy::needless_range_loop)]

/// The model as dx/dt = A·x + c over the coming step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine<const N: usize> {
    pub a: [[f64; N]; N],
    pub c: [f64; N],
}

type Matrix<const N: usize> = [[f64; N]; N];

fn identity<const N: usize>() -> Matrix<N> {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
}

fn product<const N: usize>(p: &Matrix<N>, q: &Matrix<N>) -> Matrix<N> {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut s = 0.0;
            for k in 0..N {
                s += p[i][k] * q[k][j];
            }
            s
        })
    })
}

/// A diagonal similarity D⁻¹·A·D with powers of two in D (so exactly, without rounding) that
/// makes each row's and column's off-diagonal 1-norms about equal (Parlett & Reinsch's
/// balancing, as LAPACK's dgebal does it without permutations); the balanced matrix and D.
/// States of different units (angles and velocities) give matrices whose entries span orders
/// of magnitude: balanced, their norm is close to their spectral radius, so the series below
/// needs fewer squarings and loses less to rounding.
fn balance<const N: usize>(a: &Matrix<N>) -> (Matrix<N>, [f64; N]) {
    let mut b = *a;
    let mut d = [1.0; N];
    for _sweep in 0..64 {
        let mut converged = true;
        for i in 0..N {
            let column: f64 = (0..N).filter(|&j| j != i).map(|j| b[j][i].abs()).sum();
            let row: f64 = (0..N).filter(|&j| j != i).map(|j| b[i][j].abs()).sum();
            if column == 0.0 || row == 0.0 {
                continue;
            }
            let (mut c, mut f) = (column, 1.0);
            while c < row / 2.0 {
                c *= 4.0;
                f *= 2.0;
            }
            while c >= row * 2.0 {
                c /= 4.0;
                f /= 2.0;
            }
            if (c + row / f) < 0.95 * (column + row) {
                converged = false;
                d[i] *= f;
                for j in 0..N {
                    b[j][i] *= f;
                    b[i][j] /= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    (b, d)
}

/// Φ = e^{A·h} and Γ = ∫₀ʰ e^{A·s} ds (module documentation), of the balanced A, scaled back.
pub fn transition<const N: usize>(a: &Matrix<N>, h: f64) -> (Matrix<N>, Matrix<N>) {
    let (b, d) = balance(a);
    let (phi, gamma) = series(&b, h);
    let back = |m: &Matrix<N>| -> Matrix<N> { std::array::from_fn(|i| std::array::from_fn(|j| d[i] * m[i][j] / d[j])) };
    (back(&phi), back(&gamma))
}

fn series<const N: usize>(a: &Matrix<N>, h: f64) -> (Matrix<N>, Matrix<N>) {
    const TERMS: usize = 20;
    let norm = (0..N).map(|j| (0..N).map(|i| a[i][j].abs()).sum::<f64>()).fold(0.0, f64::max);
    let mut squarings = 0;
    let mut tau = h;
    while norm * tau > 0.5 && squarings < 1100 {
        tau *= 0.5;
        squarings += 1;
    }
    let at: Matrix<N> = std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] * tau));
    // Horner: e^{X} = I + X(I + X/2(I + X/3(...))), φ₁(X) = I + X/2(I + X/3(I + ...)).
    let eye = identity::<N>();
    let (mut e, mut phi1) = (eye, eye);
    for k in (1..=TERMS).rev() {
        let next_e = product(&at, &e);
        let next_phi = product(&at, &phi1);
        e = std::array::from_fn(|i| std::array::from_fn(|j| eye[i][j] + next_e[i][j] / k as f64));
        phi1 = std::array::from_fn(|i| std::array::from_fn(|j| eye[i][j] + next_phi[i][j] / (k + 1) as f64));
    }
    let mut phi = e;
    let mut gamma: Matrix<N> = std::array::from_fn(|i| std::array::from_fn(|j| phi1[i][j] * tau));
    for _ in 0..squarings {
        let pg = product(&phi, &gamma);
        gamma = std::array::from_fn(|i| std::array::from_fn(|j| gamma[i][j] + pg[i][j]));
        phi = product(&phi, &phi);
    }
    (phi, gamma)
}

/// Φ and Γ of the last (h, A) an instance stepped with. Part of the instance, not of its
/// state: FMU states neither hold nor restore it.
#[derive(Clone, Debug, Default)]
pub struct StepCache {
    /// h, A, Φ, Γ, row by row (1 + 3·N² values), empty before the first exact step.
    data: Vec<f64>,
    /// How often Φ and Γ were computed (for tests and benchmarks).
    pub computed: u64,
}

impl StepCache {
    /// x + the exact step of length `h` of `model`: Φ·x + Γ·c.
    pub fn step<const N: usize>(&mut self, model: &Affine<N>, x: &[f64; N], h: f64) -> [f64; N] {
        let n2 = N * N;
        let hit = self.data.len() == 1 + 3 * n2
            && self.data[0].to_bits() == h.to_bits()
            && model.a.iter().flatten().zip(&self.data[1..=n2]).all(|(a, b)| a.to_bits() == b.to_bits());
        if !hit {
            let (phi, gamma) = transition(&model.a, h);
            self.data.clear();
            self.data.push(h);
            self.data.extend(model.a.iter().flatten());
            self.data.extend(phi.iter().flatten());
            self.data.extend(gamma.iter().flatten());
            self.computed += 1;
        }
        let at = |block: usize, i: usize, j: usize| self.data[1 + block * n2 + i * N + j];
        std::array::from_fn(|i| {
            let mut s = 0.0;
            for j in 0..N {
                s += at(1, i, j) * x[j] + at(2, i, j) * model.c[j];
            }
            s
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The harmonic oscillator x'' = −ω² x: Φ is a rotation, Γ its integral, in closed form.
    #[test]
    fn oscillator_in_closed_form() {
        for (w, h) in [(1.0, 0.1), (116.7, 1e-3), (116.7, 0.25), (3.0, 40.0)] {
            let a = [[0.0, 1.0], [-w * w, 0.0]];
            let (phi, gamma) = transition(&a, h);
            let (s, c) = (libm::sin(w * h), libm::cos(w * h));
            let want_phi = [[c, s / w], [-w * s, c]];
            let want_gamma = [[s / w, (1.0 - c) / (w * w)], [c - 1.0, s / w]];
            for i in 0..2 {
                for j in 0..2 {
                    let scale = want_phi[i][j].abs().max(1.0) * (1.0 + w * h);
                    assert!((phi[i][j] - want_phi[i][j]).abs() <= 1e-13 * scale, "Φ {w} {h}: {phi:?}");
                    let scale = want_gamma[i][j].abs().max(h) * (1.0 + w * h);
                    assert!((gamma[i][j] - want_gamma[i][j]).abs() <= 1e-13 * scale, "Γ {w} {h}: {gamma:?}");
                }
            }
        }
    }

    /// A nilpotent A (a double integrator): the series ends, Φ = I + A h, Γ = I h + A h²/2.
    #[test]
    fn double_integrator_exactly() {
        let (phi, gamma) = transition(&[[0.0, 1.0], [0.0, 0.0]], 0.3);
        assert_eq!(phi, [[1.0, 0.3], [0.0, 1.0]]);
        assert!((gamma[0][1] - 0.045).abs() < 1e-17 && gamma[0][0] == 0.3 && gamma[1][1] == 0.3 && gamma[1][0] == 0.0);
    }

    #[test]
    fn the_cache_recomputes_exactly_when_h_or_a_changes() {
        let mut cache = StepCache::default();
        let mut model = Affine { a: [[0.0, 1.0], [-4.0, -0.1]], c: [0.0, 1.0] };
        let x = [0.3, -0.2];
        let first = cache.step(&model, &x, 1e-3);
        assert_eq!(cache.step(&model, &x, 1e-3), first);
        model.c = [0.0, 2.0];
        cache.step(&model, &x, 1e-3);
        assert_eq!(cache.computed, 1, "c is not part of the key");
        cache.step(&model, &x, 2e-3);
        model.a[1][1] = -0.2;
        cache.step(&model, &x, 2e-3);
        assert_eq!(cache.computed, 3);
        // A fresh cache (a restored state on another instance) gives the same bits.
        model.c = [0.0, 1.0];
        model.a[1][1] = -0.1;
        assert_eq!(StepCache::default().step(&model, &x, 1e-3), first);
    }
}
