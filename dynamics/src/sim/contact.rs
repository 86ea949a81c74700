//! Contact detection: which of the model's contact points touch which surface, and the contact
//! frame (n, t₁, t₂) of each.

use nalgebra::{Matrix3, Vector3};

use super::world::World;

/// A contact point near a surface at the start of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActiveContact {
    /// Index in `model.contact_points()`.
    pub point: usize,
    /// Index of the surface in `world.surfaces`.
    pub surface: usize,
    /// Contact frame, columns (n, t₁, t₂) in world coordinates: the surface's normal and
    /// tangents.
    pub frame: Matrix3<f64>,
    /// Signed distance to the surface (m): negative when the point has penetrated.
    pub gap: f64,
    /// The surface's velocity over the step (world).
    pub surface_velocity: Vector3<f64>,
    /// Friction coefficient.
    pub mu: f64,
}

/// Fills `out` with the points of `positions` (world) that are within `margin` above a surface
/// at time `t` and not deeper than `max_depth` below it, over the surface's extent; a point
/// near several surfaces touches the one it is highest above (the top of a stack). The surface
/// velocity is the mean over `[t, t + dt]`. `out` is cleared first; it does not allocate when its
/// capacity is at least `positions.len()`.
pub fn detect_contacts(
    world: &World,
    positions: &[Vector3<f64>],
    t: f64,
    dt: f64,
    margin: f64,
    max_depth: f64,
    out: &mut Vec<ActiveContact>,
) {
    out.clear();
    for (i, p) in positions.iter().enumerate() {
        let mut best: Option<(usize, f64)> = None;
        for (s, surface) in world.surfaces.iter().enumerate() {
            let l = surface.local(p, t);
            if l.y < margin
                && l.y > -max_depth
                && surface.covers(&l)
                && best.is_none_or(|(_, g)| l.y > g)
            {
                best = Some((s, l.y));
            }
        }
        if let Some((s, gap)) = best {
            let surface = &world.surfaces[s];
            let r = &surface.rotation;
            let frame = Matrix3::from_columns(&[
                r.column(1).into_owned(),
                r.column(0).into_owned(),
                r.column(2).into_owned(),
            ]);
            out.push(ActiveContact {
                point: i,
                surface: s,
                frame,
                gap,
                surface_velocity: surface.motion.velocity(t, dt),
                mu: surface.mu,
            });
        }
    }
}
