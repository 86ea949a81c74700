//! The nested null-space HQP method (`hqp-ns`) on every singular class of the hierarchical
//! families: lexicographically optimal against the reference cascade at the mid profile
//! (where the reference itself solves), also when it is solved again from its own hot start,
//! and reachable by name through the cascade constructor.

use problems::corpus::{Family, Problem};
use problems::singular::{generate, GenerateOptions};
use solvers::hqp::{check_lexicographic, HqpCascade, NullspaceHqp, NULLSPACE_HQP};
use solvers::{check_solver_name, Settings, Status, ToleranceProfile};

fn instances(family: Family, seed: u64) -> Vec<problems::corpus::Instance> {
    generate(&GenerateOptions {
        family,
        classes: Vec::new(),
        count: 1,
        seed,
    })
    .unwrap()
}

#[test]
fn every_hierarchical_class_is_lexicographically_optimal() {
    let mid = Settings::for_profile(ToleranceProfile::Mid);
    let mut judged = 0;
    for family in [Family::WbcHqp, Family::PlanHqp] {
        for inst in instances(family, 11) {
            let Problem::Hqp(hqp) = &inst.problem else {
                panic!("{} is an HQP", family.name())
            };
            let reference = HqpCascade::reference().solve(hqp);
            if reference.status != Status::Solved {
                continue;
            }
            judged += 1;
            let mut method = NullspaceHqp::new(mid.clone());
            let mut sol = solvers::hqp::HqpSolution::empty();
            method.solve_into(hqp, &mut sol);
            assert_eq!(sol.status, Status::Solved, "{}: {:?}", inst.id, sol.levels);
            assert_eq!(sol.levels.len(), hqp.levels().len());
            let lex = check_lexicographic(hqp, &sol.x, &reference.x, 10.0 * 1e-6);
            assert!(lex.is_optimal(), "{}: {lex:?}", inst.id);
            // Again, every level hot from its own last active set: the same point, and no more
            // iterations than cold.
            let cold: u32 = sol.levels.iter().map(|l| l.iterations).sum();
            let first = sol.x.clone();
            method.solve_into(hqp, &mut sol);
            assert_eq!(sol.status, Status::Solved, "{}: hot", inst.id);
            let hot: u32 = sol.levels.iter().map(|l| l.iterations).sum();
            assert!(hot <= cold, "{}: hot {hot} > cold {cold}", inst.id);
            let lex = check_lexicographic(hqp, &sol.x, &reference.x, 10.0 * 1e-6);
            assert!(lex.is_optimal(), "{}: hot {lex:?}", inst.id);
            // The same point: every level's violation to 1e-9, and x to 1e-8 of its size. The
            // hot solve's null-space QRs run unpivoted in the order the pivoted ones found
            // (the same bases up to rounding); on a kinematic singularity the last level is
            // flat to ε = 1e-8 along a direction, so rounding moves x along it (5.7e-7 on
            // ‖x‖∞ = 138, its level's violation unchanged to 1e-12).
            let again = check_lexicographic(hqp, &first, &reference.x, 10.0 * 1e-6);
            for (k, (a, b)) in lex.candidate.iter().zip(&again.candidate).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
                    "{}: level {k} hot {a:e}, cold {b:e}",
                    inst.id
                );
            }
            let moved = sol
                .x
                .iter()
                .zip(&first)
                .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
            let size = first.iter().fold(1.0f64, |a, v| a.max(v.abs()));
            assert!(
                moved <= 1e-8 * size,
                "{}: the hot start moved x by {moved} (‖x‖∞ = {size})",
                inst.id
            );
        }
    }
    assert!(judged >= 8, "only {judged} instances could be judged");
}

#[test]
fn the_cascade_constructor_and_the_name_check_know_the_method() {
    assert!(check_solver_name(NULLSPACE_HQP).is_ok());
    assert!(check_solver_name("no-such-method").is_err());
    let mid = Settings::for_profile(ToleranceProfile::Mid);
    let inst = instances(Family::WbcHqp, 3).remove(0);
    let Problem::Hqp(hqp) = &inst.problem else {
        panic!("wbc-hqp is an HQP")
    };
    let by_name = HqpCascade::new(NULLSPACE_HQP, mid.clone())
        .unwrap()
        .solve(hqp);
    let mut direct = solvers::hqp::HqpSolution::empty();
    NullspaceHqp::new(mid).solve_into(hqp, &mut direct);
    assert_eq!(by_name.status, Status::Solved);
    assert_eq!(by_name.x, direct.x);
}

