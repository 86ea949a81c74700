//! Optimality metrics, exactly as qpbenchmark and qpsolvers define them, and the tolerance
//! profiles that judge them. Every solver of the suite is judged by [`MetricsWork::evaluate`].

use serde::{Deserialize, Serialize};

use crate::qp::dot;
use crate::{Qp, Status};

/// Primal residual, dual residual, duality gap and objective of a candidate solution.
///
/// - primal residual = max(‖Ax−b‖∞, max(Gx−h)⁺, max(lb−x)⁺, max(x−ub)⁺)
/// - dual residual = ‖Px + q + Aᵀy + Gᵀz + z_box‖∞
/// - duality gap = |xᵀPx + qᵀx + bᵀy + hᵀz + lbᵀz_box⁻ + ubᵀz_box⁺| over finite bounds
///
/// Rows of `G` whose `h` is `+∞` never bind; they are left out of both the primal residual and
/// the gap (their `z` must be zero, and a non-zero `z` there shows in the dual residual).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Primal residual.
    pub primal_residual: f64,
    /// Dual residual.
    pub dual_residual: f64,
    /// Duality gap.
    pub duality_gap: f64,
    /// Objective ½ xᵀPx + qᵀx.
    pub objective: f64,
}

impl Metrics {
    /// Metrics of "no solution": every residual infinite.
    pub const NONE: Metrics = Metrics {
        primal_residual: f64::INFINITY,
        dual_residual: f64::INFINITY,
        duality_gap: f64::INFINITY,
        objective: f64::NAN,
    };

    /// Whether all three residuals are within `tol`.
    pub fn within(&self, tol: f64) -> bool {
        self.primal_residual <= tol && self.dual_residual <= tol && self.duality_gap <= tol
    }
}

/// The stopping test of the solvers written here, on the suite's metrics: each metric within
/// eps_abs + eps_rel · max(1, its scale). The scale of each metric is the largest of the terms
/// it sums — the level at which rounding alone leaves it: the primal residual against ‖Ax‖,
/// ‖b‖, ‖Gx‖, ‖h‖ (finite rows), the finite bounds and ‖x‖; the dual residual against ‖Px‖,
/// ‖q‖, ‖Aᵀy‖, ‖Gᵀz‖ and ‖z_box‖; the duality gap against |xᵀPx|, |qᵀx|, |bᵀy|, |hᵀz| and the
/// bound terms (as Clarabel and OSQP scale their residuals). The elastic wbc-qp shows why the
/// gap needs it: its objective is 1e5 while bᵀy is far larger, and a point whose gap is at
/// the rounding level of bᵀy was refused by a test relative to |objective|. The gap may also
/// carry what the accepted equality residual implies, Σ|yᵢ||(Ax − b)ᵢ| (see `accept`). With eps_rel = 0
/// (every tolerance profile) it is qpbenchmark's absolute test, [`Metrics::within`].
#[derive(Clone, Debug)]
pub(crate) struct StopTest {
    abs: f64,
    rel: f64,
    rhs_norm: f64,
    q_norm: f64,
}

impl StopTest {
    /// The test at (eps_abs, eps_rel) for `qp`.
    pub(crate) fn new(abs: f64, rel: f64, qp: &Qp) -> Self {
        let inf = |v: &[f64]| {
            v.iter()
                .filter(|x| x.is_finite())
                .fold(0.0f64, |m, x| m.max(x.abs()))
        };
        Self {
            abs,
            rel,
            rhs_norm: inf(qp.b())
                .max(inf(qp.h()))
                .max(inf(qp.lb()))
                .max(inf(qp.ub())),
            q_norm: inf(qp.q()),
        }
    }

