//! The closed-loop scenarios of DESIGN.md, `ch3-0` … `ch3-4` and `ch4-1` … `ch4-4`.
//!
//! Every scenario starts at rest and is simulated at Δt = 1 ms; the thesis runs chapter 3's
//! for 8000 steps and chapter 4's for 16000 ([`Scenario::steps`]).
//!
//! | name | support | world | push on the torso (at its COM) | other |
//! | --- | --- | --- | --- | --- |
//! | ch3-0 | both feet, 8 points, μ 0.8 | flat ground | – | arms raised sideways (shoulders z ∓π/2, elbows 0, annex C.1's reference), COM target 4 cm higher |
//! | ch3-1 | both feet | flat ground | (200, 0, 100) N at 1 s for 80 steps | |
//! | ch3-2 | both feet | platform ±0.4 m/s along x | – | |
//! | ch3-3 | both feet | platform ±0.4 m/s along z | (200, 0, 0) N at 1 s for 80 steps | |
//! | ch3-4 | both feet | two platforms inclined −20° (foot 1) and +20° (foot 2) about x, moving ±0.4 m/s along z in opposite directions | (400, 0, 0) N at 1 s for 80 steps | ankles turned ∓20° so each foot lies flat on its platform |
//! | ch4-1 | foot 1, 4 points, μ 0.6 | flat ground | (150, 0, 0) N at 5 s for 100 ms | single-leg start |
//! | ch4-2 | foot 1 | platform ±0.4 m/s along x | – | single-leg start |
//! | ch4-3 | foot 1 | platform ±0.4 m/s along z | (150, 0, 0) N at 5 s for 100 ms | single-leg start |
//! | ch4-4 | both feet, 8 points | the two inclined platforms of ch3-4 | (150, 0, 0) N at 5 s for 80 steps (the thesis's text for its scenario 4) | |
//!
//! **Platforms** move as annex C.3's: 0.4 mm per 1 ms step from where they start, first towards
//! +x (or +z; for ch3-4/ch4-4 the platform of foot 1 towards +z, foot 2's towards −z), turning
//! when 0.2 m away from the start: a triangle wave of ±0.2 m, period 2 s, velocity ±0.4 m/s
//! ([`dynamics::sim::SurfaceMotion::Alternating`]). A flat platform is a 1.2 × 1.2 m square
//! under both feet, its top at the feet; an inclined one is 0.28 m wide (x) and 1 m long,
//! through its foot's ankle point. The inclined scenarios turn ankle 1 by −20° and ankle 2 by
//! +20° (annex C.3 turns ankle 1 and then sets ankle 2 back to ankle 1 + 20°, which leaves foot 2
//! flat on a +20° surface; here each foot lies on its own surface).
//!
//! **Single-leg start** (chapter 4's scenarios 1–3, 4 contacts): the robot starts on foot 1 with
//! foot 2 lifted 5 cm, at rest. The posture comes from [`single_leg_posture`]: from annex C.2's
//! posture, the base and the leg joints (arms and torso kept) are moved by Gauss–Newton so that
//! foot 1 stays where it was, flat; the COM is over the centre of foot 1 (x and z); the pelvis
//! stays upright; foot 2 stays flat, 5 cm higher (its lateral position free). The solution
//! straightens the stance leg (hip 1 pitch 0, knee 1 −0.06 rad, hip and ankle 1 roll
//! ±0.218 rad, pelvis upright and 17.5 cm higher): with a bent knee the "x then z" hip cannot
//! shift an upright pelvis sideways over a flat foot. That posture is also the posture
//! reference, and its COM the COM reference, so the robot starts balanced
//! but not at a static equilibrium of the simulated contacts (the controller has to find the
//! forces from the first tick).
//!
//! **COM reference.** The target is the initial COM plus the scenario's offset (ch3-0: +4 cm
//! in y), fixed in the world as annex C.1's (`[0; 0.1683; 0.0575]`, the initial COM 4 cm
//! higher) — [`ComReference::World`], the default. On platforms the feet then move ±0.2 m
//! under a fixed COM target: along x both feet span ±0.3 m and the target stays over them; along
//! z (ch3-3, ch4-3) and for a single foot (ch4-2, ch4-3) it leaves the support polygon, which
//! the thesis's glued feet can hold and unilateral contacts cannot.
//! [`ComReference::FollowSupport`] instead moves the target with the mean displacement of the
//! platforms under the nominal contacts (zero for the opposite platforms of ch3-4 / ch4-4), its
//! velocity fed forward through the momentum task; each turn of the platform then asks for a
//! 0.8 m/s reversal of the COM velocity at once.

