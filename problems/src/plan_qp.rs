//! `plan-qp`: the chapter 5 centroidal walking planner (P1).
//!
//! Over a horizon of N points, 29 variables per point (5.7): angular momentum k (3), its rate k̇
//! (3), the two feet's forces λ₁, λ₂ (6), their pyramid weights β (8), COM position r (3),
//! velocity ṙ (3), acceleration r̈ (3). Forces are normalised by the weight, λ = m‖g‖ λ̃.
//!
//! - symplectic Euler (k = 1…N−1): ṙ[k+1] = ṙ[k] + r̈[k+1]Δt, r[k+1] = r[k] + ṙ[k+1]Δt,
//!   k[k+1] = k[k] + k̇[k+1]Δt;
//! - dynamics at every point: m r̈ = m g + Σ λ_j (5.1a), k̇ = Σ s_j × λ_j (5.2) with the lever
//!   arms s_j = c̄_j − r̄ fixed beforehand; λ_j = W_j β_j, β ≥ 0 (5.6); nᵀλ_swing = 0;
//! - r[1] = r_i, ṙ[1] = ṙ_i, r[N] = r_f, ṙ[N] = ṙ_f;
//! - cost ½ Σ (‖k − k̄‖² + ‖r − r̄‖² + Σ_i ‖(r + s_i) − c̄_i‖²), k̄, r̄ from the kinematic planner
//!   (initially zero momentum and the interpolation (5.4)), c̄ from Raibert's heuristic (5.3).

use dynamics::nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use solvers::{CscMatrix, Qp};

use crate::assembly::Triplets;
use crate::contacts::Contact;
use crate::ProblemError;

/// Variables per planning point.
pub const VARS_PER_POINT: usize = 29;

/// Offsets of the blocks inside one point's 29 variables.
pub mod offsets {
    /// Angular momentum k.
    pub const MOMENTUM: usize = 0;
    /// Its rate k̇.
    pub const MOMENTUM_RATE: usize = 3;
    /// Normalised forces λ̃₁, λ̃₂.
    pub const FORCES: usize = 6;
    /// Pyramid weights β₁, β₂.
    pub const BETA: usize = 12;
    /// COM position r.
    pub const COM: usize = 20;
    /// COM velocity ṙ.
    pub const COM_VELOCITY: usize = 23;
    /// COM acceleration r̈.
    pub const COM_ACCELERATION: usize = 26;
}

/// Which feet touch at each planning point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gait {
    /// `stance[k][j]`: foot j is on the ground at point k.
    pub stance: Vec<[bool; 2]>,
}

impl Gait {
    /// Single support alternating every `period` points, foot 1 first (chapter 5: every 10).
    pub fn alternating(horizon: usize, period: usize) -> Self {
        let period = period.max(1);
        Self {
            stance: (0..horizon)
                .map(|k| {
                    let first = (k / period).is_multiple_of(2);
                    [first, !first]
                })
                .collect(),
        }
    }

    /// Horizon length.
    pub fn len(&self) -> usize {
        self.stance.len()
    }

    /// Whether the gait is empty.
    pub fn is_empty(&self) -> bool {
        self.stance.is_empty()
    }
}

/// Default force regularisation of [`PlanQpParams::force_regularization`].
pub const DEFAULT_FORCE_REGULARIZATION: f64 = 1e-3;

/// Parameters of one planning problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanQpParams {
    /// Time step Δt.
    pub dt: f64,
    /// Robot mass m.
    pub mass: f64,
    /// Gravity g.
    pub gravity: Vector3<f64>,
    /// Friction coefficient of the pyramids.
    pub mu: f64,
    /// Initial COM position r_i and velocity ṙ_i.
    pub com_initial: (Vector3<f64>, Vector3<f64>),
    /// Final COM position r_f and velocity ṙ_f.
    pub com_final: (Vector3<f64>, Vector3<f64>),
    /// Height of the COM above the ground (footholds lie this far below r).
    pub com_height: f64,
    /// Lateral (x) offsets of the two feet from the COM.
    pub foot_offsets: [f64; 2],
    /// Weight ε of ½ε‖λ̃‖² added to the cost. The thesis's solver regularises every variable in
    /// its objective ((3.2): δ/2 xᵀx), which is what makes its forces smooth; the solvers here
    /// do not bias the objective, so the family states that term explicitly. Without it the
    /// vertical forces of (P1) are free to go bang-bang (the COM cost hardly notices millimetre
    /// drops). 0 gives (P1) as printed.
    pub force_regularization: f64,
}

