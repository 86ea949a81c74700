//! The benchmark's HQP verdict (`solvers::hqp::judge_hqp`: lexicographic optimality at the
//! result's own levels) on every singular class of the hierarchical families: hqp-ns's results
//! pass it, and the same results moved within the upper levels' null space, so that only the
//! last level is worse, fail it at the last level.

use dynamics::nalgebra::{DMatrix, DVector};
use problems::corpus::{Family, Problem};
use problems::singular::{generate, GenerateOptions};
use solvers::hqp::{judge_hqp, HqpCascade, NullspaceHqp};
use solvers::{Settings, Status, ToleranceProfile};

#[test]
fn the_verdict_passes_hqp_ns_and_fails_a_worse_last_level() {
    let mid = Settings::for_profile(ToleranceProfile::Mid);
    let mut moved = 0;
    for family in [Family::WbcHqp, Family::PlanHqp] {
        let instances = generate(&GenerateOptions {
            family,
            classes: Vec::new(),
            count: 1,
            seed: 11,
        })
        .unwrap();
        for inst in instances {
            let Problem::Hqp(hqp) = &inst.problem else {
                panic!("{} is an HQP", family.name())
            };
            let reference = HqpCascade::reference().solve(hqp);
            let mut sol = solvers::hqp::HqpSolution::empty();
            NullspaceHqp::new(mid.clone()).solve_into(hqp, &mut sol);
            assert_eq!(sol.status, Status::Solved, "{}", inst.id);
            let verdict = judge_hqp(hqp, &sol, &reference, ToleranceProfile::Mid);
            assert!(verdict.success, "{}: {verdict:?}", inst.id);
            // A direction w in the null space of every upper level's equality rows that the
            // last level's rows see: x + t w keeps the upper equality violations and makes the
            // last level worse by about 1 % of (1 + its violation).
            let n = hqp.n();
            let levels = hqp.levels();
            let last = levels.len() - 1;
            // Dense rows (to_dense is row-major).
            let upper: Vec<f64> = levels[..last].iter().flat_map(|l| l.a.to_dense()).collect();
            let m = upper.len() / n;
            let a_up = DMatrix::from_row_slice(m, n, &upper);
            let svd = a_up.clone().svd(false, true);
            let vt = svd.v_t.unwrap();
            let smax = svd.singular_values.max();
            let rank = svd
                .singular_values
                .iter()
                .filter(|&&s| s > 1e-9 * smax)
                .count();
            let a_last =
                DMatrix::from_row_slice(levels[last].a.nrows(), n, &levels[last].a.to_dense());
            // The null-space direction the last level sees most.
            let Some(w) = (rank..vt.nrows())
                .map(|i| vt.row(i).transpose())
                .max_by(|p, q| (&a_last * p).norm().total_cmp(&(&a_last * q).norm()))
                .filter(|w| (&a_last * w).norm() > 1e-6)
            else {
                continue;
            };
            let f = hqp.violations(&sol.x)[last];
            let aw = (&a_last * &w).norm();
            let t = (2.0 * 0.01 * (1.0 + f)).sqrt() / aw;
            let mut x = DVector::from_column_slice(&sol.x);
            // The sign that does not help the last level.
            let r = &a_last * &x - DVector::from_column_slice(&levels[last].b);
            let sign = if (&a_last * &w).dot(&r) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            x += sign * t * &w;
            let mut worse = sol.clone();
            worse.x = x.as_slice().to_vec();
            // Only when the move keeps the hard constraints and the upper inequality tasks.
            let before = hqp.violations(&sol.x);
            let after = hqp.violations(&worse.x);
            if hqp.hard_violation(&worse.x) > 1e-9
                || (0..last).any(|k| (after[k] - before[k]).abs() > 1e-9 * (1.0 + before[k]))
            {
                continue;
            }
            let verdict = judge_hqp(hqp, &worse, &reference, ToleranceProfile::Mid);
            assert!(!verdict.success, "{}: moved, {verdict:?}", inst.id);
            let c = verdict.lexicographic.conditional.as_ref().unwrap();
            assert_eq!(c.worse_at, Some(last), "{}: {c:?}", inst.id);
            moved += 1;
        }
    }
    assert!(moved >= 5, "only {moved} instances could be moved");
}