use std::f64::consts::FRAC_PI_2;

use dynamics::nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use dynamics::sim::{ExternalForce, Surface, SurfaceExtent, SurfaceMotion, World};
use dynamics::spatial::{rot_x, so3_log};
use dynamics::{
    com_jacobian, contact_kinematics, forward_kinematics, frame_jacobian, integrate_in_place, Data,
    Model, ReferenceFrame,
};
use serde::{Deserialize, Serialize};

use super::ControllerKind;
use crate::contacts::{Contact, ContactSet, Feet};
use crate::{ProblemError, RobotState};

/// The scenario names, in report order.
pub const SCENARIO_NAMES: [&str; 9] = [
    "ch3-0", "ch3-1", "ch3-2", "ch3-3", "ch3-4", "ch4-1", "ch4-2", "ch4-3", "ch4-4",
];

/// How the COM target moves (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ComReference {
    /// Fixed in the world (the initial COM plus the offset).
    World,
    /// Moves with the mean displacement of the surfaces under the nominal contacts.
    FollowSupport,
    /// The capture-point (DCM) reference of [`super::CaptureReference`]: the target moves with
    /// the support as in [`ComReference::FollowSupport`], and the momentum task is asked for
    /// the COM acceleration that brings the capture point back over the support with a centre
    /// of pressure inside it.
    Capture,
}

impl ComReference {
    /// Every COM reference.
    pub const ALL: [Self; 3] = [Self::World, Self::FollowSupport, Self::Capture];

    /// Command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Self::World => "world",
            Self::FollowSupport => "follow-support",
            Self::Capture => "capture",
        }
    }

    /// Parses a name of [`ComReference::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// One closed-loop scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Name (`ch3-0` …).
    pub name: String,
    /// One line of description.
    pub description: String,
    /// Thesis chapter (3 or 4).
    pub chapter: u8,
    /// The chapter's controller.
    pub controller: ControllerKind,
    /// The thesis's number of steps.
    pub steps: usize,
    /// Time step (s).
    pub dt: f64,
    /// Friction coefficient of the surfaces and of the controller's pyramids.
    pub mu: f64,
    /// The feet the controller assumes in contact (its nominal contact set).
    pub feet: Feet,
    /// Surfaces.
    pub world: World,
    /// Pushes.
    pub pushes: Vec<ExternalForce>,
    /// Initial state (at rest).
    pub initial: RobotState,
    /// Posture reference (joint angles).
    pub posture: Vec<f64>,
    /// COM target offset from the initial COM (world).
    pub com_offset: Vector3<f64>,
    /// How the COM target moves.
    pub com_reference: ComReference,
    /// Height of the support at the start (m): the fall criterion measures the COM from it.
    pub support_height: f64,
    /// The base's axis (base coordinates) that points up when the robot is upright: the fall
    /// criterion's tilt is its angle from the world's y (the thesis humanoid's y; a URDF
    /// robot's z, see [`crate::robot::Robot::base_up`]).
    pub base_up: Vector3<f64>,
}

fn set_joint(
    model: &Model,
    q: &mut DVector<f64>,
    name: &str,
    value: f64,
) -> Result<(), ProblemError> {
    let b = model
        .bodies()
        .iter()
        .find(|b| b.joint_name == name && b.joint.nv() == 1)
        .ok_or_else(|| {
            ProblemError::invalid(format!("model {} has no joint {name}", model.name()))
        })?;
    q[b.idx_q] = value;
    Ok(())
}

fn velocity_index(model: &Model, name: &str) -> Result<usize, ProblemError> {
    model
        .bodies()
        .iter()
        .find(|b| b.joint_name == name && b.joint.nv() == 1)
        .map(|b| b.idx_v)
        .ok_or_else(|| ProblemError::invalid(format!("model {} has no joint {name}", model.name())))
}

