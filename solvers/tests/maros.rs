//! The Maros–Meszaros reader: dimensions after conversion and optimal objectives.
//!
//! Reference objectives: the optimal values published with the test set (Maros & Meszaros,
//! "A repository of convex quadratic programming problems", Optimization Methods and Software
//! 11–12, 1999, Table 1; the same values head the CUTEst SIF files). They include the
//! objective constant r stored in each file. Each is also re-derived here by a Clarabel solve at
//! the high profile.

use std::path::PathBuf;

use solvers::maros::{self, Subset};
use solvers::{solve_once, solver_by_name, Settings, ToleranceProfile};

/// `s` (of the problem `name`) succeeds at the mid profile.
fn assert_mid_success(name: &str, s: &solvers::Solution) {
    assert!(
        ToleranceProfile::Mid.success(s.status, &s.metrics),
        "{name}: {:?} {:?} {:?}",
        s.status,
        s.metrics,
        s.message
    );
}

/// dr-ipm with `opts` on the Maros–Meszaros problem `name` at the profile `tol`.
fn dr_ipm(name: &str, opts: solvers::IpmSettings, tol: ToleranceProfile) -> solvers::Solution {
    let p = maros::load(&data(name)).unwrap();
    let s = Settings::for_profile(tol);
    solve_once(Box::new(solvers::DrIpm::new(opts)), &p.qp, &s).unwrap()
}

/// `s` (of `what`) does not succeed at the profile `tol`: what the tested mechanism is needed for.
fn assert_fails(tol: ToleranceProfile, what: &str, s: &solvers::Solution) {
    assert!(
        !tol.success(s.status, &s.metrics),
        "{what} succeeds: {:?}",
        s.metrics
    );
}

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../data/maros_meszaros")
        .join(format!("{name}.mat"))
}

#[test]
fn converted_dimensions_match_the_files() {
    // (name, n, equalities, inequality rows of G after splitting and dropping infinite sides)
    for (name, n, me, mg) in [
        ("HS21", 2, 0, 1),
        ("HS35", 3, 0, 1),
        ("QAFIRO", 32, 8, 19),
        ("DUALC1", 9, 1, 214),
    ] {
        let p = maros::load(&data(name)).unwrap();
        assert_eq!(
            (p.qp.n(), p.qp.n_eq(), p.qp.n_ineq()),
            (n, me, mg),
            "{name}"
        );
        assert!(Subset::Dense.contains(&p.qp));
    }
    // HS21: l = (10, 2, −50), u = (∞, 50, 50) on A = [10 −1; I]: one inequality 10x0 − x1 ≥ 10.
    let hs21 = maros::load(&data("HS21")).unwrap();
    assert_eq!(hs21.qp.g().to_rows(), vec![vec![-10.0, 1.0]]);
    assert_eq!(hs21.qp.h(), &[-10.0]);
    assert_eq!(hs21.qp.lb(), &[2.0, -50.0]);
    assert_eq!(hs21.qp.ub(), &[50.0, 50.0]);
    assert_eq!(hs21.offset, -100.0);
}

#[test]
fn optimal_objectives_match_the_published_values() {
    for (name, published) in [
        ("HS21", -9.99599999e1),
        ("HS35", 1.11111111e-1),
        ("QAFIRO", -1.59078179e0),
        ("DUALC1", 6.15525083e3),
    ] {
        let p = maros::load(&data(name)).unwrap();
        for solver in ["dr-ipm", "clarabel"] {
            let s = solve_once(
                solver_by_name(solver).unwrap(),
                &p.qp,
                &Settings::for_profile(ToleranceProfile::High),
            )
            .unwrap();
            assert_eq!(s.status, solvers::Status::Solved, "{solver} on {name}");
            let f = s.metrics.objective + p.offset;
            assert!(
                (f - published).abs()
                    <= 1e-8 * (1.0 + published.abs()) + 5e-9 * published.abs().max(1.0) * 10.0,
                "{solver} on {name}: {f} vs published {published}"
            );
        }
    }
}

