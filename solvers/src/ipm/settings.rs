//! Settings of the dual-regularised interior point method.

use serde::{Deserialize, Serialize};

use crate::ldl::LdlBackend;
use crate::SolverError;

/// How the interior point starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum IpmStart {
    /// Annex D.1: x = 0, y = 0, s = z = 1, one affine step, then s, z ← max(1, |·|).
    Thesis,
    /// From a warm start when one is given (x, y kept; s and z pushed away from zero by
    /// [`IpmSettings::warm_margin`]), otherwise as [`IpmStart::Thesis`]. The default: a warm
    /// start is only handed over when [`crate::Settings::warm_start`] is set. On the drifting
    /// sequence of `examples/drift.rs` (200 steps, n = 60 to 100) it takes the mean iteration
    /// count from 8.6 to 3.1–4.7 and the solve time down by half or more (thesis 6.3).
    Warm,
}

/// How dr-ipm equilibrates a problem before iterating.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum IpmEquilibration {
    /// [`IpmSettings::scaling_iterations`] Ruiz passes on the KKT matrix (variables and rows),
    /// then the cost factor (OSQP's scaling, `solvers::Scaling`).
    Ruiz,
    /// The cost factor alone: the variables and rows keep their units. On the thesis-form
    /// wbc-qp the Ruiz passes scale the variables whose P is 1e-6 (the elastic slacks, 256 of
    /// 354) and their rows, and the endgame stalls on the duality gap; with the cost factor
    /// alone the trajectory corpus of ch3-1 is solved 92/120 at mid instead of 85/120, the
    /// seeded corpus with its objective × 1e-6 30/30 instead of 1/30 — but Maros–Meszaros
    /// dense loses QFORPLAN at mid, which the Ruiz passes solve (hence
    /// [`IpmSettings::fallback_equilibration`]).
    CostOnly,
}

/// How the Newton directions are refined against the unregularised matrix (see `ipm/kkt.rs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum IpmRefinement {
    /// Iterative refinement: x ← x + M⁻¹(r − K₀x) with M the regularised factorisation. Each
    /// step shrinks the error by δ/(δ + λ) along an eigenvalue λ of K₀'s Schur complement, so
    /// where λ ≪ δ (a row block that is nearly dependent) it does not converge.
    Richardson,
    /// Plain steps while each shrinks the residual by a tenth or more, then GMRES on K₀
    /// preconditioned by the regularised factorisation with the steps left: over the Krylov
    /// space of the plain steps, the residual minimised. The few eigenvalues that δ bends
    /// (M⁻¹K₀'s eigenvalues are λ/(λ + δ), near 1 except along nearly dependent rows) cost a
    /// step each instead of stalling the direction. From the first iteration it also changes
    /// the endgame of problems the plain steps solve: measured against
    /// [`IpmRefinement::Richardson`] (cold, `corpus_solve` and `hqpbench bench`), the wbc-qp
    /// trajectory states (80 per scenario, `corpus generate --from-sim … --every 100`) at mid
    /// solved ch3-0 80 (70), ch3-1 79 (78), ch3-2 80 (75), ch3-4 69 (40), but the whole
    /// Maros–Meszaros set 106 (107) at high and 130 (132) at mid (QBEACONF and QPCBOEI1 end
    /// with a dual residual of 2⁻²⁹ instead of 2⁻³⁰ against 1e-9; LISWET9, LISWET11, QSHELL).
    Gmres,
    /// [`IpmRefinement::Richardson`] until the primal residual stalls above μ (the stall that
    /// also lowers δ, `ipm/mod.rs`), [`IpmRefinement::Gmres`] from there to the end of the
    /// attempt: the default. Measured against plain refinement in the same way: trajectory
    /// states at mid ch3-0 80 (70), ch3-1 77 (78), ch3-2 80 (75), ch3-4 65 (40); whole
    /// Maros–Meszaros 111 (107) at high (CONT-300, LISWET7, LISWET8, LISWET12 gained, none
    /// lost) and 133 (132) at mid (CONT-300); the dense subset and the seeded corpora as they
    /// were but for one more wbc-hqp solved at mid. In closed loop (`hqpbench sim --solver
    /// dr-ipm --tol mid`) the failed solves fell from 507 to 28 on ch3-0, 248 to 68 on ch3-2,
    /// 4595 to 1367 on ch3-4, 264 to 227 on ch3-1 and 108 to 86 on ch4-1. Tried and not kept:
    /// GMRES from the first iteration of the later attempts too. In the rescue attempts alone
    /// it took the closed loop to 5, 25 and 1208 failed solves on ch3-0, ch3-2 and ch3-4, but
    /// lost QSHELL and LISWET11 at mid, which the rescue solves with plain steps; in the
    /// fallback attempt as well it lost QFORPLAN at mid and QPCBOEI1 at high.
    GmresOnStall,
}

