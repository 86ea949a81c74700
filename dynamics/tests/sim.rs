//! The contact simulator: falls, standing still, sticking and sliding, momentum in flight,
//! pushes, glued feet on a moving platform, and allocation-free steps.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use dynamics::nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use dynamics::sim::*;
use dynamics::spatial::rot_x;
use dynamics::*;

// A counting allocator with a per-thread counter, so that tests running in parallel do not
// disturb each other's counts.
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn humanoid() -> (Model, DVector<f64>, f64) {
    let model = sample_models::thesis_humanoid();
    let q = initial_posture(&model);
    let mut data = Data::new(&model);
    contact_kinematics(&model, &mut data, &q, &DVector::zeros(model.nv())).unwrap();
    let ground = data
        .contact_positions
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min);
    (model, q, ground)
}

fn com_of(model: &Model, q: &DVector<f64>) -> Vector3<f64> {
    let mut d = Data::new(model);
    *com(model, &mut d, q).unwrap()
}

fn momentum_of(model: &Model, q: &DVector<f64>, v: &DVector<f64>) -> [f64; 6] {
    let mut d = Data::new(model);
    centroidal_momentum(model, &mut d, q, v).unwrap();
    let mut h = [0.0; 6];
    h.copy_from_slice(d.hg.as_slice());
    h
}

/// Joint torques that hold the robot at rest at q with the given contact points carrying its
/// weight: the minimum-norm contact forces that balance the base rows of h, then
/// τ = (h − Jᵀλ) on the joints. Returns (τ, λ).
fn gravity_compensation(model: &Model, q: &DVector<f64>) -> (Vec<f64>, DVector<f64>) {
    let nv = model.nv();
    let mut d = Data::new(model);
    let v = DVector::zeros(nv);
    let h = nonlinear_effects(model, &mut d, q, &v).unwrap().clone();
    contact_kinematics(model, &mut d, q, &v).unwrap();
    let j = d.contact_jacobian.clone();
    let jb_t: DMatrix<f64> = j.columns(0, 6).transpose();
    let hb = h.rows(0, 6).into_owned();
    let gram = &jb_t * jb_t.transpose();
    let lambda = jb_t.transpose() * gram.lu().solve(&hb).unwrap();
    let tau = &h - j.transpose() * &lambda;
    assert!(tau.rows(0, 6).norm() < 1e-8, "the base rows are balanced");
    (tau.as_slice()[6..].to_vec(), lambda)
}

#[test]
fn a_passive_robot_on_flat_ground_falls() {
    let (model, q, ground) = humanoid();
    let v = DVector::zeros(model.nv());
    let mut sim = Simulator::new(
        &model,
        World::flat_ground(ground, 0.8),
        SimSettings::default(),
        vec![],
        &q,
        &v,
    )
    .unwrap();
    let c0 = com_of(&model, &q);
    let h0 = c0.y - ground;
    let tau = vec![0.0; model.nv() - 6];
    let mut fell_at = None;
    let mut deepest: f64 = 0.0;
    for k in 0..1500 {
        let info = sim.step(&tau).unwrap();
        deepest = deepest.max(info.max_penetration);
        let c = com_of(&model, sim.q());
        if c.y - ground < 0.5 * h0 {
            fell_at = Some(k);
            break;
        }
    }
    // With no torque the knees buckle: the COM drops below half its height within 1.5 s, while
    // the feet stay on the ground (penetration stays at the millimetre level).
    let k = fell_at.expect("the passive robot should fall");
    assert!(
        k > 50,
        "it cannot fall faster than free fall (fell at step {k})"
    );
    assert!(deepest < 5e-3, "penetration {deepest}");
}

#[test]
fn gravity_compensating_torques_hold_the_robot_still() {
    let (model, q, ground) = humanoid();
    let (tau, lambda) = gravity_compensation(&model, &q);
    for c in 0..8 {
        assert!(lambda[3 * c + 1] > 0.0, "contact {c} is pushed, not pulled");
    }
    for friction in [FrictionModel::Cone, FrictionModel::Pyramid] {
        let mut settings = UnilateralSettings::default();
        settings.pgs.friction = friction;
        let s = SimSettings {
            dt: 1e-3,
            contact: ContactModel::Unilateral(settings),
        };
        let v = DVector::zeros(model.nv());
        let mut sim =
            Simulator::new(&model, World::flat_ground(ground, 0.8), s, vec![], &q, &v).unwrap();
        for _ in 0..500 {
            sim.step(&tau).unwrap();
        }
        let drift = (com_of(&model, sim.q()) - com_of(&model, &q)).norm();
        assert!(drift < 1e-5, "{friction:?}: the COM moved {drift} m");
        assert!(
            sim.v().amax() < 1e-4,
            "{friction:?}: velocity {}",
            sim.v().amax()
        );
        // The contacts carry the weight.
        let total: Vector3<f64> = sim.contact_forces().iter().sum();
        let weight = model.mass() * 9.81;
        assert!(
            (total.y - weight).abs() < 1e-3 * weight,
            "{friction:?}: normal force {} vs weight {weight}",
            total.y
        );
        assert!(total.x.abs() < 1e-3 * weight && total.z.abs() < 1e-3 * weight);
    }
    // Without the torques it does not stand: the same check fails for zero torques.
    let v = DVector::zeros(model.nv());
    let mut sim = Simulator::new(
        &model,
        World::flat_ground(ground, 0.8),
        SimSettings::default(),
        vec![],
        &q,
        &v,
    )
    .unwrap();
    for _ in 0..200 {
        sim.step(&vec![0.0; model.nv() - 6]).unwrap();
    }
    assert!((com_of(&model, sim.q()) - com_of(&model, &q)).norm() > 1e-2);
}

