//! Double-double accumulation: sums of products carried in two f64 words (Dekker's and
//! Knuth's error-free transformations, the product's error by a fused multiply-add), for the
//! few residuals that must be exact beyond the rounding of f64 — the last steps of an
//! iterative refinement whose residual cancels terms of size 1e9 to reach 1e-6, and the
//! duality gap of a point evaluated without the rounding of its evaluation.

/// A sum held as `hi + lo` with |lo| ≤ ulp(hi)/2 after [`DoubleDouble::value`]'s rounding;
/// the error of a sum of k terms is about k · 2⁻¹⁰⁴ of their largest, not 2⁻⁵³.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DoubleDouble {
    hi: f64,
    lo: f64,
}

impl DoubleDouble {
    /// The value `v`.
    pub fn new(v: f64) -> Self {
        Self { hi: v, lo: 0.0 }
    }

    /// Adds `v` (Knuth's two-sum: the rounding error of `hi + v` goes to `lo`).
    #[inline]
    pub fn add(&mut self, v: f64) {
        let s = self.hi + v;
        let b = s - self.hi;
        let err = (self.hi - (s - b)) + (v - b);
        self.hi = s;
        self.lo += err;
    }

    /// Adds a·b, the product's rounding error included (an fma gives it exactly).
    #[inline]
    pub fn add_prod(&mut self, a: f64, b: f64) {
        let p = a * b;
        self.add(p);
        self.lo += a.mul_add(b, -p);
    }

    /// The sum rounded to f64.
    #[inline]
    pub fn value(&self) -> f64 {
        self.hi + self.lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sum whose terms cancel to 17 orders of magnitude below them: f64 loses it, the
    /// double-double sum keeps it exactly.
    #[test]
    fn sums_beyond_the_rounding_of_f64() {
        let terms = [1e17, 3.0, -1e17, 1e-3];
        let plain: f64 = terms.iter().sum();
        assert_ne!(plain, 3.001);
        let mut s = DoubleDouble::default();
        terms.iter().for_each(|&t| s.add(t));
        assert_eq!(s.value(), 3.001);
        // (1 + 2⁻³⁰)² − 1 − 2⁻²⁹ = 2⁻⁶⁰, lost by the f64 product.
        let a = 1.0 + 2f64.powi(-30);
        let mut p = DoubleDouble::new(-1.0 - 2f64.powi(-29));
        p.add_prod(a, a);
        assert_eq!(p.value(), 2f64.powi(-60));
        assert_eq!(a * a - 1.0 - 2f64.powi(-29), 0.0);
    }
}