    /// Whether `m`, the metrics `work` computed last for the point (y, z) of `qp`, passes.
    pub(crate) fn accept(
        &self,
        m: &Metrics,
        work: &MetricsWork,
        qp: &Qp,
        y: &[f64],
        z: &[f64],
    ) -> bool {
        if self.rel == 0.0 {
            return m.within(self.abs);
        }
        let t = |scale: f64| self.abs + self.rel * scale.max(1.0);
        if m.primal_residual > t(self.rhs_norm.max(work.primal_scale)) {
            return false;
        }
        if m.duality_gap > t(m.objective.abs().max(work.gap_scale)) {
            // The gap sums yᵀ(Ax − b) with the complementarity: the part the accepted equality
            // residual implies, Σ|yᵢ||(Ax − b)ᵢ|, is not the gap's own error (computed only
            // when the scale does not settle it). Seen on the posture level of ch4-1's wbc-hqp
            // cascade: 42 held rows of rank 36, |y| up to 483, the primal residual 4e-11
            // (accepted at 8e-6), the gap 5e-8 against 2.4e-8 — and the point lexicographically
            // optimal.
            let implied: f64 = y
                .iter()
                .zip(work.eq_vector())
                .map(|(y, r)| (y * r).abs())
                .sum();
            if m.duality_gap > t(m.objective.abs().max(work.gap_scale)) + implied {
                return false;
            }
        }
        if m.dual_residual <= t(self.q_norm.max(work.dual_scale)) {
            return true;
        }
        // ‖Aᵀy‖ and ‖Gᵀz‖ are bounded by their largest terms, which stand for them (computed
        // only when the other scales do not settle it).
        let ty = qp
            .a()
            .iter()
            .fold(0.0f64, |m, (i, _, v)| m.max((v * y[i]).abs()));
        let tz = qp
            .g()
            .iter()
            .fold(0.0f64, |m, (i, _, v)| m.max((v * z[i]).abs()));
        m.dual_residual <= t(self.q_norm.max(work.dual_scale).max(ty).max(tz))
    }

    /// The smallest tolerance any metric is held to.
    pub(crate) fn floor(&self) -> f64 {
        self.abs + self.rel
    }
}

/// qpbenchmark's tolerance profiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ToleranceProfile {
    /// 1e-9 on the three residuals; solvers asked for eps_abs = 1e-9, eps_rel = 0.
    High,
    /// 1e-6.
    Mid,
    /// 1e-3.
    Low,
    /// Each solver's own settings; judged at 1 (qpbenchmark's default profile).
    Default,
}

impl ToleranceProfile {
    /// All four, in report order.
    pub const ALL: [ToleranceProfile; 4] = [Self::High, Self::Mid, Self::Low, Self::Default];

    /// The tolerance at which results are judged.
    pub fn tolerance(self) -> f64 {
        match self {
            Self::High => 1e-9,
            Self::Mid => 1e-6,
            Self::Low => 1e-3,
            Self::Default => 1.0,
        }
    }

    /// The absolute tolerance solvers are asked for (`None`: their own default).
    pub fn solver_tolerance(self) -> Option<f64> {
        match self {
            Self::Default => None,
            p => Some(p.tolerance()),
        }
    }

    /// Name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::High => "high",
            Self::Mid => "mid",
            Self::Low => "low",
            Self::Default => "default",
        }
    }

    /// Parses a name of [`ToleranceProfile::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == s)
    }

    /// qpbenchmark's success: the solver reports solved and all three residuals are within
    /// the profile's tolerance.
    pub fn success(self, status: Status, metrics: &Metrics) -> bool {
        status == Status::Solved && metrics.within(self.tolerance())
    }
}

/// Buffers for computing [`Metrics`] without allocating (a solver can call it every iteration).
#[derive(Clone, Debug, Default)]
pub struct MetricsWork {
    /// After [`MetricsWork::evaluate`]: the dual residual vector Px + q + Aᵀy + Gᵀz + z_box.
    dual: Vec<f64>,
    /// After evaluate: A x − b.
    eq: Vec<f64>,
    /// After evaluate: G x − h (rows with h = +∞ hold −∞).
    ineq: Vec<f64>,
    /// After evaluate: the largest term each metric sums (see `StopTest`).
    primal_scale: f64,
    dual_scale: f64,
    gap_scale: f64,
}

impl MetricsWork {
    /// Buffers sized for `qp`.
    pub fn new(qp: &Qp) -> Self {
        Self {
            dual: vec![0.0; qp.n()],
            eq: vec![0.0; qp.n_eq()],
            ineq: vec![0.0; qp.n_ineq()],
            primal_scale: 0.0,
            dual_scale: 0.0,
            gap_scale: 0.0,
        }
    }

    /// The dual residual vector of the last evaluation.
    pub fn dual_vector(&self) -> &[f64] {
        &self.dual
    }