/// The single-leg posture of the module doc: foot 1 where annex C.2's posture puts it, flat;
/// the COM over its centre; foot 2 flat and `lift` higher (its lateral position free); and, in
/// the null space of those, the pelvis as upright as it can be (the legs' "x then z" hips cannot
/// shift the pelvis sideways with bent knees, flat feet and an exactly upright pelvis). Two-level
/// Gauss–Newton on the base and the ten leg joints (minimum-norm steps by SVD); an error unless
/// the first level converges to 1e-10 and the steps stop.
pub fn single_leg_posture(model: &Model, lift: f64) -> Result<DVector<f64>, ProblemError> {
    let foot1 = model.body_index("foot1")?;
    let foot2 = model.body_index("foot2")?;
    let mut free: Vec<usize> = (0..6).collect();
    for leg in ["1", "2"] {
        for j in ["hip{}_x", "hip{}_z", "knee{}", "ankle{}_x", "ankle{}_z"] {
            free.push(velocity_index(model, &j.replace("{}", leg))?);
        }
    }
    let upright = Matrix3::identity();
    single_leg_posture_from(
        model,
        dynamics::initial_posture(model),
        [foot1, foot2],
        &free,
        [upright, upright, upright],
        lift,
    )
}

/// The single-leg posture of a robot from its nominal configuration `q0`: the Gauss–Newton of
/// [`single_leg_posture`] on the base and the velocity indices `free`, with the feet's bodies
/// `feet` and the orientations that foot 1, foot 2 and the base are driven to (`targets`, world
/// frame; the identity for the thesis humanoid, the nominal orientations for a URDF robot).
pub fn single_leg_posture_from(
    model: &Model,
    q0: DVector<f64>,
    feet: [usize; 2],
    free: &[usize],
    targets: [Matrix3<f64>; 3],
    lift: f64,
) -> Result<DVector<f64>, ProblemError> {
    let nv = model.nv();
    let [foot1, foot2] = feet;
    let [r1t, r2t, rbt] = targets;
    let nf = free.len();
    let mut q = q0;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q)?;
    let p1 = data.o_m_i[foot1].translation;
    let p2 = data.o_m_i[foot2].translation + Vector3::new(0.0, lift, 0.0);
    let mut j1 = DMatrix::zeros(6, nv);
    let mut j2 = DMatrix::zeros(6, nv);
    let mut jb = DMatrix::zeros(6, nv);
    let pinv = |m: &DMatrix<f64>| -> Result<DMatrix<f64>, ProblemError> {
        m.clone()
            .pseudo_inverse(1e-9)
            .map_err(|e| ProblemError::invalid(format!("single-leg posture: {e}")))
    };
    for _ in 0..200 {
        let jc = com_jacobian(model, &mut data, &q)?.clone();
        let c = data.com;
        frame_jacobian(
            model,
            &data,
            foot1,
            ReferenceFrame::LocalWorldAligned,
            &mut j1,
        )?;
        frame_jacobian(
            model,
            &data,
            foot2,
            ReferenceFrame::LocalWorldAligned,
            &mut j2,
        )?;
        frame_jacobian(model, &data, 0, ReferenceFrame::LocalWorldAligned, &mut jb)?;
        let (x1, x2, xb) = (data.o_m_i[foot1], data.o_m_i[foot2], data.o_m_i[0]);
        // Level 1: foot 1 pose (6), foot 2 orientation and height, forward position (5), COM x, z.
        let mut primary: Vec<(f64, Vec<f64>)> = Vec::new();
        let e1r = so3_log(&(r1t * x1.rotation.transpose()));
        let e2r = so3_log(&(r2t * x2.rotation.transpose()));
        for k in 0..3 {
            primary.push((e1r[k], free.iter().map(|&col| j1[(k, col)]).collect()));
            primary.push((
                p1[k] - x1.translation[k],
                free.iter().map(|&col| j1[(3 + k, col)]).collect(),
            ));
            primary.push((e2r[k], free.iter().map(|&col| j2[(k, col)]).collect()));
        }
        for k in [1, 2] {
            primary.push((
                p2[k] - x2.translation[k],
                free.iter().map(|&col| j2[(3 + k, col)]).collect(),
            ));
        }
        for k in [0, 2] {
            primary.push((p1[k] - c[k], free.iter().map(|&col| jc[(k, col)]).collect()));
        }
        let e1 = DVector::from_iterator(primary.len(), primary.iter().map(|(e, _)| *e));
        let a1 = DMatrix::from_fn(primary.len(), nf, |i, k| primary[i].1[k]);
        // Level 2: pelvis orientation.
        let ebr = so3_log(&(rbt * xb.rotation.transpose()));
        let e2 = DVector::from_iterator(3, ebr.iter().copied());
        let a2 = DMatrix::from_fn(3, nf, |i, k| jb[(i, free[k])]);
        let a1p = pinv(&a1)?;
        let d1 = &a1p * &e1;
        let n1 = DMatrix::identity(nf, nf) - &a1p * &a1;
        let a2n = &a2 * &n1;
        let d2 = &n1 * pinv(&a2n)? * (&e2 - &a2 * &d1);
        let step = d1 + d2;
        if e1.amax() < 1e-10 && step.amax() < 1e-10 {
            return Ok(q);
        }
        let mut dv = DVector::zeros(nv);
        for (k, &col) in free.iter().enumerate() {
            dv[col] = step[k];
        }
        integrate_in_place(model, &mut q, &dv, 1.0)?;
    }
    Err(ProblemError::invalid(
        "the single-leg posture did not converge",
    ))
}