/// A 1 kg box, 0.2 × 0.1 × 0.2 m, with contact points at its four bottom corners.
fn box_model() -> Model {
    let mut b = ModelBuilder::new("box");
    let (m, sx, sy, sz) = (1.0, 0.2, 0.1, 0.2);
    let inertia = Matrix3::from_diagonal(&Vector3::new(
        m * (sy * sy + sz * sz) / 12.0,
        m * (sx * sx + sz * sz) / 12.0,
        m * (sx * sx + sy * sy) / 12.0,
    ));
    let root = b
        .add_body(
            None,
            JointType::FreeFlyer,
            SE3::identity(),
            Inertia::from_mass_com_inertia(m, Vector3::zeros(), inertia),
            "box",
            "root",
        )
        .unwrap();
    for (k, (x, z)) in [(0.1, 0.1), (0.1, -0.1), (-0.1, 0.1), (-0.1, -0.1)]
        .iter()
        .enumerate()
    {
        b.add_contact_point(&format!("c{k}"), root, Vector3::new(*x, -0.05, *z))
            .unwrap();
    }
    b.build().unwrap()
}

/// The box resting on a plane through the origin inclined by `theta` about x, at rest.
fn box_on_incline(theta: f64, mu: f64, friction: FrictionModel) -> (Simulator, Vector3<f64>) {
    let model = box_model();
    let r = rot_x(theta);
    let surface = Surface {
        name: "incline".into(),
        origin: Vector3::zeros(),
        rotation: r,
        extent: SurfaceExtent::Unbounded,
        motion: SurfaceMotion::Fixed,
        mu,
    };
    let mut q = neutral(&model);
    let centre = r * Vector3::new(0.0, 0.05, 0.0);
    let quat = spatial::quat_from_matrix(&r);
    for k in 0..3 {
        q[k] = centre[k];
    }
    for k in 0..4 {
        q[3 + k] = quat[k];
    }
    let mut settings = UnilateralSettings::default();
    settings.pgs.friction = friction;
    let s = SimSettings {
        dt: 1e-3,
        contact: ContactModel::Unilateral(settings),
    };
    let v = DVector::zeros(model.nv());
    let sim = Simulator::new(
        &model,
        World {
            surfaces: vec![surface],
        },
        s,
        vec![],
        &q,
        &v,
    )
    .unwrap();
    (sim, r * Vector3::z())
}

#[test]
fn a_box_sticks_on_a_20_degree_incline_with_mu_0_6_and_slides_with_mu_0_2() {
    let theta = 20f64.to_radians();
    for friction in [FrictionModel::Cone, FrictionModel::Pyramid] {
        // μ = 0.6 > tan 20° = 0.364: it stays.
        let (mut sim, _) = box_on_incline(theta, 0.6, friction);
        let p0 = Vector3::new(sim.q()[0], sim.q()[1], sim.q()[2]);
        for _ in 0..500 {
            sim.step(&[]).unwrap();
        }
        let moved = (Vector3::new(sim.q()[0], sim.q()[1], sim.q()[2]) - p0).norm();
        assert!(moved < 1e-5, "{friction:?}: the box crept {moved} m");

        // μ = 0.2: it slides down the slope with a = g (sin θ − μ cos θ) = 1.51 m/s².
        let (mut sim, downhill) = box_on_incline(theta, 0.2, friction);
        let p0 = Vector3::new(sim.q()[0], sim.q()[1], sim.q()[2]);
        let steps = 500;
        let mut slip: f64 = 0.0;
        for _ in 0..steps {
            let info = sim.step(&[]).unwrap();
            slip = slip.max(info.max_slip_speed);
        }
        let t = steps as f64 * 1e-3;
        let d = Vector3::new(sim.q()[0], sim.q()[1], sim.q()[2]) - p0;
        let expected = 0.5 * 9.81 * (theta.sin() - 0.2 * theta.cos()) * t * t;
        let along = d.dot(&downhill);
        assert!(
            (along - expected).abs() < 0.03 * expected,
            "{friction:?}: slid {along} m, expected {expected}"
        );
        // It slides along the surface: it neither sinks into it nor hops off it.
        let normal = rot_x(theta) * Vector3::y();
        assert!(
            d.dot(&normal).abs() < 1e-3,
            "{friction:?}: normal motion {}",
            d.dot(&normal)
        );
        assert!(slip > 0.5, "{friction:?}: slip speed {slip}");
        assert_eq!(sim.last_step().loaded_contacts, 4);
    }
}

