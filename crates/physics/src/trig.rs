//! sin near a known angle, for the stages of one integrator step.
//!
//! DOP853 evaluates the plant twelve times per step at angles within a few milliradians of the
//! step's start, and libm's sin (its argument reduction beyond π/4 included) was some 40 % of a
//! gravity plant's step. [`SinNear`] takes sin and cos once at the anchor a and then, for
//! |x − a| ≤ [`REACH`], uses sin(a + d) = sin a · cos d + cos a · sin d with sin d and cos d from
//! their Taylor polynomials; farther away it calls libm. Only IEEE arithmetic and libm, so the
//! same bits on every platform.
//!
//! Accuracy: with |d| ≤ 1/16 the polynomials' truncation errors are below 1.4e-21·|d| (sin, to
//! d⁹) and 2.5e-19 (cos, to d⁸), so the result is within a few rounding errors of 1 of the
//! exact sine: an absolute error of a few 1e-16, which is what a torque term needs (libm's is
//! below one ulp of the result, smaller only where sin x itself is tiny).

/// How far from the anchor the polynomials are used.
pub const REACH: f64 = 1.0 / 16.0;

/// sin and cos at an anchor angle, and sin near it.
#[derive(Clone, Copy, Debug)]
pub struct SinNear {
    at: f64,
    sin: f64,
    cos: f64,
}

impl SinNear {
    pub fn new(at: f64) -> SinNear {
        let (sin, cos) = libm::sincos(at);
        SinNear { at, sin, cos }
    }

    /// sin x: by the anchor's sin and cos for |x − a| ≤ [`REACH`] (the anchor itself exactly:
    /// libm's value), else libm's.
    pub fn sin(&self, x: f64) -> f64 {
        let d = x - self.at;
        if d.is_nan() || d.abs() > REACH {
            return libm::sin(x); // also NaN and infinities (d is then NaN)
        }
        let d2 = d * d;
        let sin_d = d * (1.0 + d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0 + d2 * (1.0 / 362_880.0)))));
        let cos_d = 1.0 + d2 * (-0.5 + d2 * (1.0 / 24.0 + d2 * (-1.0 / 720.0 + d2 * (1.0 / 40_320.0))));
        self.sin * cos_d + self.cos * sin_d
    }
}

#[cfg(test)]
mod tests {
    use super::{SinNear, REACH};

    /// sin in double-double arithmetic is out of reach here; instead the exact sine of x is
    /// bracketed by libm's (within one ulp) and our value must lie within 8e-16 of it.
    #[test]
    fn near_the_anchor_it_is_libm_s_sine_to_a_few_rounding_errors() {
        let mut worst = 0.0f64;
        for i in 0..=400 {
            let at = -7.0 + 14.0 * f64::from(i) / 400.0;
            let near = SinNear::new(at);
            assert_eq!(near.sin(at), libm::sin(at), "the anchor itself");
            for j in -200..=200 {
                let x = at + REACH * f64::from(j) / 200.0;
                let diff = (near.sin(x) - libm::sin(x)).abs();
                worst = worst.max(diff);
            }
        }
        assert!(worst <= 8e-16, "worst difference from libm {worst:e}");
    }

    #[test]
    fn farther_away_and_for_non_finite_angles_it_is_libm_s() {
        let near = SinNear::new(0.5);
        for x in [0.5 + 2.0 * REACH, -3.0, 100.0, 1e6] {
            assert_eq!(near.sin(x), libm::sin(x));
        }
        assert!(near.sin(f64::NAN).is_nan() && near.sin(f64::INFINITY).is_nan());
    }
}