fn push(
    robot: &crate::robot::Robot,
    force: [f64; 3],
    start: f64,
    duration: f64,
) -> Result<ExternalForce, ProblemError> {
    Ok(ExternalForce {
        body: robot.push_body,
        point: robot.push_point,
        force: Vector3::from(force) * robot.push_scale,
        start,
        duration,
    })
}

fn alternating(direction: Vector3<f64>) -> SurfaceMotion {
    SurfaceMotion::Alternating {
        direction,
        speed: 0.4,
        amplitude: 0.2,
    }
}

fn flat_platform(y: f64, direction: Vector3<f64>, mu: f64) -> Surface {
    Surface {
        name: "platform".into(),
        origin: Vector3::new(0.0, y, 0.0),
        rotation: Matrix3::identity(),
        extent: SurfaceExtent::Rectangle {
            half_x: 0.6,
            half_z: 0.6,
        },
        motion: alternating(direction),
        mu,
    }
}

fn inclined_platforms(
    model: &Model,
    q: &DVector<f64>,
    theta: f64,
    mu: f64,
) -> Result<Vec<Surface>, ProblemError> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q)?;
    let mut out = Vec::new();
    for (foot, angle, dir) in [("foot1", -theta, 1.0), ("foot2", theta, -1.0)] {
        out.push(Surface {
            name: format!("platform-{foot}"),
            origin: data.o_m_i[model.body_index(foot)?].translation,
            rotation: rot_x(angle),
            extent: SurfaceExtent::Rectangle {
                half_x: 0.14,
                half_z: 0.5,
            },
            motion: alternating(Vector3::new(0.0, 0.0, dir)),
            mu,
        });
    }
    Ok(out)
}

/// The lowest contact point of `feet` at `q` (the support height).
fn feet_height(model: &Model, q: &DVector<f64>, feet: Feet) -> Result<f64, ProblemError> {
    let mut data = Data::new(model);
    contact_kinematics(model, &mut data, q, &DVector::zeros(model.nv()))?;
    let set = ContactSet::flat(model, feet, 1.0)?;
    Ok(set
        .contacts
        .iter()
        .map(|c| data.contact_positions[c.point].y)
        .fold(f64::INFINITY, f64::min))
}

/// The scenario called `name` for the thesis humanoid `model`
/// ([`dynamics::sample_models::thesis_humanoid`], or a model with its bodies).
pub fn scenario(name: &str, model: &Model) -> Result<Scenario, ProblemError> {
    scenario_for_robot(name, &crate::robot::Robot::thesis_from(model.clone())?)
}

/// The scenario called `name` for `robot`: for the thesis humanoid the thesis's; for a URDF
/// robot the same worlds, pushes (times the description's scale, on its push frame) and
/// references from its nominal posture, with the single-leg posture found by the same
/// Gauss–Newton on the base and the joints of both legs (the chains from the base to the feet),
/// the feet and the base kept at their nominal orientations. ch3-0 keeps the arms at the
/// nominal posture (the thesis raises its own arms by joint name); ch3-4 and ch4-4, which turn
/// the thesis humanoid's ankle joints onto inclined platforms, are the thesis humanoid's only.
pub fn scenario_for_robot(
    name: &str,
    robot: &crate::robot::Robot,
) -> Result<Scenario, ProblemError> {
    let mut single_free: Vec<usize> = Vec::new();
    if !robot.thesis {
        single_free.extend(0..6);
        for &f in &robot.feet {
            single_free.extend(robot.chain_velocities(f));
        }
    }
    build(name, robot, &single_free)
}