/// Solves every wbc-hqp and plan-hqp instance of the singular classes twice (cold, then hot
/// on the same instance) with `fast` and `plain` (a fresh pair per instance) and checks they
/// give the same point: every level's violation to 1e-9 and x to 1e-8 of its size. Returns
/// the solves compared and the shortcut count that `taken` reads off `fast` (summed).
fn same_points(
    fast: impl Fn(Settings) -> NullspaceHqp,
    plain: impl Fn(Settings) -> NullspaceHqp,
    taken: impl Fn(&NullspaceHqp) -> u64,
) -> (usize, u64) {
    let mid = Settings::for_profile(ToleranceProfile::Mid);
    let mut count = 0;
    let mut compared = 0;
    for family in [Family::WbcHqp, Family::PlanHqp] {
        for inst in instances(family, 11) {
            let Problem::Hqp(hqp) = &inst.problem else {
                panic!("{} is an HQP", family.name())
            };
            let mut a_method = fast(mid.clone());
            let mut b_method = plain(mid.clone());
            let (mut a, mut b) = (
                solvers::hqp::HqpSolution::empty(),
                solvers::hqp::HqpSolution::empty(),
            );
            for pass in ["cold", "hot"] {
                a_method.solve_into(hqp, &mut a);
                b_method.solve_into(hqp, &mut b);
                assert_eq!(a.status, b.status, "{} {pass}", inst.id);
                if b.status != Status::Solved {
                    continue;
                }
                compared += 1;
                for (k, (la, lb)) in a.levels.iter().zip(&b.levels).enumerate() {
                    assert!(
                        (la.violation - lb.violation).abs() <= 1e-9 * (1.0 + lb.violation),
                        "{} {pass}: level {k} violation {:e} (shortcut) against {:e}",
                        inst.id,
                        la.violation,
                        lb.violation
                    );
                }
                let size = b.x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                let moved =
                    a.x.iter()
                        .zip(&b.x)
                        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
                assert!(
                    moved <= 1e-8 * size,
                    "{} {pass}: x differs by {moved} (‖x‖∞ = {size})",
                    inst.id
                );
            }
            assert_eq!(
                taken(&b_method),
                0,
                "{}: the plain method took the shortcut",
                inst.id
            );
            count += taken(&a_method);
        }
    }
    (compared, count)
}

/// The low-rank path of a level (its mk × mk minimiser when the level has fewer task rows than
/// null-space directions and violates no row) gives the dense method's point, cold and hot, on
/// every singular class; and it is taken (on the levels of fewer rows than directions).
#[test]
fn the_low_rank_levels_give_the_dense_methods_point() {
    let (compared, taken) = same_points(
        NullspaceHqp::new,
        |s| NullspaceHqp::new(s).with_low_rank_levels(false),
        NullspaceHqp::low_rank_solves,
    );
    assert!(compared >= 16, "only {compared} solves compared");
    assert!(taken > 0, "no level took the low-rank path");
}

/// The hot-set solve (a level started hot answered as the equality-constrained QP on its last
/// active rows, when that is optimal) gives the point of the dual method adding those rows one
/// by one; and it is taken (on the second, hot pass, by the levels with active rows).
#[test]
fn the_hot_set_solve_gives_the_dual_methods_point() {
    let (compared, taken) = same_points(
        NullspaceHqp::new,
        |s| NullspaceHqp::new(s).with_hot_set_solves(false),
        NullspaceHqp::hot_set_solves,
    );
    assert!(compared >= 16, "only {compared} solves compared");
    assert!(taken > 0, "no level took the hot-set solve");
}

/// One method solves every instance of a family in turn, so that each level starts hot from
/// the active rows another instance left (the hot-set solve then meets sets that are not
/// optimal, and the dual method goes on from them, adding and dropping rows): every point is
/// still lexicographically optimal against the reference, and the dual method ran after a
/// refused hot-set solve along the way.
#[test]
fn a_hot_start_from_another_instance_still_gives_the_lexicographic_optimum() {
    let mid = Settings::for_profile(ToleranceProfile::Mid);
    let mut judged = 0;
    let mut refused = 0;
    for family in [Family::WbcHqp, Family::PlanHqp] {
        let mut method = NullspaceHqp::new(mid.clone());
        let mut sol = solvers::hqp::HqpSolution::empty();
        for seed in [11, 12] {
            for inst in instances(family, seed) {
                let Problem::Hqp(hqp) = &inst.problem else {
                    panic!("{} is an HQP", family.name())
                };
                method.solve_into(hqp, &mut sol);
                // A level with iterations went through the dual method, which runs only once
                // the hot-set solve (tried first on every dense level) has refused.
                refused += sol.levels.iter().filter(|l| l.iterations > 0).count();
                let reference = HqpCascade::reference().solve(hqp);
                if reference.status != Status::Solved {
                    continue;
                }
                assert_eq!(sol.status, Status::Solved, "{}: {:?}", inst.id, sol.levels);
                let lex = check_lexicographic(hqp, &sol.x, &reference.x, 10.0 * 1e-6);
                assert!(
                    lex.is_optimal(),
                    "{} after another instance: {lex:?}",
                    inst.id
                );
                judged += 1;
            }
        }
    }
    assert!(judged >= 16, "only {judged} instances could be judged");
    assert!(refused > 0, "the hot-set solve was never refused");
}