#[test]
fn bad_files_are_errors() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-maros-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bytes = std::fs::read(data("HS21")).unwrap();
    for (i, cut) in [0usize, 50, 128, 140, bytes.len() - 3]
        .into_iter()
        .enumerate()
    {
        let f = dir.join(format!("cut{i}.mat"));
        std::fs::write(&f, &bytes[..cut]).unwrap();
        assert!(maros::load(&f).is_err(), "truncated at {cut}");
    }
    let mut flipped = bytes.clone();
    for b in flipped.iter_mut().skip(200).take(40) {
        *b ^= 0x5a;
    }
    let f = dir.join("flipped.mat");
    std::fs::write(&f, &flipped).unwrap();
    assert!(maros::load(&f).is_err());
    assert!(maros::load(&dir.join("missing.mat")).is_err());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_dense_subset_has_the_qpbenchmark_size() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/maros_meszaros");
    let files = maros::problem_files(&dir).unwrap();
    assert_eq!(files.len(), 137);
    let dense = files
        .iter()
        .filter(|f| {
            maros::load(f)
                .map(|p| Subset::Dense.contains(&p.qp))
                .unwrap_or(false)
        })
        .count();
    assert_eq!(dense, 62);
}

/// QSCSD1 (n = 760, 77 equalities, x ≥ 0; published optimum 8.66666674e0) at the high profile:
/// after its ~900 iterations the dual active-set method's updated factors had drifted, so that
/// the final refinement left free variables up to 2.4e-8 below their bounds and the point
/// missed 1e-9. The method now resumes from a fresh factorisation of the final working set.
#[test]
fn the_dual_active_set_solves_qscsd1_at_the_high_profile() {
    let p = maros::load(&data("QSCSD1")).unwrap();
    let s = solve_once(
        solver_by_name("active-set-dual").unwrap(),
        &p.qp,
        &Settings::for_profile(ToleranceProfile::High),
    )
    .unwrap();
    assert_eq!(s.status, solvers::Status::Solved, "{:?}", s.message);
    assert!(s.metrics.primal_residual <= 1e-9, "{:?}", s.metrics);
    let f = s.metrics.objective + p.offset;
    assert!((f - 8.66666674e0).abs() <= 1e-7, "{f}");
}

/// dr-ipm's two equilibrations fail on different problems, and the default (the cost factor
/// first, the Ruiz passes as the fallback) solves both: QFORPLAN at mid needs the Ruiz passes,
/// QBEACONF at high the cost factor alone.
#[test]
fn the_interior_point_falls_back_to_the_other_equilibration() {
    use solvers::{IpmEquilibration, IpmSettings};
    let only = |e: IpmEquilibration| IpmSettings {
        equilibration: e,
        fallback_equilibration: None,
        // Without the rescue attempt (the centring held up) and the GMRES attempt too: with
        // the rescue a single equilibration answers at least one of the two, and the GMRES
        // attempt in the cost factor alone answers QFORPLAN at mid.
        rescue_centring: None,
        gmres_attempt: false,
        ..IpmSettings::default()
    };
    for (name, profile, alone) in [
        (
            "QFORPLAN",
            ToleranceProfile::Mid,
            IpmEquilibration::CostOnly,
        ),
        ("QBEACONF", ToleranceProfile::High, IpmEquilibration::Ruiz),
    ] {
        let single = dr_ipm(name, only(alone), profile);
        assert_ne!(
            single.status,
            solvers::Status::Solved,
            "{name} with {alone:?} alone"
        );
        let s = dr_ipm(name, IpmSettings::default(), profile);
        assert_eq!(s.status, solvers::Status::Solved, "{name}: {:?}", s.message);
        assert!(
            profile.success(s.status, &s.metrics),
            "{name}: {:?}",
            s.metrics
        );
    }
}

/// A problem that an iterate has met to the tolerance, or to the infeasibility test's own
/// (1e-7), is not declared infeasible afterwards: STADAT1 reached primal 2.8e-9 and dual
/// 6.3e-9, and a Newton direction of the collapsed endgame passed dr-ipm's ray test
/// (dual_infeasible at high and mid, where Clarabel solves it at mid).
#[test]
fn the_interior_point_claims_no_infeasibility_after_a_feasible_iterate() {
    let p = maros::load(&data("STADAT1")).unwrap();
    for profile in [ToleranceProfile::Mid, ToleranceProfile::High] {
        let settings = Settings::for_profile(profile);
        let s = solve_once(solver_by_name("dr-ipm").unwrap(), &p.qp, &settings).unwrap();
        assert!(
            !matches!(
                s.status,
                solvers::Status::DualInfeasible | solvers::Status::PrimalInfeasible
            ),
            "STADAT1 at {profile:?}: {:?} ({:?})",
            s.status,
            s.message
        );
    }
}