/// Options of [`crate::DrIpm`] beyond the common [`crate::Settings`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct IpmSettings {
    /// Absolute tolerance when the common settings leave it to the solver.
    pub default_eps_abs: f64,
    /// Relative tolerance when the common settings leave it to the solver (Clarabel's and
    /// OSQP's defaults are relative too: an absolute 1e-8 on the gap is out of reach for a
    /// problem whose objective is 1e7, as the elastic wbc-qp's is).
    pub default_eps_rel: f64,
    /// Iteration limit when the common settings leave it to the solver.
    pub default_max_iterations: u32,
    /// Dual regularisation δ of the Newton matrix (thesis (3.2)–(3.5)): +δ on the primal
    /// block, −δ on the dual blocks, so that the matrix is quasi-definite.
    pub delta: f64,
    /// Smallest δ the iteration lowers δ to when the primal residual stalls at the floor δ
    /// sets (see `ipm/mod.rs`). 1e-14: on LISWET's convexity rows (GGᵀ a discrete biharmonic,
    /// optimal z up to 3e5) the regularised steps move z towards its optimum only at the rate
    /// δ allows along GGᵀ's small eigenvalues; with δ ≥ 1e-11 LISWET1 stalls at mid
    /// (`tests/maros.rs`), and with an earlier form of the stall rules 1e-11 solved one of the
    /// eight LISWETs that failed at mid, 1e-13 and 1e-14 three.
    pub delta_min: f64,
    /// Pivots below this magnitude (or of the wrong sign) are replaced during factorisation.
    pub dynamic_eps: f64,
    /// Value given to a replaced pivot.
    pub dynamic_delta: f64,
    /// Iterative-refinement steps against the unregularised Newton matrix (at most).
    pub refinement_max: u32,
    /// How the refinement steps are taken.
    pub refinement: IpmRefinement,
    /// With [`IpmRefinement::GmresOnStall`]: when the first attempt ends unsolved, one more
    /// attempt from the cold start with GMRES from its first iteration, before the fallback
    /// equilibration and the rescue (which keep the plain steps until a stall). By the time
    /// the primal residual has stalled, μ can have collapsed (to 1e-19 at the stall on the
    /// posture level of ch4-1's push, where the unloaded contact's friction pyramids sit at
    /// their apex and the held rows are rank-deficient), and GMRES from there does not
    /// recover: that level stalls at a primal residual of 1e-9 and a gap of 1.1e-6 over 145
    /// iterations, and GMRES from the start solves it in 7. Added, not substituted, so that
    /// what the plain steps solve stays as it was (GMRES from the first iteration of every
    /// attempt loses QBEACONF, QPCBOEI1 and others: [`IpmRefinement::Gmres`]).
    pub gmres_attempt: bool,
    /// With [`IpmRefinement::GmresOnStall`]: when a solve was answered by the GMRES attempt
    /// ([`IpmSettings::gmres_attempt`]) after its first attempt failed, the next solve of the
    /// same set-up solver (a closed loop's next tick, warm-started) refines by GMRES from its
    /// first attempt's first iteration, and goes on doing so while such a first attempt
    /// solves with GMRES steps; a solve that needs none, or whose carried attempt fails, hands
    /// the next one back to the plain steps. On ch4-1's push the posture level needs GMRES for
    /// about 200 consecutive ticks, and without it each of them lost a first attempt of
    /// 20–110 iterations before the GMRES attempt answered. Started by a first attempt that
    /// switched to GMRES on its own stall and solved (not only by a lost attempt), the carried
    /// mode lost more than it gained on ch3-4 (closed-loop failed solves 1182 → 1553): there
    /// the plain steps' own stall rule already answers. Cold solves (the benchmarks) start
    /// without it.
    pub carry_gmres: bool,
    /// Refinement stops when the residual falls below this relative tolerance…
    pub refinement_tol: f64,
    /// … or below this fraction of the iterate's own residuals (the largest of the scaled
    /// dual, equality and inequality residuals and μ): a Newton direction needs to be accurate
    /// only relative to what it corrects.
    pub refinement_fraction: f64,
    /// Refinement steps of the predictor (affine) direction, which only steers the centring
    /// σ (0: one solve).
    pub predictor_refinement_max: u32,
    /// Eliminate before factorising the variables whose column of P is only its (positive)
    /// diagonal and that appear in at most one row (the thesis form's slack variables): the
    /// factorised system loses one row per such variable (see `ipm/kkt.rs`).
    pub eliminate_singletons: bool,
    /// Equilibrate afresh on every numeric update (the default), or keep the scaling of the
    /// setup (`false`, as OSQP's updates do: the Ruiz passes cost about as much as two
    /// iterations on wbc-qp). Kept scaling made the flat momentum level of the wbc-hqp cascade
    /// diverge in closed loop: 681 failed cascades of 16000 on ch4-1, against 48 with it.
    pub rescale_on_update: bool,
    /// Ruiz equilibration passes (0: no scaling at all, whatever
    /// [`IpmSettings::equilibration`] says).
    pub scaling_iterations: usize,
    /// The equilibration of a solve.
    pub equilibration: IpmEquilibration,
    /// When a solve ends without an answer (numerical error or the iteration limit; not the
    /// time limit, not a certificate), it is run once more from the thesis's cold start with
    /// this equilibration, and the better of the two points is returned, with the iterations
    /// of both. `None`: no second attempt. The two scalings fail on different problems: with
    /// the cost factor first and the Ruiz passes as the fallback, the ch3-1 trajectory corpus
    /// is solved 98/120 at mid (85 with Ruiz alone, 92 with the cost factor alone) and
    /// Maros–Meszaros dense 53/62 at high, 62/62 at mid (52 and 62 with Ruiz alone).
    pub fallback_equilibration: Option<IpmEquilibration>,
    /// When the attempts before it end without an answer (as for
    /// [`IpmSettings::fallback_equilibration`]), the rescue: one attempt more from the cold
    /// start in each equilibration (the fallback's first), with Mehrotra's centring parameter
    /// held at least at this value, each followed by the crossover. With σ = (μ_aff/μ)³ alone,
    /// μ can fall by 1e5 in five long steps while the multipliers are still far from their
    /// optimal size; the iterate is then badly centred, and every later step is cut short by
    /// the slacks (LISWET8: steps of 1e-2 from iteration 6, ‖z‖∞ at 5.5e5 after 200 iterations
    /// of the 1.7e6 it needs). σ ≥ 0.3 lets μ rise again while z grows (to 4e-4 on LISWET8),
    /// the steps lengthen to 1, and the primal residual goes to 3e-16. Measured on the whole
    /// Maros–Meszaros set (side by side with the code before it, on a loaded machine): at mid
    /// LISWET8, LISWET9, QSHELL and STADAT1 gained, at high LISWET9, Q25FV47 and QGROW15,
    /// nothing that solved before changes. Held up in every attempt instead
    /// ([`IpmSettings::centring_floor`] = 0.3) it gains the same four at mid but loses QETAMACR
    /// and QPILOTNO and takes 1.68× the iterations (geometric mean) where both solve. `None`:
    /// no rescue.
    pub rescue_centring: Option<f64>,
    /// Least centring parameter σ of every attempt but the rescue (0: Mehrotra's own, the
    /// default; see [`IpmSettings::rescue_centring`]).
    pub centring_floor: f64,
    /// Factorisation backend (dense below a size, sparse above).
    pub backend: LdlBackend,
    /// Starting point.
    pub start: IpmStart,
    /// Lower limit on s and z when starting from a warm start: small enough to keep the
    /// previous solution's complementarity (μ of the order of the margin), large enough to
    /// leave room for a constraint that changes sides. 1e-1 to 1e-4 all pay on the drifting
    /// sequence (1e-4 slightly best); 1e-2 is kept as the safer middle.
    pub warm_margin: f64,
    /// Relative tolerance of the infeasibility certificates.
    pub infeasibility_tol: f64,
    /// When a solve ends without meeting the tolerance (stalled, numerical error or the
    /// iteration limit; not the time limit), after the fallback equilibration's attempt too,
    /// cross over from the last attempt's best iterate onto the face it identified (the rows
    /// with z > s) and solve the QP there (`ipm/polish.rs`); the point is kept when it meets
    /// the tolerance. It allocates (a new pattern), the iterations do not.
    pub polish: bool,
    /// Corrections of the crossover's guess (negative multipliers out, violated rows in).
    pub polish_corrections: u32,
    /// Regularisation of the crossover's KKT system on P's diagonal, and on the active rows
    /// in its second attempt.
    pub polish_delta: f64,
    /// Regularisation of the active rows in the crossover's first attempt.
    pub polish_delta_dual: f64,
    /// Largest number of refinement steps of a crossover solve (stops once a step no longer
    /// halves the residual).
    pub polish_refine_iterations: u32,
}