/// The targets (P1) tracks and the lever arms it assumes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanTargets {
    /// k̄[k].
    pub momentum: Vec<Vector3<f64>>,
    /// r̄[k].
    pub com: Vec<Vector3<f64>>,
    /// c̄_j[k]: where foot j is (stance) or is headed (swing).
    pub footholds: Vec<[Vector3<f64>; 2]>,
}

impl PlanTargets {
    /// The first guess: no angular momentum, the COM interpolated linearly (5.4), footholds by
    /// Raibert's heuristic (5.3) at each touchdown, c_z = r_z + ½ v_z Δt_s, held through the
    /// stance (a foot on the ground at the first point keeps its place under the initial COM).
    pub fn initial(params: &PlanQpParams, gait: &Gait) -> Self {
        let n = gait.len();
        let (ri, vi) = params.com_initial;
        let (rf, _vf) = params.com_final;
        let denom = (n.max(2) - 1) as f64;
        let com: Vec<Vector3<f64>> = (0..n)
            .map(|k| ri + (k as f64 / denom) * (rf - ri))
            .collect();
        let vel = if n > 1 {
            (rf - ri) / (denom * params.dt)
        } else {
            vi
        };
        let mut footholds = vec![[Vector3::zeros(); 2]; n];
        for j in 0..2 {
            // Stance phases of foot j: [start, end).
            let mut k = 0;
            let mut current = Vector3::new(
                ri.x + params.foot_offsets[j],
                ri.y - params.com_height,
                ri.z,
            );
            while k < n {
                if gait.stance[k][j] {
                    let start = k;
                    while k < n && gait.stance[k][j] {
                        k += 1;
                    }
                    let stance_time = (k - start) as f64 * params.dt;
                    let r = com[start];
                    if start > 0 {
                        // A touchdown: Raibert's foothold. A foot on the ground at the start
                        // stays where it stands.
                        current = Vector3::new(
                            r.x + params.foot_offsets[j],
                            r.y - params.com_height,
                            r.z + 0.5 * vel.z * stance_time,
                        );
                    }
                    for f in footholds.iter_mut().take(k).skip(start) {
                        f[j] = current;
                    }
                } else {
                    footholds[k][j] = current;
                    k += 1;
                }
            }
            // Swing points head for the next foothold. A swing that runs past the horizon heads
            // for the foothold Raibert's rule gives the touchdown after it.
            let period = gait.stance.iter().take_while(|s| s[0]).count().max(1);
            let last = com[n - 1];
            let mut next = if gait.stance[n - 1][j] {
                current
            } else {
                Vector3::new(
                    last.x + params.foot_offsets[j],
                    last.y - params.com_height,
                    last.z + vel.z * params.dt + 0.5 * vel.z * period as f64 * params.dt,
                )
            };
            for k in (0..n).rev() {
                if gait.stance[k][j] {
                    next = footholds[k][j];
                } else {
                    footholds[k][j] = next;
                }
            }
        }
        Self {
            momentum: vec![Vector3::zeros(); n],
            com,
            footholds,
        }
    }
}

/// A plan-qp instance.
#[derive(Clone, Debug)]
pub struct PlanQp {
    /// The QP over 29 N variables.
    pub qp: Qp,
    /// Horizon N.
    pub horizon: usize,
}

impl PlanQp {
    /// Variable index of block `offset` (see [`offsets`]), component `i`, at point `k`.
    pub fn index(k: usize, offset: usize, i: usize) -> usize {
        k * VARS_PER_POINT + offset + i
    }

