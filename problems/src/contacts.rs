//! Contact sets: which points touch, their surface normal and tangents, and the friction
//! pyramid (3.15)–(3.16).

use dynamics::nalgebra::{Matrix3, Matrix3x4, RowVector3, Vector3};
use dynamics::Model;
use serde::{Deserialize, Serialize};

use crate::ProblemError;

/// One contact point and its surface.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// Index in `model.contact_points()`.
    pub point: usize,
    /// Its name.
    pub name: String,
    /// Unit surface normal (world).
    pub normal: Vector3<f64>,
    /// First unit tangent (world), orthogonal to the normal.
    pub tangent1: Vector3<f64>,
    /// Second unit tangent (world): normal × tangent1 up to sign.
    pub tangent2: Vector3<f64>,
    /// Friction coefficient μ.
    pub mu: f64,
}

impl Contact {
    /// The pyramid basis W_j = [n + μt₁, n − μt₁, n + μt₂, n − μt₂] (3.15): λ = W β, β ≥ 0.
    pub fn basis(&self) -> Matrix3x4<f64> {
        let (n, t1, t2, mu) = (self.normal, self.tangent1, self.tangent2, self.mu);
        Matrix3x4::from_columns(&[n + mu * t1, n - mu * t1, n + mu * t2, n - mu * t2])
    }

    /// The same pyramid as inequalities on λ: the cone spanned by the four basis vectors is
    /// {λ = a n + b t₁ + c t₂ : ±b ± c ≤ μ a}, four rows (s₁t₁ + s₂t₂ − μn)ᵀ λ ≤ 0.
    pub fn pyramid_rows(&self) -> [RowVector3<f64>; 4] {
        let (n, t1, t2, mu) = (self.normal, self.tangent1, self.tangent2, self.mu);
        let row = |s1: f64, s2: f64| (s1 * t1 + s2 * t2 - mu * n).transpose();
        [
            row(1.0, 1.0),
            row(1.0, -1.0),
            row(-1.0, 1.0),
            row(-1.0, -1.0),
        ]
    }

    /// Whether λ lies in the pyramid within `tol` (relative to its norm).
    pub fn in_pyramid(&self, lambda: &Vector3<f64>, tol: f64) -> bool {
        let scale = lambda.norm().max(1.0);
        self.pyramid_rows()
            .iter()
            .all(|r| (r * lambda)[0] <= tol * scale)
    }
}

/// Which feet touch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Feet {
    /// Both feet (8 points on the thesis humanoid).
    Both,
    /// Foot 1 only (x = −0.2).
    Foot1,
    /// Foot 2 only (x = +0.2).
    Foot2,
    /// No contact (flight).
    None,
}

impl Feet {
    /// Name used in reports and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Feet::Both => "double-support",
            Feet::Foot1 => "single-support-1",
            Feet::Foot2 => "single-support-2",
            Feet::None => "flight",
        }
    }

    fn prefixes(self) -> &'static [&'static str] {
        match self {
            Feet::Both => &["foot1", "foot2"],
            Feet::Foot1 => &["foot1"],
            Feet::Foot2 => &["foot2"],
            Feet::None => &[],
        }
    }
}

/// The contacts of one instance, in the order of their force variables.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactSet {
    /// The contacts.
    pub contacts: Vec<Contact>,
}

impl ContactSet {
    /// No contact.
    pub fn empty() -> Self {
        Self {
            contacts: Vec::new(),
        }
    }

    /// The contact points of `feet` (points named `foot1_…`, `foot2_…`) on a surface with the
    /// given orientation: the world's y axis is the flat ground's normal, x and z its tangents,
    /// and `surface` rotates that frame (an inclined platform).
    pub fn feet(
        model: &Model,
        feet: Feet,
        mu: f64,
        surface: &Matrix3<f64>,
    ) -> Result<Self, ProblemError> {
        if !(mu.is_finite() && mu > 0.0) {
            return Err(ProblemError::invalid(format!(
                "friction coefficient {mu} must be positive"
            )));
        }
        let normal = surface * Vector3::y();
        let tangent1 = surface * Vector3::x();
        let tangent2 = surface * Vector3::z();
        let mut contacts = Vec::new();
        for prefix in feet.prefixes() {
            let before = contacts.len();
            for (i, cp) in model.contact_points().iter().enumerate() {
                if cp.name.starts_with(prefix) {
                    contacts.push(Contact {
                        point: i,
                        name: cp.name.clone(),
                        normal,
                        tangent1,
                        tangent2,
                        mu,
                    });
                }
            }
            if contacts.len() == before {
                return Err(ProblemError::invalid(format!(
                    "model {} has no contact point named {prefix}_…",
                    model.name()
                )));
            }
        }
        Ok(Self { contacts })
    }

    /// The contact points called `names`, on a surface with the given orientation (see
    /// [`ContactSet::feet`]).
    pub fn named(
        model: &Model,
        names: &[&str],
        mu: f64,
        surface: &Matrix3<f64>,
    ) -> Result<Self, ProblemError> {
        if !(mu.is_finite() && mu > 0.0) {
            return Err(ProblemError::invalid(format!(
                "friction coefficient {mu} must be positive"
            )));
        }
        let contacts = names
            .iter()
            .map(|name| {
                let point = model
                    .contact_points()
                    .iter()
                    .position(|cp| cp.name == *name)
                    .ok_or_else(|| {
                        ProblemError::invalid(format!(
                            "model {} has no contact point {name}",
                            model.name()
                        ))
                    })?;
                Ok(Contact {
                    point,
                    name: name.to_string(),
                    normal: surface * Vector3::y(),
                    tangent1: surface * Vector3::x(),
                    tangent2: surface * Vector3::z(),
                    mu,
                })
            })
            .collect::<Result<_, ProblemError>>()?;
        Ok(Self { contacts })
    }

    /// Flat ground.
    pub fn flat(model: &Model, feet: Feet, mu: f64) -> Result<Self, ProblemError> {
        Self::feet(model, feet, mu, &Matrix3::identity())
    }

    /// Number of contacts.
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// Whether there is no contact.
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(mu: f64) -> Contact {
        Contact {
            point: 0,
            name: "p".into(),
            normal: Vector3::y(),
            tangent1: Vector3::x(),
            tangent2: Vector3::z(),
            mu,
        }
    }

    #[test]
    fn basis_vectors_lie_on_the_pyramid_and_inside_the_cone() {
        let c = flat(0.8);
        let w = c.basis();
        for k in 0..4 {
            let col: Vector3<f64> = w.column(k).into();
            assert!(c.in_pyramid(&col, 1e-12));
            // On the boundary: two rows are exactly active.
            let active = c
                .pyramid_rows()
                .iter()
                .filter(|r| ((*r) * col)[0].abs() < 1e-12)
                .count();
            assert_eq!(active, 2);
            // Inside the friction cone: tangential ≤ μ · normal.
            assert!((col.x.powi(2) + col.z.powi(2)).sqrt() <= 0.8 * col.y + 1e-12);
        }
        assert!(!c.in_pyramid(&Vector3::new(0.7, 1.0, 0.7), 1e-9));
        assert!(!c.in_pyramid(&Vector3::new(0.0, -1.0, 0.0), 1e-9));
    }
}