/// dr-ipm's crossover onto the face its last iterate identified solves a problem whose
/// endgame stalls at the high profile: QADLITTL ends numerical_error without it (dual
/// residual 1.7e-9), and its crossover point has a gap of 3e-11, 30× inside the tolerance
/// (of the three others it gains on the whole set, AUG2DQP, QISRAEL and QSCAGR25, whose
/// objectives are 7e6–2e8, the crossover's gaps are 0 by rounding: not a margin to test on).
#[test]
fn the_interior_points_crossover_solves_stalled_problems() {
    use solvers::IpmSettings;
    let high = ToleranceProfile::High;
    let without = IpmSettings {
        polish: false,
        ..IpmSettings::default()
    };
    let s = dr_ipm("QADLITTL", without, high);
    assert_fails(high, "QADLITTL without the crossover", &s);
    let s = dr_ipm("QADLITTL", IpmSettings::default(), high);
    assert!(
        ToleranceProfile::High.success(s.status, &s.metrics),
        "QADLITTL: {:?} {:?} {:?}",
        s.status,
        s.metrics,
        s.message
    );
}

/// LISWET's rows are the second differences of x (convexity of a fitted sequence), and their
/// optimal multipliers reach 3e5 (LISWET1) from the start's z = 1. On the way the duality gap
/// grows with z (it holds zᵀ(Ĝx − ĥ) of a point not yet feasible) while the residuals fall:
/// that is progress, not a stall, and it is not a divergence to restart from. The steps move z
/// along GGᵀ's small eigenvalues (a discrete biharmonic) only at the rate δ allows, so δ must
/// be allowed down to 1e-14, or the directions refined by GMRES. Checked to fail with either old rule in place: with the stall judged
/// on the score alone both stall at mid (LISWET1 at a gap of 1e-2, LISWET7 of 1e-3); with the
/// restart on the score alone LISWET1 ends at the iteration limit; and with δ no lower than 1e-11
/// and plain iterative refinement LISWET1 stalls.
#[test]
fn the_interior_point_solves_liswet_while_its_multipliers_grow() {
    use solvers::IpmSettings;
    let mid = ToleranceProfile::Mid;
    for name in ["LISWET1", "LISWET7"] {
        assert_mid_success(name, &dr_ipm(name, IpmSettings::default(), mid));
    }
    let floor = IpmSettings {
        delta_min: 1e-11,
        ..IpmSettings::default()
    };
    // The GMRES refinement that the primal stall switches on answers it at that floor too.
    assert_mid_success("LISWET1", &dr_ipm("LISWET1", floor.clone(), mid));
    let plain = IpmSettings {
        refinement: solvers::IpmRefinement::Richardson,
        ..floor
    };
    assert_fails(
        mid,
        "LISWET1 with δ ≥ 1e-11 and plain refinement",
        &dr_ipm("LISWET1", plain, mid),
    );
}

/// The rescue attempt (the centring parameter held at σ ≥ 0.3, after both equilibrations
/// failed) answers problems on which Mehrotra's centring lets μ fall while the iterate is far
/// from optimal, each checked to fail without it: STADAT1 (both attempts stall with the gap at
/// 2e-3 and 460; the rescue in the fallback equilibration stalls near the face, and its
/// crossover solves) and QSHELL (stalled at gaps of 5e-4 on an objective of 1.6e12; the rescue
/// in the fallback equilibration solves, 73 iterations).
#[test]
fn the_rescue_attempt_answers_where_mehrotras_centring_fails() {
    use solvers::IpmSettings;
    let mid = ToleranceProfile::Mid;
    for name in ["STADAT1", "QSHELL"] {
        assert_mid_success(name, &dr_ipm(name, IpmSettings::default(), mid));
        let without = IpmSettings {
            rescue_centring: None,
            ..IpmSettings::default()
        };
        let s = dr_ipm(name, without, mid);
        assert_fails(mid, &format!("{name} without the rescue"), &s);
    }
}
