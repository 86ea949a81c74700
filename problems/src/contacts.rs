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

/// The feet of a contact set whose contacts lie on the bodies `body_of_contact`: runs of
/// consecutive contacts on one body, as (first, last) indices.
pub fn foot_runs(body_of_contact: &[usize]) -> Vec<(usize, usize)> {
    let mut feet: Vec<(usize, usize)> = Vec::new();
    for (c, b) in body_of_contact.iter().enumerate() {
        match feet.last_mut() {
            Some((first, last)) if body_of_contact[*first] == *b && *last + 1 == c => *last = c,
            _ => feet.push((c, c)),
        }
    }
    feet
}

/// Centre-of-pressure constraints per foot, linear in the contact forces: the contacts of one
/// body form a foot; along each tangent t of the foot's surface (its first contact's t₁, t₂),
/// with the contacts' coordinates uᵢ = t·cᵢ (world positions cᵢ), the CoP
/// Σ (nᵢ·λᵢ) uᵢ / Σ nᵢ·λᵢ stays in [min u + m, max u − m]:
///
/// ```text
/// Σᵢ (uᵢ − max u + m) nᵢ·λᵢ ≤ 0,    Σᵢ (min u + m − uᵢ) nᵢ·λᵢ ≤ 0
/// ```
///
/// four rows per foot (upper and lower bound along t₁, then along t₂), the margin m at most
/// 0.45 of the foot's extent along t. Their coefficients depend on the contact positions, so
/// they are refilled at every state ([`CopRows::fill`]); the pattern (which force components
/// appear) is fixed by the normals.
#[derive(Clone, Debug, PartialEq)]
pub struct CopRows {
    margin: f64,
    /// One term per (row, contact of the row's foot), in row order.
    terms: Vec<CopTerm>,
    rows: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct CopTerm {
    row: usize,
    /// The foot's first and last contact (indices in the contact set).
    first: usize,
    last: usize,
    contact: usize,
    /// 0, 1: upper, lower bound along t₁; 2, 3: along t₂.
    bound: usize,
}

impl CopRows {
    /// The rows of the feet of `contacts`, whose contacts lie on the bodies
    /// `body_of_contact` (a foot: a run of consecutive contacts on one body), with margin
    /// `margin` (m).
    pub fn new(
        contacts: &ContactSet,
        body_of_contact: &[usize],
        margin: f64,
    ) -> Result<Self, ProblemError> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(ProblemError::invalid(format!(
                "CoP margin {margin} must be finite and non-negative"
            )));
        }
        if body_of_contact.len() != contacts.len() {
            return Err(ProblemError::invalid(format!(
                "{} bodies for {} contacts",
                body_of_contact.len(),
                contacts.len()
            )));
        }
        let feet = foot_runs(body_of_contact);
        let mut terms = Vec::new();
        let mut row = 0;
        for (first, last) in feet {
            for bound in 0..4 {
                for contact in first..=last {
                    terms.push(CopTerm {
                        row,
                        first,
                        last,
                        contact,
                        bound,
                    });
                }
                row += 1;
            }
        }
        Ok(Self {
            margin,
            terms,
            rows: row,
        })
    }

    /// Number of rows (four per foot).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The structural entries, in the order [`CopRows::fill`] writes their values: (row,
    /// contact, force component k, index in the values).
    pub fn pattern<'a>(
        &'a self,
        contacts: &'a ContactSet,
    ) -> impl Iterator<Item = (usize, usize, usize, usize)> + 'a {
        self.terms.iter().enumerate().flat_map(move |(e, t)| {
            let normal = contacts.contacts[t.contact].normal;
            (0..3)
                .filter(move |&k| normal[k] != 0.0)
                .map(move |k| (t.row, t.contact, k, 3 * e + k))
        })
    }

    /// Length of the values buffer of [`CopRows::fill`].
    pub fn values_len(&self) -> usize {
        3 * self.terms.len()
    }

    /// The coefficients at the contact positions `positions` (world, one per contact) into
    /// `out` (indexed as [`CopRows::pattern`] says; the entries of zero normal components are
    /// written too, as 0).
    pub fn fill(&self, contacts: &ContactSet, positions: &[Vector3<f64>], out: &mut [f64]) {
        for (e, term) in self.terms.iter().enumerate() {
            let first = &contacts.contacts[term.first];
            let tangent = if term.bound < 2 {
                first.tangent1
            } else {
                first.tangent2
            };
            let u = |c: usize| tangent.dot(&positions[c]);
            let (lo, hi) = (term.first..=term.last)
                .map(u)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            let m = self.margin.min(0.45 * (hi - lo));
            let ui = u(term.contact);
            let coefficient = if term.bound % 2 == 0 {
                ui - hi + m
            } else {
                lo + m - ui
            };
            let normal = contacts.contacts[term.contact].normal;
            for k in 0..3 {
                out[3 * e + k] = coefficient * normal[k];
            }
        }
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
