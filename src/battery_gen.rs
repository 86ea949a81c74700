//! The robustness battery's problems: seeded random QPs of at most 30 variables in the shapes
//! that break solvers, each with the status its construction implies.
//!
//! Problem `k` of seed `s` is drawn from its own generator (seeded with `s` and `k`), so any
//! problem can be made again alone, and its class is `CLASSES[k % 8]`:
//!
//! | class | construction | status by construction |
//! | --- | --- | --- |
//! | `feasible` | [`RandomQpSpec::strictly_convex`] (P ≻ 0, dependent equality rows, some bounds) | solved |
//! | `primal-infeasible` | a feasible problem plus the pair gᵀx ≤ c, −gᵀx ≤ −c − δ (δ ∈ [0.1, 1]) | primal infeasible |
//! | `dual-infeasible` | P = BBᵀ with Bᵀd = 0 for a direction d, q = −d + Pw, rows of G with Gd ≤ 0, rows of A with Ad = 0, no bounds: unbounded along d | dual infeasible |
//! | `degenerate` | P ≻ 0, q = −Px* so x* is the unconstrained minimiser, and every inequality (each row twice) active at x*: weakly active rows with zero multipliers, dependent active rows | solved (x = x*) |
//! | `rank-deficient-a` | strictly convex, a third of the equality rows combinations of the others | solved |
//! | `semidefinite-p` | [`RandomQpSpec::semidefinite`] (P of rank n/2, boxed) | solved |
//! | `huge-scale` | a feasible problem with P, q × 10⁶ and G, h, A, b × 10³ | solved |
//! | `tiny-scale` | a feasible problem with P, q × 10⁻⁶ and G, h, A, b × 10⁻³ | solved |

use solvers::random::{RandomQpSpec, Rng};
use solvers::{CscMatrix, Qp, Status};

/// The classes, in the order problem indices cycle through them.
pub const CLASSES: [&str; 8] = [
    "feasible",
    "primal-infeasible",
    "dual-infeasible",
    "degenerate",
    "rank-deficient-a",
    "semidefinite-p",
    "huge-scale",
    "tiny-scale",
];

/// Largest number of variables.
pub const MAX_N: usize = 30;

/// One battery problem.
pub struct BatteryQp {
    /// Name (`battery-<seed>-<k>`).
    pub name: String,
    /// Class.
    pub class: &'static str,
    /// The status its construction implies.
    pub expected: Status,
    /// The problem.
    pub qp: Qp,
}

fn dense_rows(m: &CscMatrix) -> Vec<Vec<f64>> {
    m.to_rows()
}