    /// The equality residual A x − b of the last evaluation.
    pub fn eq_vector(&self) -> &[f64] {
        &self.eq
    }

    /// The inequality values G x − h of the last evaluation.
    pub fn ineq_vector(&self) -> &[f64] {
        &self.ineq
    }

    /// Computes the metrics of `(x, y, z, z_box)` on `qp`. Vectors of the wrong length give
    /// [`Metrics::NONE`].
    pub fn evaluate(&mut self, qp: &Qp, x: &[f64], y: &[f64], z: &[f64], z_box: &[f64]) -> Metrics {
        let n = qp.n();
        if x.len() != n || y.len() != qp.n_eq() || z.len() != qp.n_ineq() || z_box.len() != n {
            return Metrics::NONE;
        }
        if self.dual.len() != n || self.eq.len() != qp.n_eq() || self.ineq.len() != qp.n_ineq() {
            *self = Self::new(qp);
        }
        let inf = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let mut primal: f64 = 0.0;
        let mut pscale = inf(x);
        // Equalities (the residual as always; ‖Ax‖ read back from it, to rounding, as a scale).
        self.eq
            .iter_mut()
            .zip(qp.b())
            .for_each(|(ri, bi)| *ri = -bi);
        qp.a().mul_add(1.0, x, &mut self.eq);
        primal = self.eq.iter().fold(primal, |m, v| m.max(v.abs()));
        for (r, b) in self.eq.iter().zip(qp.b()) {
            pscale = pscale.max((r + b).abs()).max(b.abs());
        }
        // Inequalities.
        self.ineq
            .iter_mut()
            .zip(qp.h())
            .for_each(|(ri, hi)| *ri = -hi);
        qp.g().mul_add(1.0, x, &mut self.ineq);
        for (r, &h) in self.ineq.iter().zip(qp.h()) {
            if h.is_finite() {
                primal = primal.max(*r);
                pscale = pscale.max((r + h).abs()).max(h.abs());
            }
        }
        // Bounds.
        for i in 0..n {
            primal = primal.max(qp.lb()[i] - x[i]).max(x[i] - qp.ub()[i]);
        }
        // Dual residual.
        let d = &mut self.dual;
        d.iter_mut().for_each(|v| *v = 0.0);
        qp.p().mul_add(1.0, x, d);
        let dscale = inf(d).max(inf(qp.q())).max(inf(z_box));
        let xpx = dot(x, d);
        let qx = dot(qp.q(), x);
        for i in 0..n {
            d[i] += qp.q()[i] + z_box[i];
        }
        qp.a().tmul_add(1.0, y, d);
        qp.g().tmul_add(1.0, z, d);
        let dual = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // Duality gap.
        let by = dot(qp.b(), y);
        let mut gap = xpx + qx + by;
        let mut gscale = xpx.abs().max(qx.abs()).max(by.abs());
        let mut hz = 0.0;
        for (&h, &zi) in qp.h().iter().zip(z) {
            if h.is_finite() {
                hz += h * zi;
            }
        }
        gap += hz;
        gscale = gscale.max(hz.abs());
        let mut bz = 0.0;
        for i in 0..n {
            let zb = z_box[i];
            if zb < 0.0 && qp.lb()[i].is_finite() {
                bz += qp.lb()[i] * zb;
            }
            if zb > 0.0 && qp.ub()[i].is_finite() {
                bz += qp.ub()[i] * zb;
            }
        }
        gap += bz;
        gscale = gscale.max(bz.abs());
        self.primal_scale = pscale;
        self.dual_scale = dscale;
        self.gap_scale = gscale;
        let nan_to_inf = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
        Metrics {
            primal_residual: nan_to_inf(primal),
            dual_residual: nan_to_inf(dual),
            duality_gap: nan_to_inf(gap.abs()),
            objective: 0.5 * xpx + qx,
        }
    }
}

/// Computes the metrics of a candidate solution (allocates its buffers; solvers that evaluate
/// every iteration keep a [`MetricsWork`]).
pub fn compute_metrics(qp: &Qp, x: &[f64], y: &[f64], z: &[f64], z_box: &[f64]) -> Metrics {
    MetricsWork::new(qp).evaluate(qp, x, y, z, z_box)
}