#[test]
fn momentum_is_conserved_in_flight_and_a_push_adds_its_impulse() {
    let (model, q, _) = humanoid();
    let nv = model.nv();
    let v0 = DVector::from_fn(nv, |i, _| 0.3 * ((i as f64) * 1.7).sin());
    let horizon = 0.2;
    // Flight: no surfaces. Angular momentum about the COM stays; linear momentum changes by
    // m g t. The largest deviation of the six components after `horizon`, with torques `tau`.
    let deviation = |model: &Model, dt: f64, tau: &[f64]| -> f64 {
        let s = SimSettings {
            dt,
            ..SimSettings::default()
        };
        let mut sim = Simulator::new(model, World::empty(), s, vec![], &q, &v0).unwrap();
        let steps = (horizon / dt).round() as usize;
        for _ in 0..steps {
            sim.step(tau).unwrap();
        }
        let (h0, h1) = (
            momentum_of(model, &q, &v0),
            momentum_of(model, sim.q(), sim.v()),
        );
        let g = model.gravity() * model.mass() * sim.time();
        (0..6)
            .map(|k| (h1[k] - h0[k] - if k < 3 { 0.0 } else { g[k - 3] }).abs())
            .fold(0.0, f64::max)
    };
    let scale = momentum_of(&model, &q, &v0)
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f64::max);
    assert!(scale > 10.0);
    // Passive flight without gravity: conserved to the integrator's accuracy.
    let zero_g = model.with_gravity(Vector3::zeros());
    let passive = deviation(&zero_g, 1e-3, &vec![0.0; nv - 6]);
    assert!(
        passive < 1e-4 * scale,
        "passive flight: deviation {passive}"
    );
    // With gravity and internal torques (which only exchange momentum between the links) the
    // deviation is the first-order error of symplectic Euler: small, and shrinking with Δt (a
    // wrong base reaction or gravity term would not shrink).
    let tau: Vec<f64> = (0..nv - 6)
        .map(|i| 5.0 * ((i as f64) * 0.9).cos())
        .collect();
    let coarse = deviation(&model, 1e-3, &tau);
    let fine = deviation(&model, 2.5e-4, &tau);
    assert!(coarse < 0.03 * scale, "with torques: deviation {coarse}");
    assert!(
        fine < 0.3 * coarse,
        "first order in Δt: {fine} at Δt/4 against {coarse}"
    );
    // The torques did change the motion (the check is not vacuous).
    let mut a = Simulator::new(
        &model,
        World::empty(),
        SimSettings::default(),
        vec![],
        &q,
        &v0,
    )
    .unwrap();
    let mut b = Simulator::new(
        &model,
        World::empty(),
        SimSettings::default(),
        vec![],
        &q,
        &v0,
    )
    .unwrap();
    for _ in 0..200 {
        a.step(&tau).unwrap();
        b.step(&vec![0.0; nv - 6]).unwrap();
    }
    assert!((a.v() - b.v()).amax() > 0.1);
    let steps = 300;

    // A 100 N push on the torso for 50 ms adds 5 N·s of linear momentum.
    let torso = model.body_index("torso").unwrap();
    let push = ExternalForce {
        body: torso,
        point: Vector3::new(0.0, 0.3, 0.0),
        force: Vector3::new(100.0, 0.0, 0.0),
        start: 0.1,
        duration: 0.05,
    };
    let mut pushed = Simulator::new(
        &zero_g,
        World::empty(),
        SimSettings::default(),
        vec![push],
        &q,
        &DVector::zeros(nv),
    )
    .unwrap();
    let mut active = 0;
    for _ in 0..steps {
        if pushed.active_external_force().norm() > 0.0 {
            active += 1;
        }
        pushed.step(&vec![0.0; nv - 6]).unwrap();
    }
    assert_eq!(active, 50);
    let h = momentum_of(&zero_g, pushed.q(), pushed.v());
    assert!(
        (h[3] - 5.0).abs() < 1e-3 && h[4].abs() < 1e-3 && h[5].abs() < 1e-3,
        "{h:?}"
    );
    // Applied above the COM it also spins the robot about z (positive x force at positive y
    // gives a negative moment about z).
    assert!(h[2] < -0.1, "{h:?}");
}

