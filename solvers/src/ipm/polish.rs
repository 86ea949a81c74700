//! A crossover from the interior point's best iterate onto the face it identified: when a
//! solve ends without meeting the tolerance (stalled or out of iterations, the fallback
//! equilibration's attempt included), the rows with
//! zⱼ > sⱼ are taken as active, the QP is solved with them as equalities
//! ([`crate::polish::solve_on_active`]), and the point is accepted when the suite's metrics
//! of the original problem meet the tolerance; else the guess is corrected — rows whose
//! multiplier came out negative leave it, inactive rows the point violates join it — and
//! solved again, `polish_corrections` times at most.
//!
//! Why: the endgame can stall (μ at the floor that δ and rounding set) or run out of
//! iterations when the face is already identified; on it one refined KKT solve gives a gap
//! at the rounding of that solve. Measured: random QPs stopped after 7 iterations go from a
//! gap of 2e-4 to 1e-14 (`tests/own_solvers.rs`); on the whole Maros–Meszaros set at high it
//! gains QADLITTL (gap 3e-11) and AUG2DQP, QISRAEL and QSCAGR25 (gaps 0 by rounding, on
//! objectives of 7e6–2e8), and at mid one wbc-hqp cascade over dr-ipm (ill-conditioned-0001).
//! It does not reach what rounding forbids: most of dr-ipm's other
//! high-profile failures there are an absolute 1e-9 on the gap of objectives of 1e6–1e12, which
//! the crossover's point misses too, and faces whose KKT system is singular (LISWET,
//! STADAT1, and the thesis-form wbc-qp, whose redundant contact rows leave 12 dependent
//! directions on the face of ch3-1's tick-400 instance) stop its refinement at 1e-9–1e-6.

use crate::metrics::StopTest;
use crate::polish::{clip, solve_on_active, wrong_signs, ActiveRow, PolishOptions, Polisher};
use crate::{CscMatrix, MetricsWork, Qp, SolverOutput};

use super::data::IpmData;
use super::variables::Iterate;
use super::IpmSettings;

/// What a crossover did.
pub(crate) struct Crossover {
    /// Whether the last point met the tolerance (then it is in `out`).
    pub solved: bool,
    /// Factorisations it took.
    pub factorizations: u32,
}