    /// A 3-vector block of a solution at point k.
    pub fn block(x: &[f64], k: usize, offset: usize) -> Vector3<f64> {
        let b = Self::index(k, offset, 0);
        Vector3::new(x[b], x[b + 1], x[b + 2])
    }
}

fn check(params: &PlanQpParams, gait: &Gait, targets: &PlanTargets) -> Result<(), ProblemError> {
    let n = gait.len();
    if n < 2 {
        return Err(ProblemError::invalid(
            "the horizon needs at least two points",
        ));
    }
    if targets.momentum.len() != n || targets.com.len() != n || targets.footholds.len() != n {
        return Err(ProblemError::invalid(format!(
            "targets have {}, {} and {} points for a horizon of {n}",
            targets.momentum.len(),
            targets.com.len(),
            targets.footholds.len()
        )));
    }
    if !(params.dt > 0.0 && params.dt.is_finite() && params.mass > 0.0 && params.mu > 0.0) {
        return Err(ProblemError::invalid("dt, mass and μ must be positive"));
    }
    if !(params.force_regularization >= 0.0 && params.force_regularization.is_finite()) {
        return Err(ProblemError::invalid(
            "the force regularisation must be finite and non-negative",
        ));
    }
    let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    let boundary = [
        params.com_initial.0,
        params.com_initial.1,
        params.com_final.0,
        params.com_final.1,
        params.gravity,
    ];
    let mut all = targets
        .momentum
        .iter()
        .chain(&targets.com)
        .chain(targets.footholds.iter().flatten())
        .chain(&boundary);
    if !all.all(finite) {
        return Err(ProblemError::invalid(
            "a target or a boundary condition is not finite",
        ));
    }
    Ok(())
}