impl Default for IpmSettings {
    fn default() -> Self {
        Self {
            default_eps_abs: 1e-8,
            default_eps_rel: 1e-8,
            default_max_iterations: 200,
            delta: 1e-8,
            delta_min: 1e-14,
            dynamic_eps: 1e-13,
            dynamic_delta: 2e-7,
            refinement_max: 10,
            refinement: IpmRefinement::GmresOnStall,
            gmres_attempt: true,
            carry_gmres: true,
            refinement_tol: 1e-14,
            refinement_fraction: 1e-8,
            predictor_refinement_max: 0,
            eliminate_singletons: true,
            rescale_on_update: true,
            scaling_iterations: 10,
            equilibration: IpmEquilibration::CostOnly,
            fallback_equilibration: Some(IpmEquilibration::Ruiz),
            rescue_centring: Some(0.3),
            centring_floor: 0.0,
            backend: LdlBackend::Auto(crate::ipm::DENSE_LIMIT),
            start: IpmStart::Warm,
            warm_margin: 1e-2,
            infeasibility_tol: 1e-7,
            polish: true,
            polish_corrections: 2,
            polish_delta: 1e-9,
            polish_delta_dual: 1e-6,
            polish_refine_iterations: 25,
        }
    }
}

impl IpmSettings {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), SolverError> {
        let bad = |why: &str| Err(SolverError::InvalidSettings(why.to_string()));
        if !(self.delta > 0.0 && self.delta < 1.0) {
            return bad("delta must lie in (0, 1)");
        }
        if !(self.delta_min > 0.0 && self.delta_min <= self.delta) {
            return bad("delta_min must lie in (0, delta]");
        }
        if self.default_eps_abs.is_nan() || self.default_eps_abs <= 0.0 {
            return bad("default_eps_abs must be positive");
        }
        if !(self.default_eps_rel.is_finite() && self.default_eps_rel >= 0.0) {
            return bad("default_eps_rel must be finite and non-negative");
        }
        if !(self.dynamic_eps >= 0.0 && self.dynamic_delta >= 0.0) {
            return bad("dynamic regularisation values must be non-negative");
        }
        if self.warm_margin.is_nan() || self.warm_margin <= 0.0 {
            return bad("warm_margin must be positive");
        }
        if self.infeasibility_tol.is_nan() || self.infeasibility_tol <= 0.0 {
            return bad("infeasibility_tol must be positive");
        }
        if !(0.0..1.0).contains(&self.centring_floor)
            || self.rescue_centring.is_some_and(|s| !(s > 0.0 && s < 1.0))
        {
            return bad("centring_floor must lie in [0, 1) and rescue_centring in (0, 1)");
        }
        if !(self.polish_delta > 0.0 && self.polish_delta_dual > 0.0) {
            return bad("polish_delta and polish_delta_dual must be positive");
        }
        Ok(())
    }
}
