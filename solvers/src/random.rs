//! Seeded random QPs for tests and benchmarks, with a small deterministic generator of our own
//! (SplitMix64), so that a seed gives the same problem on every platform and crate version.

use crate::{CscMatrix, Qp};

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny, fast, deterministic generator.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
}

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed ^ 0x9E37_79B9_7F4A_7C15,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform integer in [0, n).
    pub fn below(&mut self, n: usize) -> usize {
        (self.uniform() * n as f64) as usize % n.max(1)
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(f64::MIN_POSITIVE);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// What a random QP looks like. Every problem is feasible by construction (a random point x₀
/// satisfies all constraints) and bounded (a semidefinite P comes with box bounds on every
/// variable).
#[derive(Clone, Debug, PartialEq)]
pub struct RandomQpSpec {
    /// Variables.
    pub n: usize,
    /// Independent equality rows.
    pub n_eq: usize,
    /// Extra equality rows that are linear combinations of the independent ones.
    pub n_dependent: usize,
    /// Inequality rows.
    pub n_ineq: usize,
    /// Rank of P (P = M Mᵀ with M of this many columns, plus `ridge` I): `n` and `ridge > 0`
    /// give a positive definite P, less a semidefinite one.
    pub rank: usize,
    /// Multiple of the identity added to P.
    pub ridge: f64,
    /// Density of the constraint rows.
    pub density: f64,
    /// Fraction of variables with bounds (all of them when P is singular).
    pub bounded_fraction: f64,
}

impl RandomQpSpec {
    /// A strictly convex problem of `n` variables with `n/4` equalities (one dependent) and
    /// `n/2` inequalities.
    pub fn strictly_convex(n: usize) -> Self {
        Self {
            n,
            n_eq: n / 4,
            n_dependent: usize::from(n >= 4),
            n_ineq: n / 2,
            rank: n,
            ridge: 1e-2,
            density: 0.3,
            bounded_fraction: 0.3,
        }
    }

    /// A semidefinite problem (P of rank n/2) with dependent equality rows and boxed variables.
    pub fn semidefinite(n: usize) -> Self {
        Self {
            rank: n / 2,
            ridge: 0.0,
            n_dependent: (n / 8).max(1),
            bounded_fraction: 1.0,
            ..Self::strictly_convex(n)
        }
    }

    /// Draws a problem; returns it with the feasible point x₀ used to build it.
    pub fn generate(&self, rng: &mut Rng) -> (Qp, Vec<f64>) {
        let n = self.n;
        let x0: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        // P = M Mᵀ + ridge I (dense).
        let m: Vec<f64> = (0..n * self.rank)
            .map(|_| rng.normal() / (self.rank.max(1) as f64).sqrt())
            .collect();
        let mut p = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                let mut v: f64 = (0..self.rank)
                    .map(|k| m[i * self.rank + k] * m[j * self.rank + k])
                    .sum();
                if i == j {
                    v += self.ridge;
                }
                p[i * n + j] = v;
                p[j * n + i] = v;
            }
        }
        let q: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let sparse_row = |rng: &mut Rng| -> Vec<f64> {
            let mut r: Vec<f64> = (0..n)
                .map(|_| {
                    if rng.uniform() < self.density {
                        rng.normal()
                    } else {
                        0.0
                    }
                })
                .collect();
            let k = rng.below(n);
            if r.iter().all(|v| *v == 0.0) {
                r[k] = 1.0;
            }
            r
        };
        let mut a_rows: Vec<Vec<f64>> = (0..self.n_eq).map(|_| sparse_row(rng)).collect();
        let n_dependent = if self.n_eq > 0 { self.n_dependent } else { 0 };
        for _ in 0..n_dependent {
            // A combination of two independent rows (or a multiple of one).
            let i = rng.below(self.n_eq);
            let j = rng.below(self.n_eq);
            let (ci, cj) = (
                rng.range(0.5, 2.0),
                if i == j { 0.0 } else { rng.range(-1.0, 1.0) },
            );
            let row: Vec<f64> = (0..n)
                .map(|k| ci * a_rows[i][k] + cj * a_rows[j][k])
                .collect();
            a_rows.push(row);
        }
        let dot = |r: &[f64], x: &[f64]| r.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
        let b: Vec<f64> = a_rows.iter().map(|r| dot(r, &x0)).collect();
        let g_rows: Vec<Vec<f64>> = (0..self.n_ineq).map(|_| sparse_row(rng)).collect();
        let h: Vec<f64> = g_rows
            .iter()
            .map(|r| {
                dot(r, &x0)
                    + if rng.uniform() < 0.5 {
                        0.0
                    } else {
                        rng.range(0.0, 1.0)
                    }
            })
            .collect();
        let all_bounded = self.rank < n || self.ridge <= 0.0;
        let mut lb = vec![f64::NEG_INFINITY; n];
        let mut ub = vec![f64::INFINITY; n];
        for i in 0..n {
            if all_bounded || rng.uniform() < self.bounded_fraction {
                lb[i] = x0[i] - rng.range(0.2, 2.0);
                ub[i] = x0[i] + rng.range(0.2, 2.0);
            }
        }
        let qp = Qp::builder(CscMatrix::from_dense(n, n, &p).expect("square"), q)
            .equalities(CscMatrix::from_rows(n, &a_rows).expect("rows of n"), b)
            .inequalities(CscMatrix::from_rows(n, &g_rows).expect("rows of n"), h)
            .bounds(lb, ub)
            .build()
            .expect("a generated problem is valid");
        (qp, x0)
    }
}