/// Tries to cross over from `it` (the best iterate, restored by the caller); writes the point
/// into `out` only when it meets `tol`.
pub(crate) fn crossover(
    data: &IpmData,
    qp: &Qp,
    it: &Iterate,
    metrics: &mut MetricsWork,
    tol: &StopTest,
    opts: &IpmSettings,
    out: &mut SolverOutput,
) -> Crossover {
    let (me, m) = (data.me, data.m);
    let mut active: Vec<bool> = (0..m).map(|j| it.z[j] > it.s[j]).collect();
    let mut polisher = Polisher::default();
    let mut done = Crossover {
        solved: false,
        factorizations: 0,
    };
    let mut trial = out.clone();
    let mut y = vec![0.0; me];
    let mut z = vec![0.0; m];
    let mut slack = vec![0.0; m];
    for _ in 0..=opts.polish_corrections {
        let rows: Vec<ActiveRow> = (0..me)
            .map(|k| ActiveRow {
                row: k,
                side: 0.0,
                rhs: data.b()[k],
            })
            .chain((0..m).filter(|&j| active[j]).map(|j| ActiveRow {
                row: me + j,
                side: 1.0,
                rhs: data.h_hat[j],
            }))
            .collect();
        let lambda0: Vec<f64> = rows
            .iter()
            .map(|a| match a.row.checked_sub(me) {
                None => it.y[a.row],
                Some(j) => it.z[j],
            })
            .collect();
        // Dependent active rows want δ_y large, nearly free directions of P want it small:
        // the larger first, as admm's polish does. Each from the iterate (the refinement's
        // proximal steps stay near it along the face's free directions) and, with the same
        // factorisation, from zero (the plain solve; better where the iterate is far off).
        let mut solved = None;
        let attempts = [opts.polish_delta_dual, opts.polish_delta]
            .into_iter()
            .flat_map(|dd| [(dd, true), (dd, false)]);
        for (delta_dual, from_iterate) in attempts {
            let polish = PolishOptions {
                delta: opts.polish_delta,
                delta_dual,
                refine: opts.polish_refine_iterations,
                backend: opts.backend,
            };
            let rows_of = |r: &[usize]| data.rows_matrix(r);
            let start = from_iterate.then_some((&it.x[..], &lambda0[..]));
            let Some((x, lambda)) = solve_on_active(
                data.p(),
                data.q(),
                &rows,
                start,
                rows_of,
                &polish,
                &mut polisher,
            ) else {
                continue;
            };
            y.iter_mut().for_each(|v| *v = 0.0);
            z.iter_mut().for_each(|v| *v = 0.0);
            for (a, &v) in rows.iter().zip(&lambda) {
                match a.row.checked_sub(me) {
                    None => y[a.row] = v,
                    Some(j) => z[j] = clip(a.side, v),
                }
            }
            data.unscale_into(&x, &y, &z, &mut trial);
            let mt = metrics.evaluate(qp, &trial.x, &trial.y, &trial.z, &trial.z_box);
            if tol.accept(&mt, metrics, qp, &trial.y, &trial.z) {
                out.x.copy_from_slice(&trial.x);
                out.y.copy_from_slice(&trial.y);
                out.z.copy_from_slice(&trial.z);
                out.z_box.copy_from_slice(&trial.z_box);
                done.solved = true;
                done.factorizations = polisher.factorizations;
                return done;
            }
            solved = Some((x, lambda));
        }
        let Some((x, lambda)) = solved else {
            break;
        };
        // Correct the guess: negative multipliers leave, violated inactive rows join.
        let mut changed = false;
        for k in wrong_signs(&rows, &lambda) {
            if let Some(j) = rows[k].row.checked_sub(me) {
                active[j] = false;
                changed = true;
            }
        }
        slack.iter_mut().for_each(|v| *v = 0.0);
        data.ghat_mul_add(&x, &mut slack);
        for j in 0..m {
            let violation = slack[j] - data.h_hat[j];
            if !active[j] && violation > 1e-12 * (1.0 + data.h_hat[j].abs()) {
                active[j] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    done.factorizations = polisher.factorizations;
    done
}

impl IpmData {
    /// The rows `rows` of the one-sided form (ascending; `0..me` the equality rows, then
    /// `me + j` the inequality row j of Ĝ), stacked in that order.
    pub fn rows_matrix(&self, rows: &[usize]) -> CscMatrix {
        let (me, mg, nl) = (self.me, self.mg, self.layout.lower.len());
        let eq: Vec<usize> = rows.iter().copied().filter(|&r| r < me).collect();
        let g: Vec<usize> = rows
            .iter()
            .filter_map(|&r| r.checked_sub(me).filter(|&j| j < mg))
            .collect();
        let bounds: Vec<(usize, f64)> = rows
            .iter()
            .filter_map(|&r| r.checked_sub(me + mg))
            .map(|j| match j.checked_sub(nl) {
                None => (self.layout.lower[j], -1.0),
                Some(k) => (self.layout.upper[k], 1.0),
            })
            .collect();
        let a = self.a().select_rows(&eq, &vec![1.0; eq.len()]);
        let gs = self.g().select_rows(&g, &vec![1.0; g.len()]);
        let nb = bounds.len();
        let b = CscMatrix::from_triplets(
            nb,
            self.n,
            &(0..nb).collect::<Vec<_>>(),
            &bounds.iter().map(|b| b.0).collect::<Vec<_>>(),
            &bounds.iter().map(|b| b.1).collect::<Vec<_>>(),
        )
        .expect("unit rows of in-range variables");
        CscMatrix::vstack(&[&a, &gs, &b]).expect("blocks of n columns")
    }
}