fn build(
    name: &str,
    robot: &crate::robot::Robot,
    single_free: &[usize],
) -> Result<Scenario, ProblemError> {
    let model = &robot.model;
    let chapter = match name {
        "ch3-0" | "ch3-1" | "ch3-2" | "ch3-3" | "ch3-4" => 3,
        "ch4-1" | "ch4-2" | "ch4-3" | "ch4-4" => 4,
        _ => {
            return Err(ProblemError::invalid(format!(
                "unknown scenario {name:?} (expected one of {})",
                SCENARIO_NAMES.join(", ")
            )))
        }
    };
    let (mu, steps, controller) = if chapter == 3 {
        (0.8, 8000, ControllerKind::WbcQp)
    } else {
        (0.6, 16000, ControllerKind::WbcHqp)
    };
    let single = matches!(name, "ch4-1" | "ch4-2" | "ch4-3");
    let inclined = matches!(name, "ch3-4" | "ch4-4");
    let feet = if single { Feet::Foot1 } else { Feet::Both };
    let theta = 20f64.to_radians();
    if inclined && !robot.thesis {
        return Err(ProblemError::invalid(format!(
            "{name} turns the thesis humanoid's ankle joints onto inclined platforms: it is not \
             defined for the robot {}",
            robot.name
        )));
    }
    let mut q = match (single, robot.thesis) {
        (true, true) => single_leg_posture(model, 0.05)?,
        (true, false) => {
            let mut data = Data::new(model);
            forward_kinematics(model, &mut data, &robot.nominal)?;
            let [f1, f2] = robot.feet;
            let targets = [
                data.o_m_i[f1].rotation,
                data.o_m_i[f2].rotation,
                data.o_m_i[0].rotation,
            ];
            single_leg_posture_from(
                model,
                robot.nominal.clone(),
                robot.feet,
                single_free,
                targets,
                0.05,
            )?
        }
        (false, _) => robot.nominal.clone(),
    };
    if inclined {
        let a1 = q[model
            .bodies()
            .iter()
            .find(|b| b.joint_name == "ankle1_x")
            .map(|b| b.idx_q)
            .unwrap_or(0)];
        let a2 = q[model
            .bodies()
            .iter()
            .find(|b| b.joint_name == "ankle2_x")
            .map(|b| b.idx_q)
            .unwrap_or(0)];
        set_joint(model, &mut q, "ankle1_x", a1 - theta)?;
        set_joint(model, &mut q, "ankle2_x", a2 + theta)?;
    }
    let y = feet_height(model, &q, feet)?;
    let mut posture = q.as_slice()[7..].to_vec();
    let mut com_offset = Vector3::zeros();
    let (surfaces, pushes, description) = match name {
        "ch3-0" if !robot.thesis => {
            com_offset = Vector3::new(0.0, 0.04, 0.0);
            (vec![Surface::ground(y, mu)], vec![], "COM target 4 cm higher (the arms kept at the nominal posture)")
        }
        "ch3-0" => {
            let mut qr = q.clone();
            set_joint(model, &mut qr, "shoulder1_z", -FRAC_PI_2)?;
            set_joint(model, &mut qr, "shoulder2_z", FRAC_PI_2)?;
            set_joint(model, &mut qr, "elbow1", 0.0)?;
            set_joint(model, &mut qr, "elbow2", 0.0)?;
            posture = qr.as_slice()[7..].to_vec();
            com_offset = Vector3::new(0.0, 0.04, 0.0);
            (vec![Surface::ground(y, mu)], vec![], "raise the arms sideways, COM target 4 cm higher")
        }
        "ch3-1" => (vec![Surface::ground(y, mu)], vec![push(robot, [200.0, 0.0, 100.0], 1.0, 0.08)?], "push (200, 0, 100) N on the torso at 1 s for 80 steps"),
        "ch3-2" => (vec![flat_platform(y, Vector3::x(), mu)], vec![], "platform moving ±0.4 m/s along x"),
        "ch3-3" => (vec![flat_platform(y, Vector3::z(), mu)], vec![push(robot, [200.0, 0.0, 0.0], 1.0, 0.08)?], "platform ±0.4 m/s along z, push (200, 0, 0) N at 1 s for 80 steps"),
        "ch3-4" => (
            inclined_platforms(model, &q, theta, mu)?,
            vec![push(robot, [400.0, 0.0, 0.0], 1.0, 0.08)?],
            "platforms inclined ±20° moving oppositely ±0.4 m/s along z, push (400, 0, 0) N at 1 s for 80 steps",
        ),
        "ch4-1" => (vec![Surface::ground(y, mu)], vec![push(robot, [150.0, 0.0, 0.0], 5.0, 0.1)?], "single-leg stance, push (150, 0, 0) N at 5 s for 100 ms"),
        "ch4-2" => (vec![flat_platform(y, Vector3::x(), mu)], vec![], "single leg on a platform moving ±0.4 m/s along x"),
        "ch4-3" => (vec![flat_platform(y, Vector3::z(), mu)], vec![push(robot, [150.0, 0.0, 0.0], 5.0, 0.1)?], "single leg on a platform ±0.4 m/s along z, push (150, 0, 0) N at 5 s for 100 ms"),
        _ => (
            inclined_platforms(model, &q, theta, mu)?,
            vec![push(robot, [150.0, 0.0, 0.0], 5.0, 0.08)?],
            "platforms inclined ±20° moving oppositely ±0.4 m/s along z, push (150, 0, 0) N at 5 s for 80 steps",
        ),
    };
    Ok(Scenario {
        name: name.to_string(),
        description: description.to_string(),
        chapter,
        controller,
        steps,
        dt: 1e-3,
        mu,
        feet,
        world: World { surfaces },
        pushes,
        initial: RobotState {
            q: q.as_slice().to_vec(),
            v: vec![0.0; model.nv()],
        },
        posture,
        com_offset,
        com_reference: ComReference::World,
        support_height: y,
        base_up: robot.base_up,
    })
}