fn scaled(qp: &Qp, obj: f64, rows: f64) -> Result<Qp, String> {
    let (p, q, g, h, a, b, lb, ub) = qp.clone().into_parts();
    let mut p = p;
    p.values_mut().iter_mut().for_each(|v| *v *= obj);
    let mut g = g;
    g.values_mut().iter_mut().for_each(|v| *v *= rows);
    let mut a = a;
    a.values_mut().iter_mut().for_each(|v| *v *= rows);
    let s = |v: Vec<f64>, f: f64| -> Vec<f64> { v.into_iter().map(|x| x * f).collect() };
    Qp::builder(p, s(q, obj))
        .inequalities(g, s(h, rows))
        .equalities(a, s(b, rows))
        .bounds(lb, ub)
        .build()
        .map_err(|e| e.to_string())
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Makes problem `k` of seed `seed`.
pub fn battery_qp(seed: u64, k: usize) -> Result<BatteryQp, String> {
    let mut rng = Rng::new(
        seed.wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(k as u64)
            .wrapping_mul(0xBF58_476D_1CE4_E5B9)
            ^ 0x94D0_49BB_1331_11EB,
    );
    let class = CLASSES[k % CLASSES.len()];
    let n = 2 + rng.below(MAX_N - 1);
    let err = |e: solvers::QpError| e.to_string();
    let (qp, expected) = match class {
        "feasible" => (
            RandomQpSpec::strictly_convex(n).generate(&mut rng).0,
            Status::Solved,
        ),
        "primal-infeasible" => {
            let (qp, _) = RandomQpSpec::strictly_convex(n).generate(&mut rng);
            let (p, q, g, h, a, b, lb, ub) = qp.into_parts();
            let mut rows = dense_rows(&g);
            let mut h = h;
            let row: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let c = rng.normal();
            let delta = rng.range(0.1, 1.0);
            rows.push(row.clone());
            h.push(c);
            rows.push(row.iter().map(|v| -v).collect());
            h.push(-c - delta);
            let g = CscMatrix::from_rows(n, &rows).map_err(err)?;
            (
                Qp::builder(p, q)
                    .inequalities(g, h)
                    .equalities(a, b)
                    .bounds(lb, ub)
                    .build()
                    .map_err(err)?,
                Status::PrimalInfeasible,
            )
        }
        "dual-infeasible" => {
            let d: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let dd = dot(&d, &d);
            let r = rng.below(n); // rank of P: 0 … n−1
            let mut bcols: Vec<Vec<f64>> = (0..r)
                .map(|_| (0..n).map(|_| rng.normal()).collect())
                .collect();
            for c in &mut bcols {
                let t = dot(c, &d) / dd;
                c.iter_mut().zip(&d).for_each(|(v, di)| *v -= t * di);
            }
            let mut p = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    p[i * n + j] = bcols.iter().map(|c| c[i] * c[j]).sum();
                }
            }
            let w: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let q: Vec<f64> = (0..n)
                .map(|i| -d[i] + (0..n).map(|j| p[i * n + j] * w[j]).sum::<f64>())
                .collect();
            let x0: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let mut g_rows = Vec::new();
            let mut h = Vec::new();
            for _ in 0..n / 2 {
                let mut g: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
                if dot(&g, &d) > 0.0 {
                    g.iter_mut().for_each(|v| *v = -*v);
                }
                h.push(dot(&g, &x0) + rng.range(0.0, 1.0));
                g_rows.push(g);
            }
            let mut a_rows = Vec::new();
            let mut b = Vec::new();
            for _ in 0..n / 4 {
                let mut a: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
                let t = dot(&a, &d) / dd;
                a.iter_mut().zip(&d).for_each(|(v, di)| *v -= t * di);
                b.push(dot(&a, &x0));
                a_rows.push(a);
            }
            (
                Qp::builder(CscMatrix::from_dense(n, n, &p).map_err(err)?, q)
                    .inequalities(CscMatrix::from_rows(n, &g_rows).map_err(err)?, h)
                    .equalities(CscMatrix::from_rows(n, &a_rows).map_err(err)?, b)
                    .build()
                    .map_err(err)?,
                Status::DualInfeasible,
            )
        }
        "degenerate" => {
            let base = RandomQpSpec {
                n_eq: 0,
                n_dependent: 0,
                bounded_fraction: 0.0,
                ..RandomQpSpec::strictly_convex(n)
            };
            let (qp, _) = base.generate(&mut rng);
            let (p, _, _, _, _, _, _, _) = qp.into_parts();
            let xs: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let mut q = vec![0.0; n];
            p.mul_add(-1.0, &xs, &mut q);
            let mut g_rows = Vec::new();
            let mut h = Vec::new();
            for _ in 0..(n / 2).max(1) {
                let g: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
                let v = dot(&g, &xs);
                // Each row twice, the second a positive multiple: dependent active rows.
                let c = rng.range(0.5, 2.0);
                g_rows.push(g.clone());
                h.push(v);
                g_rows.push(g.iter().map(|x| x * c).collect());
                h.push(v * c);
            }
            (
                Qp::builder(p, q)
                    .inequalities(CscMatrix::from_rows(n, &g_rows).map_err(err)?, h)
                    .build()
                    .map_err(err)?,
                Status::Solved,
            )
        }
        "rank-deficient-a" => {
            let spec = RandomQpSpec {
                n_eq: (n / 3).max(1),
                n_dependent: (n / 3).max(1),
                ..RandomQpSpec::strictly_convex(n)
            };
            (spec.generate(&mut rng).0, Status::Solved)
        }
        "semidefinite-p" => (
            RandomQpSpec::semidefinite(n).generate(&mut rng).0,
            Status::Solved,
        ),
        "huge-scale" => (
            scaled(
                &RandomQpSpec::strictly_convex(n).generate(&mut rng).0,
                1e6,
                1e3,
            )?,
            Status::Solved,
        ),
        "tiny-scale" => (
            scaled(
                &RandomQpSpec::strictly_convex(n).generate(&mut rng).0,
                1e-6,
                1e-3,
            )?,
            Status::Solved,
        ),
        _ => unreachable!("CLASSES holds the classes matched above"),
    };
    Ok(BatteryQp {
        name: format!("battery-{seed}-{k:05}"),
        class,
        expected,
        qp,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use solvers::{solve_once, solver_by_name, Settings, ToleranceProfile};

    #[test]
    fn problems_are_reproducible_one_by_one_and_small() {
        for k in 0..16 {
            let a = battery_qp(7, k).unwrap();
            let b = battery_qp(7, k).unwrap();
            assert!(crate::problem_run::same_qp(&a.qp, &b.qp));
            assert_eq!(a.class, CLASSES[k % 8]);
            assert!(a.qp.n() >= 2 && a.qp.n() <= MAX_N);
        }
        assert!(!crate::problem_run::same_qp(
            &battery_qp(7, 0).unwrap().qp,
            &battery_qp(8, 0).unwrap().qp
        ));
    }

    /// Clarabel, tight, confirms the status each construction implies.
    #[test]
    fn constructions_have_the_status_they_claim() {
        let settings = Settings::for_profile(ToleranceProfile::High);
        for k in 0..24 {
            let b = battery_qp(3, k).unwrap();
            let sol = solve_once(solver_by_name("clarabel").unwrap(), &b.qp, &settings).unwrap();
            assert_eq!(sol.status, b.expected, "{} ({})", b.name, b.class);
        }
    }
}