/// A drifting sequence for warm-start studies: a seeded strictly convex problem of `n`
/// variables whose q and h move along slow sinusoids (phases drawn once from the seed), one
/// problem per step. h only grows above its base value, so the base problem's feasible point
/// stays feasible at every step.
pub fn drifting_sequence(n: usize, steps: usize, seed: u64) -> Vec<Qp> {
    let mut rng = Rng::new(seed);
    let (base, _) = RandomQpSpec::strictly_convex(n).generate(&mut rng);
    let phases: Vec<f64> = (0..base.n() + base.n_ineq())
        .map(|_| rng.range(0.0, std::f64::consts::TAU))
        .collect();
    (0..steps)
        .map(|k| {
            let mut qp = base.clone();
            let t = k as f64 * 0.05;
            let q: Vec<f64> = base
                .q()
                .iter()
                .zip(&phases)
                .map(|(v, p)| v + 0.3 * (t + p).sin())
                .collect();
            qp.set_q(&q).expect("q stays finite");
            let h: Vec<f64> = base
                .h()
                .iter()
                .zip(&phases[base.n()..])
                .map(|(v, p)| v + 0.05 * (1.0 + (0.7 * t + p).sin()))
                .collect();
            qp.set_h(&h).expect("h stays valid");
            qp
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generator_is_deterministic_and_uniformish() {
        let a: Vec<u64> = (0..5)
            .map({
                let mut r = Rng::new(7);
                move |_| r.next_u64()
            })
            .collect();
        let b: Vec<u64> = (0..5)
            .map({
                let mut r = Rng::new(7);
                move |_| r.next_u64()
            })
            .collect();
        assert_eq!(a, b);
        let mut r = Rng::new(1);
        let mean = (0..10_000).map(|_| r.uniform()).sum::<f64>() / 10_000.0;
        assert!((mean - 0.5).abs() < 0.02);
    }

    #[test]
    fn random_problems_are_feasible_at_x0() {
        let mut rng = Rng::new(3);
        for spec in [
            RandomQpSpec::strictly_convex(12),
            RandomQpSpec::semidefinite(12),
        ] {
            let (qp, x0) = spec.generate(&mut rng);
            let m = crate::compute_metrics(
                &qp,
                &x0,
                &vec![0.0; qp.n_eq()],
                &vec![0.0; qp.n_ineq()],
                &vec![0.0; qp.n()],
            );
            assert!(m.primal_residual < 1e-12, "{}", m.primal_residual);
            assert_eq!(qp.n_eq(), spec.n_eq + spec.n_dependent);
        }
    }
}
