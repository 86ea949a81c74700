//! The workspace of the algorithms: every buffer they fill, sized once from a [`Model`].

use crate::error::ModelError;
use crate::joint_transform::RotKind;
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, SE3};
use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

/// Buffers for every algorithm of the crate, made once by [`Data::new`]; the algorithms never
/// allocate. Each algorithm's documentation says which fields it fills; fields not listed there
/// keep whatever an earlier call left in them.
///
/// Per-body quantities are indexed like `Model::bodies()` and are expressed in the body's own
/// frame unless their name says otherwise (`o_*` = world).
#[derive(Clone, Debug)]
pub struct Data {
    pub(crate) nbodies: usize,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    pub(crate) ncontacts: usize,

    /// Pose of each body in its parent's frame (the world for the root).
    pub li_m_i: Vec<SE3>,
    /// The structure of each `li_m_i` rotation (axis-aligned or general), for the fast actions.
    pub(crate) li_rot: Vec<RotKind>,
    /// Pose of each body in the world frame.
    pub o_m_i: Vec<SE3>,
    /// Spatial velocity of each body, body coordinates.
    pub v: Vec<Motion>,
    /// Spatial acceleration of each body, body coordinates (true acceleration, no gravity term);
    /// with zero q̈ these are the velocity-product ("drift") accelerations that give J̇q̇.
    pub a: Vec<Motion>,
    /// Spatial acceleration plus the fictitious upward gravity acceleration (RNEA, ABA).
    pub a_gf: Vec<Motion>,
    /// Net spatial force transmitted by each body's joint (RNEA), body coordinates.
    pub f: Vec<Force>,

    /// Joint torques / generalised forces (RNEA), length nv.
    pub tau: DVector<f64>,
    /// Joint-space mass matrix M (CRBA), nv × nv.
    pub m: DMatrix<f64>,
    /// Joint accelerations (ABA), length nv.
    pub ddq: DVector<f64>,

    /// Composite inertia of each body's subtree, body coordinates (CRBA, centroidal algorithms).
    pub ic: Vec<Inertia>,
    /// Time derivative of `ic` due to the motion of the subtree relative to its body (thesis's
    /// O(N) algorithm), body coordinates.
    pub ic_dot: Vec<Inertia>,

    /// Per body, the sum over the joints of its subtree of `Ȧ_G,j q̇_j` before the transform to
    /// the COM frame, in body coordinates (thesis's O(N) algorithm).
    pub bg_sub: Vec<Force>,
    /// Centroidal momentum matrix A_G, 6 × nv, rows [angular; linear] about the COM, world axes.
    pub ag: DMatrix<f64>,
    /// Centroidal momentum h_G = A_G v, [angular; linear].
    pub hg: Vector6<f64>,
    /// b_G = Ȧ_G v (thesis's O(N) algorithm).
    pub bg: Vector6<f64>,
    /// A_G from the reference computation (CRBA, Wensing & Orin 2016).
    pub ag_ref: DMatrix<f64>,
    /// b_G from the reference computation (RNEA, Wensing & Orin 2016).
    pub bg_ref: Vector6<f64>,

    /// Centre of mass, world coordinates.
    pub com: Vector3<f64>,
    /// Velocity of the centre of mass, world coordinates.
    pub vcom: Vector3<f64>,
    /// Jacobian of the centre of mass, 3 × nv, world coordinates.
    pub j_com: DMatrix<f64>,
    /// Mass of each body's subtree (COM Jacobian).
    pub subtree_mass: Vec<f64>,
    /// First moment of mass of each body's subtree, world coordinates (COM Jacobian).
    pub subtree_h: Vec<Vector3<f64>>,

    /// Position of each contact point, world coordinates.
    pub contact_positions: Vec<Vector3<f64>>,
    /// Stacked point Jacobians of the contact points, 3·nc × nv, world coordinates.
    pub contact_jacobian: DMatrix<f64>,
    /// Stacked J̇q̇ of the contact points, length 3·nc, world coordinates.
    pub contact_bias: DVector<f64>,

    /// Articulated-body inertias (ABA).
    pub ia: Vec<Matrix6<f64>>,
    /// Articulated-body bias forces (ABA).
    pub pa: Vec<Force>,
    /// Velocity-product accelerations `c_i = v_i × S_i q̇_i` (ABA).
    pub c: Vec<Motion>,
    /// `U_i = IA_i S_i` of each one-degree-of-freedom joint (ABA).
    pub u_vec: Vec<Vector6<f64>>,
    /// `1 / (S_iᵀ U_i)` (ABA).
    pub d_inv: Vec<f64>,
    /// `τ_i − S_iᵀ p_i` (ABA).
    pub u_scalar: Vec<f64>,
}

impl Data {
    /// All buffers for `model`, zero-filled.
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        let nv = model.nv();
        let nc = model.contact_points().len();
        Self {
            nbodies: nb,
            nq: model.nq(),
            nv,
            ncontacts: nc,
            li_m_i: vec![SE3::identity(); nb],
            li_rot: vec![RotKind::General; nb],
            o_m_i: vec![SE3::identity(); nb],
            v: vec![Motion::zero(); nb],
            a: vec![Motion::zero(); nb],
            a_gf: vec![Motion::zero(); nb],
            f: vec![Force::zero(); nb],
            tau: DVector::zeros(nv),
            m: DMatrix::zeros(nv, nv),
            ddq: DVector::zeros(nv),
            ic: vec![Inertia::zero(); nb],
            ic_dot: vec![Inertia::zero(); nb],
            bg_sub: vec![Force::zero(); nb],
            ag: DMatrix::zeros(6, nv),
            hg: Vector6::zeros(),
            bg: Vector6::zeros(),
            ag_ref: DMatrix::zeros(6, nv),
            bg_ref: Vector6::zeros(),
            com: Vector3::zeros(),
            vcom: Vector3::zeros(),
            j_com: DMatrix::zeros(3, nv),
            subtree_mass: vec![0.0; nb],
            subtree_h: vec![Vector3::zeros(); nb],
            contact_positions: vec![Vector3::zeros(); nc],
            contact_jacobian: DMatrix::zeros(3 * nc, nv),
            contact_bias: DVector::zeros(3 * nc),
            ia: vec![Matrix6::zeros(); nb],
            pa: vec![Force::zero(); nb],
            c: vec![Motion::zero(); nb],
            u_vec: vec![Vector6::zeros(); nb],
            d_inv: vec![0.0; nb],
            u_scalar: vec![0.0; nb],
        }
    }

    /// Errors unless this data was made for a model of the same shape as `model`.
    pub fn check(&self, model: &Model) -> Result<(), ModelError> {
        if self.nbodies != model.nbodies()
            || self.nq != model.nq()
            || self.nv != model.nv()
            || self.ncontacts != model.contact_points().len()
        {
            return Err(ModelError::DataMismatch(format!(
                "data has {} bodies, nq {}, nv {}, {} contacts; model '{}' has {}, {}, {}, {}",
                self.nbodies,
                self.nq,
                self.nv,
                self.ncontacts,
                model.name(),
                model.nbodies(),
                model.nq(),
                model.nv(),
                model.contact_points().len()
            )));
        }
        Ok(())
    }
}
