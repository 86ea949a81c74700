//! The capture-point (DCM) COM reference on a moving support ([`super::ComReference::Capture`]).
//!
//! The thesis's momentum task (3.26) asks for ḣ_lin = m k_p (r_d − r) − k_v l, a PD towards a
//! COM target fixed in the world. On a platform that carries the feet ±0.2 m that target leaves
//! the support polygon, and a controller whose contact forces lie in friction pyramids (every
//! controller here, whatever the simulator does) then plans a fall; a target carried with the
//! support ([`super::ComReference::FollowSupport`]) asks at each turn of the platform for a
//! 0.8 m/s reversal of the COM velocity at once, which moves the capture point by 0.8/ω ≈ 0.23 m
//! — more than a 0.2 m foot can take back. This reference plans instead with the linear
//! inverted pendulum (LIP) in the world frame, ẍ = ω² (x − p) for the horizontal COM x and the
//! centre of pressure (CoP) p, ω = √(g / h₀) with h₀ the initial COM height above the support,
//! and with the support's motion known ahead (the platforms' programme, as a walking pattern
//! generator knows its footsteps):
//!
//! - p_ref(t): the point under the initial COM carried by the mean displacement d(t) of the
//!   surfaces under the nominal contacts — the CoP of the robot standing still on its feet;
//! - the capture point (divergent component of motion) ξ = x + ẋ/ω, and its reference, the one
//!   bounded solution of ξ̇ = ω (ξ − p_ref): ξ_ref(t) = ω ∫ₜ^∞ e^{−ω(τ−t)} p_ref(τ) dτ
//!   (integrated over 8/ω ahead, the tail taken at the last value), which starts to turn about
//!   1/ω before the platform does;
//! - the CoP asked for, p = p_ref + (1 + k/ω)(ξ − ξ_ref), which makes ξ − ξ_ref decay at the
//!   rate k, clamped to the support region (the bounding box of the nominal contact points,
//!   each carried by its own surface, shrunk by a margin): the largest recovery the feet can give
//!   when the request leaves the region, instead of a request no pyramid can meet;
//! - the COM acceleration a = ω² (x − p) horizontally and a PD to the target height vertically,
//!   handed to the controller's momentum task as ḣ_lin = m a (by choosing the task's COM target
//!   so that its PD yields exactly m a, [`CaptureReference::com_target`]).
//!
//! The COM target reported (and compared with the COM) is x_ref, the COM of the reference
//! motion, ẋ_ref = ω (ξ_ref − x_ref) from the initial COM. For a support at rest p_ref and
//! ξ_ref are the initial COM and, unclamped with k = ω, the law is a PD on the COM with gains
//! (k ω, ω + k) = (ω², 2ω): (12.3, 7.0) for the thesis humanoid's h₀ = 0.80 m, close to the
//! thesis's (10, 2√10). On a support moving at ±v with turns every T the reference COM stays
//! within v/ω of p_ref (0.11 m at 0.4 m/s) with its CoP exactly at p_ref: holdable by the
//! ankles, where a purely reactive law is not (a turn moves the capture point by 2v/ω).

use dynamics::nalgebra::Vector3;
use dynamics::{contact_kinematics, Data, Model};

use super::Scenario;
use crate::ProblemError;

/// Settings of the capture-point reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaptureSettings {
    /// Decay rate k of the capture point (1/s); `None`: k = ω.
    pub rate: Option<f64>,
    /// How far inside the support box the requested centre of pressure stays (m).
    pub margin: f64,
}

impl Default for CaptureSettings {
    fn default() -> Self {
        Self {
            rate: None,
            margin: 0.02,
        }
    }
}

/// The capture-point reference of one scenario (see the module doc), with the state of its
/// reference COM.
#[derive(Clone, Debug)]
pub struct CaptureReference {
    /// ω = √(g / h₀) (1/s).
    pub omega: f64,
    /// The decay rate k (1/s).
    pub rate: f64,
    margin: f64,
    /// The nominal contact points at the start (world) and the surface under each.
    points: Vec<(Vector3<f64>, usize)>,
    /// The initial COM (world).
    com0: Vector3<f64>,
    /// The scenario's target offset (world).
    offset: Vector3<f64>,
    /// The reference COM x_ref (world, horizontal components) and the time it is at.
    x_ref: Vector3<f64>,
    t_ref: f64,
}

/// What the reference asks at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaptureRequest {
    /// The COM of the reference motion (horizontal) and target height (vertical), which the
    /// reports compare the COM with.
    pub target: Vector3<f64>,
    /// Its velocity.
    pub target_velocity: Vector3<f64>,
    /// The capture point ξ (world, horizontal components; vertical: the COM's).
    pub capture_point: Vector3<f64>,
    /// Its reference ξ_ref.
    pub capture_reference: Vector3<f64>,
    /// The centre of pressure requested (world, horizontal; vertical: the support's height).
    pub cop: Vector3<f64>,
    /// Whether the request was clamped to the support region.
    pub clamped: bool,
    /// The COM acceleration asked for (world).
    pub acceleration: Vector3<f64>,
}

/// How far ahead ξ_ref is integrated, in units of 1/ω (e^{−8} ≈ 3e-4 of the tail is taken at
/// the last value).
const HORIZON: f64 = 8.0;