/// The duality gap of (x, y, z, z_box) on `qp` as [`MetricsWork::evaluate`] defines it, summed
/// in double-double ([`crate::dd::DoubleDouble`]): the gap of the point itself, without the
/// rounding of its f64 evaluation. Returns (|gap|, the sum of its terms' magnitudes — the scale
/// an f64 evaluation rounds against); `None` for vectors of the wrong length. For telling a gap
/// the point has from one its evaluation adds (`problems/examples/hqp_replay.rs`).
pub fn duality_gap_extended(
    qp: &Qp,
    x: &[f64],
    y: &[f64],
    z: &[f64],
    z_box: &[f64],
) -> Option<(f64, f64)> {
    let n = qp.n();
    if x.len() != n || y.len() != qp.n_eq() || z.len() != qp.n_ineq() || z_box.len() != n {
        return None;
    }
    let mut g = crate::dd::DoubleDouble::default();
    let mut size = 0.0;
    let mut term = |g: &mut crate::dd::DoubleDouble, a: f64, b: f64| {
        g.add_prod(a, b);
        size += (a * b).abs();
    };
    for (i, j, v) in qp.p().iter() {
        // v·xᵢ exactly as p + e, then each times xⱼ.
        let p = v * x[i];
        term(&mut g, p, x[j]);
        g.add_prod(v.mul_add(x[i], -p), x[j]);
    }
    for (&q, &xi) in qp.q().iter().zip(x) {
        term(&mut g, q, xi);
    }
    for (&b, &yi) in qp.b().iter().zip(y) {
        term(&mut g, b, yi);
    }
    for (&h, &zi) in qp.h().iter().zip(z) {
        if h.is_finite() {
            term(&mut g, h, zi);
        }
    }
    for i in 0..n {
        let zb = z_box[i];
        if zb < 0.0 && qp.lb()[i].is_finite() {
            term(&mut g, qp.lb()[i], zb);
        }
        if zb > 0.0 && qp.ub()[i].is_finite() {
            term(&mut g, qp.ub()[i], zb);
        }
    }
    Some((g.value().abs(), size))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CscMatrix;

    /// The gap of a point on dependent equality rows, consistent only to rounding, carries
    /// the multipliers times the residual: with y = (500, −500) on x₀ = 1, x₀ = 1 + 1e-11, the
    /// gap bᵀy = −5e-9 is what the primal residual 1e-11 implies, and the relative test at
    /// 1e-9 accepts it; a gap beyond that part is still refused.
    #[test]
    fn the_stop_test_excuses_the_gap_the_accepted_residual_implies() {
        let b = vec![1.0, 1.0 + 1e-11];
        let qp = Qp::builder(CscMatrix::zeros(1, 1), vec![0.0])
            .equalities(CscMatrix::from_dense(2, 1, &[1.0, 1.0]).unwrap(), b.clone())
            .build()
            .unwrap();
        let test = StopTest::new(1e-9, 1e-9, &qp);
        let mut work = MetricsWork::new(&qp);
        let y = [500.0, -500.0];
        let m = work.evaluate(&qp, &[1.0], &y, &[], &[0.0]);
        assert!(m.duality_gap > 4e-9 && m.primal_residual < 2e-11, "{m:?}");
        assert!(test.accept(&m, &work, &qp, &y, &[]));
        // An inactive row x₀ ≤ 2 with a multiplier 1e-8 adds 2e-8 of complementarity to the
        // gap, which no residual implies: refused.
        let qp = Qp::builder(CscMatrix::zeros(1, 1), vec![0.0])
            .equalities(CscMatrix::from_dense(2, 1, &[1.0, 1.0]).unwrap(), b)
            .inequalities(CscMatrix::from_dense(1, 1, &[1.0]).unwrap(), vec![2.0])
            .build()
            .unwrap();
        let test = StopTest::new(1e-9, 1e-9, &qp);
        let mut work = MetricsWork::new(&qp);
        let m = work.evaluate(&qp, &[1.0], &y, &[1e-8], &[0.0]);
        assert!(m.duality_gap > 1e-8, "{m:?}");
        assert!(!test.accept(&m, &work, &qp, &y, &[1e-8]), "{m:?}");
    }

    #[test]
    fn metrics_of_known_solution() {
        // min ½(x0² + x1²) - x0  s.t. x0 + x1 = 1, x1 ≤ 0.2, x0 ≤ 0.7 (bound).
        // Optimum: x = (0.7, 0.3)? x1 ≤ 0.2 binds first: x = (0.8, 0.2) violates ub 0.7.
        // Take x = (0.7, 0.3) infeasible for G; use metrics to see the primal residual.
        let qp = Qp::builder(CscMatrix::identity(2), vec![-1.0, 0.0])
            .equalities(CscMatrix::from_dense(1, 2, &[1.0, 1.0]).unwrap(), vec![1.0])
            .inequalities(CscMatrix::from_dense(1, 2, &[0.0, 1.0]).unwrap(), vec![0.2])
            .bounds(vec![f64::NEG_INFINITY; 2], vec![0.7, f64::INFINITY])
            .build()
            .unwrap();
        let m = compute_metrics(&qp, &[0.7, 0.3], &[0.0], &[0.0], &[0.0, 0.0]);
        assert!((m.primal_residual - 0.1).abs() < 1e-15);
        // Dual residual of zero multipliers: ‖Px + q‖ = ‖(-0.3, 0.3)‖ = 0.3.
        assert!((m.dual_residual - 0.3).abs() < 1e-15);
        // A true KKT point does not exist here (infeasible: x0 ≤ 0.7, x1 ≤ 0.2, x0 + x1 = 1).
        // Check the gap formula on multipliers: y = 1, z = 2, z_box = (3, 0).
        let m = compute_metrics(&qp, &[0.7, 0.3], &[1.0], &[2.0], &[3.0, 0.0]);
        let expected = (0.49 + 0.09) - 0.7 + 1.0 + 0.2 * 2.0 + 0.7 * 3.0;
        assert!((m.duality_gap - expected).abs() < 1e-14);
        let (gap, size) =
            duality_gap_extended(&qp, &[0.7, 0.3], &[1.0], &[2.0], &[3.0, 0.0]).unwrap();
        assert!((gap - expected).abs() < 1e-14, "{gap}");
        assert!(
            (size - (0.49 + 0.09 + 0.7 + 1.0 + 0.4 + 2.1)).abs() < 1e-14,
            "{size}"
        );
        assert!(duality_gap_extended(&qp, &[0.7], &[1.0], &[2.0], &[3.0, 0.0]).is_none());
        assert!((m.objective - (0.29 - 0.7)).abs() < 1e-15);
    }

    /// A gap whose terms cancel below f64's rounding: qᵀx = 1e17 and bᵀy = −1e17 + 3 (as the
    /// sum of two products). The f64 evaluation reports 0, the double-double one 3.
    #[test]
    fn the_extended_gap_keeps_what_f64_rounds_away() {
        let qp = Qp::builder(CscMatrix::zeros(1, 1), vec![1e17])
            .equalities(
                CscMatrix::from_dense(2, 1, &[1.0, 1.0]).unwrap(),
                vec![1.0, 1.0],
            )
            .build()
            .unwrap();
        let (x, y) = ([1.0], [-1e17, 3.0]);
        assert_eq!(compute_metrics(&qp, &x, &y, &[], &[0.0]).duality_gap, 0.0);
        let (gap, size) = duality_gap_extended(&qp, &x, &y, &[], &[0.0]).unwrap();
        assert_eq!(gap, 3.0);
        assert_eq!(size, 2e17 + 3.0);
    }

    #[test]
    fn kkt_point_has_zero_metrics() {
        // min ½ x² - 2x  s.t. x ≤ 1 (bound): x = 1, z_box = 1 (upper bound active).
        let qp = Qp::builder(CscMatrix::identity(1), vec![-2.0])
            .bounds(vec![f64::NEG_INFINITY], vec![1.0])
            .build()
            .unwrap();
        let m = compute_metrics(&qp, &[1.0], &[], &[], &[1.0]);
        assert_eq!(m.primal_residual, 0.0);
        assert_eq!(m.dual_residual, 0.0);
        assert_eq!(m.duality_gap, 0.0);
        assert!(ToleranceProfile::High.success(Status::Solved, &m));
        assert!(!ToleranceProfile::High.success(Status::MaxIterations, &m));
        // Wrong lengths: no metrics.
        assert_eq!(
            compute_metrics(&qp, &[1.0, 2.0], &[], &[], &[1.0]).primal_residual,
            f64::INFINITY
        );
    }
}
