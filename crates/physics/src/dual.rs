//! The scalars the generic chain (`chain`) computes with: `f64`, and `Dual`, a forward-mode dual
//! number (a value and one directional derivative), so that one pass of the same code gives a
//! directional derivative, exact to rounding.
//!
//! Written here rather than taken from a crate because the transcendental functions must be the
//! pure-Rust `libm` ones, which give the same bits on every platform (clippy.toml); a dual-number
//! crate calls f64's methods, i.e. the C runtime's.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// What the chain's algorithms need of a number.
pub trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// A constant (its derivative is zero).
    fn cst(x: f64) -> Self;
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
    /// The value (a dual number's real part).
    fn re(self) -> f64;
}

impl Scalar for f64 {
    fn cst(x: f64) -> f64 {
        x
    }
    fn sin_cos(self) -> (f64, f64) {
        libm::sincos(self)
    }
    fn re(self) -> f64 {
        self
    }
}

/// re + eps·ε with ε² = 0: eps carries the derivative along one direction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dual {
    pub re: f64,
    pub eps: f64,
}

impl Dual {
    pub const fn new(re: f64, eps: f64) -> Dual {
        Dual { re, eps }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual::new(self.re + o.re, self.eps + o.eps)
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual::new(self.re - o.re, self.eps - o.eps)
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual::new(self.re * o.re, self.re * o.eps + self.eps * o.re)
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        let q = self.re / o.re;
        Dual::new(q, (self.eps - q * o.eps) / o.re)
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual::new(-self.re, -self.eps)
    }
}

impl Scalar for Dual {
    fn cst(x: f64) -> Dual {
        Dual::new(x, 0.0)
    }
    fn sin_cos(self) -> (Dual, Dual) {
        let (s, c) = libm::sincos(self.re);
        (Dual::new(s, c * self.eps), Dual::new(c, -s * self.eps))
    }
    fn re(self) -> f64 {
        self.re
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<T: Scalar>(x: T) -> T {
        let (s, c) = (x * x).sin_cos();
        (s * x + T::cst(3.0)) / (c + T::cst(2.0)) - x
    }

    #[test]
    fn derivative_of_a_composite_function() {
        for x in [-1.3, 0.0, 0.4, 2.2] {
            let d = f(Dual::new(x, 1.0));
            assert_eq!(d.re, f(x));
            let h = 1e-4;
            let numeric = (-f(x + 2.0 * h) + 8.0 * f(x + h) - 8.0 * f(x - h) + f(x - 2.0 * h)) / (12.0 * h);
            assert!((d.eps - numeric).abs() < 1e-9, "{x}: {} vs {numeric}", d.eps);
        }
    }
}
