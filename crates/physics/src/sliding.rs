//! The switching function of the variable-structure laws (paper 2, eqs. 5–8; docs/model.md §5),
//! shared by the single-link controller's sliding mode and the 2-link arm controller.

/// sat(y): y clipped to [−1, 1].
pub fn sat(y: f64) -> f64 {
    y.clamp(-1.0, 1.0)
}

/// sgn(y) with sgn(0) = 0.
pub fn sgn(y: f64) -> f64 {
    if y > 0.0 {
        1.0
    } else if y < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// sat(s/φ) with a boundary layer φ > 0; the pure switching law sgn(s) for φ = 0.
pub fn switching(s: f64, phi: f64) -> f64 {
    if phi > 0.0 {
        sat(s / phi)
    } else {
        sgn(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_layer_versus_sign() {
        assert_eq!(switching(0.05, 0.1), 0.5);
        assert_eq!(switching(5.0, 0.1), 1.0);
        assert_eq!(switching(-5.0, 0.1), -1.0);
        assert_eq!(switching(-1e-9, 0.0), -1.0);
        assert_eq!(switching(2.0, 0.0), 1.0);
        assert_eq!(switching(0.0, 0.0), 0.0);
        assert_eq!(sat(-3.0), -1.0);
        assert_eq!(sgn(0.0), 0.0);
    }
}