impl Scenario {
    /// The nominal contact points (indices in `model.contact_points()`), in the order of the
    /// controller's contact set.
    pub fn contact_points(&self, model: &Model) -> Result<Vec<usize>, ProblemError> {
        Ok(ContactSet::flat(model, self.feet, 1.0)?
            .contacts
            .iter()
            .map(|c| c.point)
            .collect())
    }

    /// The surface under each nominal contact point at the start (the closest within 1 cm over
    /// its extent).
    pub fn support_surfaces(&self, model: &Model) -> Result<Vec<usize>, ProblemError> {
        let mut data = Data::new(model);
        contact_kinematics(model, &mut data, &self.initial.q, &self.initial.v)?;
        self.contact_points(model)?
            .iter()
            .map(|&p| {
                let pos = data.contact_positions[p];
                self.world
                    .surfaces
                    .iter()
                    .enumerate()
                    .map(|(s, surf)| (s, surf.local(&pos, 0.0)))
                    .filter(|(s, l)| self.world.surfaces[*s].covers(l) && l.y.abs() < 0.01)
                    .min_by(|a, b| a.1.y.abs().total_cmp(&b.1.y.abs()))
                    .map(|(s, _)| s)
                    .ok_or_else(|| {
                        ProblemError::invalid(format!(
                            "{}: contact point {} is on no surface",
                            self.name,
                            model.contact_points()[p].name
                        ))
                    })
            })
            .collect()
    }

    /// The controller's contact set: the nominal points, each with the frame and μ of the
    /// surface under it.
    pub fn contact_set(&self, model: &Model) -> Result<ContactSet, ProblemError> {
        let points = self.contact_points(model)?;
        let surfaces = self.support_surfaces(model)?;
        let contacts = points
            .iter()
            .zip(&surfaces)
            .map(|(&p, &s)| {
                let r = self.world.surfaces[s].rotation;
                Contact {
                    point: p,
                    name: model.contact_points()[p].name.clone(),
                    normal: r * Vector3::y(),
                    tangent1: r * Vector3::x(),
                    tangent2: r * Vector3::z(),
                    mu: self.mu,
                }
            })
            .collect();
        Ok(ContactSet { contacts })
    }

    /// The COM target and its velocity at time `t`, from the initial COM `com0` and the support
    /// surfaces of [`Scenario::support_surfaces`].
    pub fn com_target(
        &self,
        com0: &Vector3<f64>,
        support: &[usize],
        t: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let base = com0 + self.com_offset;
        match self.com_reference {
            ComReference::World => (base, Vector3::zeros()),
            ComReference::FollowSupport | ComReference::Capture => {
                if support.is_empty() {
                    return (base, Vector3::zeros());
                }
                let n = support.len() as f64;
                let d: Vector3<f64> = support
                    .iter()
                    .map(|&s| self.world.surfaces[s].motion.displacement(t))
                    .sum::<Vector3<f64>>()
                    / n;
                let v: Vector3<f64> = support
                    .iter()
                    .map(|&s| self.world.surfaces[s].motion.velocity(t, self.dt))
                    .sum::<Vector3<f64>>()
                    / n;
                (base + d, v)
            }
        }
    }
}