#[test]
fn glued_feet_follow_a_moving_platform() {
    let (model, q, ground) = humanoid();
    let platform = Surface {
        name: "platform".into(),
        origin: Vector3::new(0.0, ground, 0.0),
        rotation: Matrix3::identity(),
        extent: SurfaceExtent::Rectangle {
            half_x: 0.6,
            half_z: 0.6,
        },
        motion: SurfaceMotion::Alternating {
            direction: Vector3::x(),
            speed: 0.4,
            amplitude: 0.2,
        },
        mu: 0.6,
    };
    let (tau, _) = gravity_compensation(&model, &q);
    let points: Vec<usize> = (0..8).collect();
    let s = SimSettings {
        dt: 1e-3,
        contact: ContactModel::Bilateral(BilateralSettings::thesis(points)),
    };
    let v = DVector::zeros(model.nv());
    let mut sim = Simulator::new(
        &model,
        World {
            surfaces: vec![platform.clone()],
        },
        s,
        vec![],
        &q,
        &v,
    )
    .unwrap();
    let mut d = Data::new(&model);
    contact_kinematics(&model, &mut d, &q, &v).unwrap();
    let start = d.contact_positions.clone();
    let mut worst: f64 = 0.0;
    for _ in 0..700 {
        sim.step(&tau).unwrap();
        worst = worst.max(sim.last_step().max_penetration);
    }
    contact_kinematics(&model, &mut d, sim.q(), sim.v()).unwrap();
    let shift = platform.motion.displacement(sim.time());
    assert!(
        (shift.x - 0.12).abs() < 1e-9,
        "0.5 s out, 0.2 s back: {}",
        shift.x
    );
    for (p, p0) in d.contact_positions.iter().zip(&start) {
        let err = (p - p0 - shift).norm();
        assert!(err < 0.02, "a glued point is {err} m from its anchor");
    }
    // Baumgarte keeps the lag small while the platform drags the feet along (the first
    // steps, when the platform starts at 0.4 m/s, have the largest offset).
    assert!(worst < 0.02, "largest anchor offset {worst}");
}

#[test]
fn a_step_allocates_nothing_and_bad_input_is_an_error() {
    let (model, q, ground) = humanoid();
    let (tau, _) = gravity_compensation(&model, &q);
    let v = DVector::zeros(model.nv());
    let mut sim = Simulator::new(
        &model,
        World::flat_ground(ground, 0.8),
        SimSettings::default(),
        vec![],
        &q,
        &v,
    )
    .unwrap();
    sim.step(&tau).unwrap();
    let before = ALLOCATIONS.with(|c| c.get());
    for _ in 0..10 {
        sim.step(&tau).unwrap();
    }
    assert_eq!(
        ALLOCATIONS.with(|c| c.get()) - before,
        0,
        "unilateral step allocated"
    );
    let s = SimSettings {
        dt: 1e-3,
        contact: ContactModel::Bilateral(BilateralSettings::thesis((0..8).collect())),
    };
    let mut glued =
        Simulator::new(&model, World::flat_ground(ground, 0.8), s, vec![], &q, &v).unwrap();
    glued.step(&tau).unwrap();
    let before = ALLOCATIONS.with(|c| c.get());
    for _ in 0..10 {
        glued.step(&tau).unwrap();
    }
    assert_eq!(
        ALLOCATIONS.with(|c| c.get()) - before,
        0,
        "bilateral step allocated"
    );

    assert!(matches!(sim.step(&[0.0; 3]), Err(SimError::Invalid(_))));
    let mut bad = tau.clone();
    bad[2] = f64::NAN;
    assert!(matches!(sim.step(&bad), Err(SimError::NonFinite(_))));
    // Torques so large that the state overflows are reported, not a panic.
    let huge = vec![1e300; model.nv() - 6];
    let mut r = Ok(StepInfo::default());
    for _ in 0..5 {
        r = sim.step(&huge);
        if r.is_err() {
            break;
        }
    }
    assert!(r.is_err());
    // A glued point away from every surface is a setup error.
    let s = SimSettings {
        dt: 1e-3,
        contact: ContactModel::Bilateral(BilateralSettings::thesis(vec![0])),
    };
    assert!(Simulator::new(
        &model,
        World::flat_ground(ground - 0.5, 0.8),
        s,
        vec![],
        &q,
        &v
    )
    .is_err());
}