impl CaptureReference {
    /// The reference for `scenario` on `model` (its nominal contacts at the initial state).
    pub fn new(
        model: &Model,
        scenario: &Scenario,
        settings: CaptureSettings,
    ) -> Result<Self, ProblemError> {
        let mut data = Data::new(model);
        contact_kinematics(model, &mut data, &scenario.initial.q, &scenario.initial.v)?;
        let com0 = *dynamics::com(model, &mut data, &scenario.initial.q)?;
        let g = model.gravity().norm();
        let h0 = com0.y - scenario.support_height;
        if !(h0 > 0.0 && g > 0.0) {
            return Err(ProblemError::invalid(format!(
                "capture reference: COM height {h0} m above the support, gravity {g} m/s²"
            )));
        }
        if !(settings.margin.is_finite() && settings.margin >= 0.0) {
            return Err(ProblemError::invalid(format!(
                "capture reference: margin {} must be finite and non-negative",
                settings.margin
            )));
        }
        let omega = (g / h0).sqrt();
        let rate = settings.rate.unwrap_or(omega);
        if !(rate.is_finite() && rate > 0.0) {
            return Err(ProblemError::invalid(format!(
                "capture reference: rate {rate} must be positive"
            )));
        }
        let points = scenario
            .contact_points(model)?
            .into_iter()
            .zip(scenario.support_surfaces(model)?)
            .map(|(p, s)| (data.contact_positions[p], s))
            .collect();
        Ok(Self {
            omega,
            rate,
            margin: settings.margin,
            points,
            com0,
            offset: scenario.com_offset,
            x_ref: com0,
            t_ref: 0.0,
        })
    }

    /// The support box at time `t`: the lowest and highest coordinates of the nominal contact
    /// points, each carried by its surface (world).
    fn support_box(&self, scenario: &Scenario, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for (p, s) in &self.points {
            let at = p + scenario.world.surfaces[*s].motion.displacement(t);
            lo = lo.inf(&at);
            hi = hi.sup(&at);
        }
        (lo, hi)
    }

    /// p_ref(t): the middle of the support box (horizontal components).
    fn cop_reference(&self, scenario: &Scenario, t: f64) -> Vector3<f64> {
        let (lo, hi) = self.support_box(scenario, t);
        (lo + hi) * 0.5
    }

    /// ξ_ref(t) = ω ∫ₜ^∞ e^{−ω(τ−t)} p_ref(τ) dτ (horizontal components), by the trapezoidal
    /// rule at the scenario's time step over [t, t + 8/ω], the tail at the last value.
    fn capture_reference(&self, scenario: &Scenario, t: f64) -> Vector3<f64> {
        let w = self.omega;
        let h = scenario.dt.min(0.1 / w);
        let steps = (HORIZON / w / h).ceil() as usize;
        let mut acc = Vector3::zeros();
        let mut weight = 0.0;
        for i in 0..=steps {
            let tau = i as f64 * h;
            let trap = if i == 0 || i == steps { 0.5 } else { 1.0 };
            let c = trap * h * w * (-w * tau).exp();
            acc += self.cop_reference(scenario, t + tau) * c;
            weight += c;
        }
        let tail = (-w * steps as f64 * h).exp();
        acc += self.cop_reference(scenario, t + steps as f64 * h) * tail;
        weight += tail;
        let mut xi = acc / weight;
        xi.y = self.com0.y;
        xi
    }

    /// The request at time `t` for the COM `com` and its velocity `com_velocity`, with the
    /// vertical PD gains `(kp, kv)`; advances the reference COM to `t`.
    pub fn request(
        &mut self,
        scenario: &Scenario,
        com: &Vector3<f64>,
        com_velocity: &Vector3<f64>,
        (kp, kv): (f64, f64),
        t: f64,
    ) -> CaptureRequest {
        let (w, k) = (self.omega, self.rate);
        let xi_ref = self.capture_reference(scenario, t);
        // The reference COM: ẋ_ref = ω (ξ_ref − x_ref), exactly over the elapsed time.
        let dt = t - self.t_ref;
        if dt > 0.0 {
            let decay = (-w * dt).exp();
            for i in [0, 2] {
                self.x_ref[i] = xi_ref[i] + (self.x_ref[i] - xi_ref[i]) * decay;
            }
            self.t_ref = t;
        }
        let (lo, hi) = self.support_box(scenario, t);
        let p_ref = (lo + hi) * 0.5;
        let mut target = self.com0 + self.offset;
        let mut target_velocity = Vector3::zeros();
        let mut acceleration = Vector3::zeros();
        let mut capture_point = *com;
        let mut cop = Vector3::new(0.0, lo.y, 0.0);
        let mut clamped = false;
        for i in [0, 2] {
            let xi = com[i] + com_velocity[i] / w;
            let p = p_ref[i] + (1.0 + k / w) * (xi - xi_ref[i]);
            let m = self.margin.min(0.5 * (hi[i] - lo[i]).max(0.0));
            let pc = p.clamp(lo[i] + m, hi[i] - m);
            clamped |= pc != p;
            acceleration[i] = w * w * (com[i] - pc);
            capture_point[i] = xi;
            cop[i] = pc;
            target[i] = self.x_ref[i] + self.offset[i];
            target_velocity[i] = w * (xi_ref[i] - self.x_ref[i]);
        }
        acceleration[1] = kp * (target.y - com.y) - kv * com_velocity.y;
        CaptureRequest {
            target,
            target_velocity,
            capture_point,
            capture_reference: xi_ref,
            cop,
            clamped,
            acceleration,
        }
    }

    /// The COM target to hand a momentum task ḣ_lin = m k_p (r_d − r) − k_v l so that it asks
    /// for ḣ_lin = m a: r_d = r + (m a + k_v l) / (m k_p), with the task's own gains.
    pub fn com_target(
        com: &Vector3<f64>,
        linear_momentum: &Vector3<f64>,
        mass: f64,
        acceleration: &Vector3<f64>,
        (kp, kv): (f64, f64),
    ) -> Vector3<f64> {
        com + (acceleration * mass + linear_momentum * kv) / (mass * kp)
    }
}