/// Builds (P1).
pub fn build_plan_qp(
    params: &PlanQpParams,
    gait: &Gait,
    targets: &PlanTargets,
) -> Result<PlanQp, ProblemError> {
    use offsets::*;
    check(params, gait, targets)?;
    let n = gait.len();
    let nvar = VARS_PER_POINT * n;
    let idx = PlanQp::index;
    let weight = params.mass * params.gravity.norm();
    let g = params.gravity;
    let contact = Contact {
        point: 0,
        name: "foot".into(),
        normal: Vector3::y(),
        tangent1: Vector3::x(),
        tangent2: Vector3::z(),
        mu: params.mu,
    };
    let w = contact.basis();
    let mut a = Triplets::default();
    let mut b = Vec::new();
    let mut row = 0;
    let mut eq = |a: &mut Triplets, entries: &[(usize, f64)], rhs: f64| {
        for &(c, v) in entries {
            a.push(row, c, v);
        }
        b.push(rhs);
        row += 1;
    };
    let dt = params.dt;
    for k in 0..n - 1 {
        for i in 0..3 {
            // ṙ[k+1] − ṙ[k] − Δt r̈[k+1] = 0
            eq(
                &mut a,
                &[
                    (idx(k + 1, COM_VELOCITY, i), 1.0),
                    (idx(k, COM_VELOCITY, i), -1.0),
                    (idx(k + 1, COM_ACCELERATION, i), -dt),
                ],
                0.0,
            );
            // r[k+1] − r[k] − Δt ṙ[k+1] = 0
            eq(
                &mut a,
                &[
                    (idx(k + 1, COM, i), 1.0),
                    (idx(k, COM, i), -1.0),
                    (idx(k + 1, COM_VELOCITY, i), -dt),
                ],
                0.0,
            );
            // k[k+1] − k[k] − Δt k̇[k+1] = 0
            eq(
                &mut a,
                &[
                    (idx(k + 1, MOMENTUM, i), 1.0),
                    (idx(k, MOMENTUM, i), -1.0),
                    (idx(k + 1, MOMENTUM_RATE, i), -dt),
                ],
                0.0,
            );
        }
    }
    for k in 0..n {
        // r̈ − ‖g‖ m/m Σ λ̃ = g  (m r̈ = m g + Σ λ, λ = m‖g‖ λ̃).
        for i in 0..3 {
            eq(
                &mut a,
                &[
                    (idx(k, COM_ACCELERATION, i), 1.0),
                    (idx(k, FORCES, i), -g.norm()),
                    (idx(k, FORCES, 3 + i), -g.norm()),
                ],
                g[i],
            );
        }
        // k̇ − m‖g‖ Σ s_j × λ̃_j = 0 with s_j = c̄_j − r̄.
        let s: Vec<Vector3<f64>> = (0..2)
            .map(|j| targets.footholds[k][j] - targets.com[k])
            .collect();
        for i in 0..3 {
            let mut entries = vec![(idx(k, MOMENTUM_RATE, i), 1.0)];
            for (j, sj) in s.iter().enumerate() {
                // (s × λ)_i = Σ_l [s]×[i][l] λ_l
                let cross = [[0.0, -sj.z, sj.y], [sj.z, 0.0, -sj.x], [-sj.y, sj.x, 0.0]];
                for l in 0..3 {
                    if cross[i][l] != 0.0 {
                        entries.push((idx(k, FORCES, 3 * j + l), -weight * cross[i][l]));
                    }
                }
            }
            eq(&mut a, &entries, 0.0);
        }
        // λ̃_j − W β_j = 0.
        for j in 0..2 {
            for i in 0..3 {
                let mut entries = vec![(idx(k, FORCES, 3 * j + i), 1.0)];
                for c in 0..4 {
                    entries.push((idx(k, BETA, 4 * j + c), -w[(i, c)]));
                }
                eq(&mut a, &entries, 0.0);
            }
            if !gait.stance[k][j] {
                // nᵀ λ̃_swing = 0.
                eq(&mut a, &[(idx(k, FORCES, 3 * j + 1), 1.0)], 0.0);
            }
        }
    }
    let (ri, vi) = params.com_initial;
    let (rf, vf) = params.com_final;
    for i in 0..3 {
        eq(&mut a, &[(idx(0, COM, i), 1.0)], ri[i]);
        eq(&mut a, &[(idx(0, COM_VELOCITY, i), 1.0)], vi[i]);
        eq(&mut a, &[(idx(n - 1, COM, i), 1.0)], rf[i]);
        eq(&mut a, &[(idx(n - 1, COM_VELOCITY, i), 1.0)], vf[i]);
    }
    let a = a.build(row, nvar);
    // Cost: ½‖k − k̄‖² + ½‖r − r̄‖² + ½ Σ_i ‖(r + s_i) − c̄_i‖². With the lever arms of this
    // problem, s_i = c̄_i − r̄, each foot term is ½‖r − r̄‖² again: 3/2 ‖r − r̄‖² in all.
    let mut pd = vec![0.0; nvar];
    let mut q = vec![0.0; nvar];
    for k in 0..n {
        for i in 0..3 {
            pd[idx(k, MOMENTUM, i)] = 1.0;
            q[idx(k, MOMENTUM, i)] = -targets.momentum[k][i];
            pd[idx(k, COM, i)] = 3.0;
            q[idx(k, COM, i)] = -3.0 * targets.com[k][i];
        }
        for i in 0..6 {
            pd[idx(k, FORCES, i)] = params.force_regularization;
        }
    }
    let diag: Vec<usize> = (0..nvar).filter(|&i| pd[i] != 0.0).collect();
    let vals: Vec<f64> = diag.iter().map(|&i| pd[i]).collect();
    let p = CscMatrix::from_triplets(nvar, nvar, &diag, &diag, &vals)?;
    let mut lb = vec![f64::NEG_INFINITY; nvar];
    for k in 0..n {
        for c in 0..8 {
            lb[idx(k, BETA, c)] = 0.0;
        }
    }
    let qp = Qp::builder(p, q)
        .equalities(a, b)
        .bounds(lb, vec![f64::INFINITY; nvar])
        .build()?;
    Ok(PlanQp { qp, horizon: n })
}
