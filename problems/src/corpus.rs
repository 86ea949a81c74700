//! The instance corpus on disk.
//!
//! One JSON file per instance, `instances/<id>.json`, holding the instance (its QP or HQP,
//! family, class, scenario, time, robot, the state that produced it, the seed, its parameters
//! and the measured properties of its task matrices) and a checksum; and `manifest.json`
//! listing the instances.
//!
//! Why JSON: an instance is a few hundred kilobytes at most (the largest, plan-qp at N = 160, a
//! few thousand non-zeros), so size is not the issue; what matters is that a corpus is readable
//! and checkable by anyone, from any language, without this crate — `json.load` in Python, `jq`
//! on the command line. serde_json writes floats in their shortest round-trip form, so a
//! generate → save → load cycle is exact to the bit, and struct fields are written in
//! declaration order, so the same arguments give the same bytes. Infinite bounds, which JSON
//! cannot hold, are written as `null`. For Python solvers the corpus is also exported as
//! `.npz` files that `qpsolvers.Problem.load` reads ([`crate::npz`]).
//!
//! Every file carries an FNV-1a-64 checksum of its instance: a truncated file fails to parse, a
//! damaged one that still parses fails the checksum, and either gives a [`ProblemError::Corrupt`]
//! naming the file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use solvers::hqp::Hqp;
use solvers::Qp;

use crate::{ProblemError, RobotState, TaskProperties};

/// Format tag of an instance file.
pub const INSTANCE_FORMAT: &str = "hqpbench-instance";
/// Format tag of a manifest.
pub const MANIFEST_FORMAT: &str = "hqpbench-corpus";
/// Version of both formats.
pub const FORMAT_VERSION: u32 = 1;

/// The problem families.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Chapter 3 balance QP.
    WbcQp,
    /// Chapter 4 balance HQP.
    WbcHqp,
    /// Chapter 5 centroidal planning QP.
    PlanQp,
    /// Chapter 5 kinematic planning HQP.
    PlanHqp,
}

impl Family {
    /// All families.
    pub const ALL: [Family; 4] = [
        Family::WbcQp,
        Family::WbcHqp,
        Family::PlanQp,
        Family::PlanHqp,
    ];

    /// Command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Family::WbcQp => "wbc-qp",
            Family::WbcHqp => "wbc-hqp",
            Family::PlanQp => "plan-qp",
            Family::PlanHqp => "plan-hqp",
        }
    }

    /// Parses a name of [`Family::name`].
    pub fn from_name(s: &str) -> Option<Family> {
        Self::ALL.into_iter().find(|f| f.name() == s)
    }

    /// Whether instances of this family are HQPs.
    pub fn is_hierarchical(self) -> bool {
        matches!(self, Family::WbcHqp | Family::PlanHqp)
    }
}

/// The optimisation problem of an instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Problem {
    /// A QP.
    Qp(Qp),
    /// An HQP.
    Hqp(Hqp),
}

impl Problem {
    /// (variables, equality rows, inequality rows) summed over levels for an HQP.
    pub fn dimensions(&self) -> (usize, usize, usize) {
        match self {
            Problem::Qp(qp) => (qp.n(), qp.n_eq(), qp.n_ineq()),
            Problem::Hqp(h) => (
                h.n(),
                h.levels().iter().map(|l| l.n_eq()).sum(),
                h.levels().iter().map(|l| l.n_ineq()).sum::<usize>() + h.hard_h().len(),
            ),
        }
    }
}

/// One labelled instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    /// Unique name inside its corpus.
    pub id: String,
    /// Problem family.
    pub family: Family,
    /// Singular-stack class (`redundant-contacts`, …) or `trajectory` for instances met along
    /// a simulated run.
    pub class: String,
    /// Posture or scenario that produced it.
    pub scenario: String,
    /// Simulated time (s), 0 for static instances.
    pub time: f64,
    /// Robot model name.
    pub robot: String,
    /// The state the instance was built at (none for plan-qp, which has no robot state).
    pub state: Option<RobotState>,
    /// Seed of the generator.
    pub seed: u64,
    /// Named parameters of the instance (perturbation size, sweep value, …).
    pub parameters: BTreeMap<String, f64>,
    /// Rank and conditioning of each task matrix.
    pub properties: Vec<TaskProperties>,
    /// The problem.
    pub problem: Problem,
}

#[derive(Serialize, Deserialize)]
struct InstanceFile {
    format: String,
    version: u32,
    checksum: String,
    instance: Instance,
}

/// FNV-1a, 64 bits.
fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn checksum(instance: &Instance) -> Result<String, ProblemError> {
    let text = serde_json::to_string(instance)
        .map_err(|e| ProblemError::invalid(format!("cannot serialise instance: {e}")))?;
    Ok(format!("fnv1a64:{:016x}", fnv1a64(text.as_bytes())))
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ProblemError + '_ {
    move |source| ProblemError::Io {
        path: path.display().to_string(),
        source,
    }
}

fn corrupt(path: &Path, reason: String) -> ProblemError {
    ProblemError::Corrupt {
        path: path.display().to_string(),
        reason,
    }
}

impl Instance {
    /// The instance as file text.
    pub fn to_json(&self) -> Result<String, ProblemError> {
        let file = InstanceFile {
            format: INSTANCE_FORMAT.into(),
            version: FORMAT_VERSION,
            checksum: checksum(self)?,
            instance: self.clone(),
        };
        serde_json::to_string(&file)
            .map_err(|e| ProblemError::invalid(format!("cannot serialise instance: {e}")))
    }

    /// Parses file text (`path` only names the file in errors).
    pub fn from_json(text: &str, path: &Path) -> Result<Self, ProblemError> {
        let file: InstanceFile = serde_json::from_str(text).map_err(|e| {
            corrupt(
                path,
                format!("not a valid instance file (truncated or damaged?): {e}"),
            )
        })?;
        if file.format != INSTANCE_FORMAT {
            return Err(corrupt(
                path,
                format!("format is {:?}, expected {INSTANCE_FORMAT:?}", file.format),
            ));
        }
        if file.version != FORMAT_VERSION {
            return Err(corrupt(
                path,
                format!("format version {} is not {FORMAT_VERSION}", file.version),
            ));
        }
        let expected = checksum(&file.instance)?;
        if expected != file.checksum {
            return Err(corrupt(path, format!("checksum mismatch ({} in the file, {expected} computed): the file was modified or damaged", file.checksum)));
        }
        Ok(file.instance)
    }

    /// Writes the instance to `path`.
    pub fn save(&self, path: &Path) -> Result<(), ProblemError> {
        std::fs::write(path, self.to_json()?).map_err(io(path))
    }

    /// Reads an instance file.
    pub fn load(path: &Path) -> Result<Self, ProblemError> {
        let text = std::fs::read_to_string(path).map_err(io(path))?;
        Self::from_json(&text, path)
    }
}

impl Instance {
    /// The same instance with its objective multiplied by `factor` (P and q of a QP): the
    /// minimiser is the same, the multipliers, the dual residual and the duality gap scale by
    /// `factor`, the primal residual does not. A benchmark's absolute tolerances are in the
    /// units of the objective, so this separates what a problem's units do to a solver's
    /// success from what its method does (the elastic wbc-qp's γ = 1e6 makes its multipliers
    /// 1e6). Recorded in `parameters["cost_scale"]` (multiplied into an earlier one). HQP
    /// instances are refused: the cascade builds each level's objective from task rows, whose
    /// scale is also the primal residual's.
    pub fn with_cost_scale(&self, factor: f64) -> Result<Instance, ProblemError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(ProblemError::invalid(format!(
                "cost scale {factor} must be positive and finite"
            )));
        }
        let Problem::Qp(qp) = &self.problem else {
            return Err(ProblemError::invalid(format!(
                "{}: a cost scale applies to QP instances, not to the HQP of a cascade",
                self.id
            )));
        };
        let mut scaled = qp.clone();
        let bad = |e: solvers::QpError| {
            ProblemError::invalid(format!("{}: cost scale {factor}: {e}", self.id))
        };
        let p: Vec<f64> = qp.p().values().iter().map(|v| v * factor).collect();
        scaled.set_p_values(&p).map_err(bad)?;
        let q: Vec<f64> = qp.q().iter().map(|v| v * factor).collect();
        scaled.set_q(&q).map_err(bad)?;
        let mut out = self.clone();
        out.problem = Problem::Qp(scaled);
        *out.parameters.entry("cost_scale".into()).or_insert(1.0) *= factor;
        Ok(out)
    }
}

/// One line of the manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// Instance id.
    pub id: String,
    /// File, relative to the corpus folder.
    pub file: String,
    /// Family.
    pub family: Family,
    /// Class.
    pub class: String,
    /// Scenario.
    pub scenario: String,
    /// Variables.
    pub n: usize,
    /// Equality rows (summed over levels).
    pub n_eq: usize,
    /// Inequality rows (summed over levels, hard rows included).
    pub n_ineq: usize,
}

/// The manifest of a corpus folder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Format tag.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// How the corpus was made (the command line).
    pub generator: String,
    /// The instances.
    pub instances: Vec<ManifestEntry>,
}

/// Writes `instances` as a corpus in `dir` (created if needed): `manifest.json` and
/// `instances/<id>.json`.
pub fn write_corpus(
    dir: &Path,
    instances: &[Instance],
    generator: &str,
) -> Result<(), ProblemError> {
    let sub = dir.join("instances");
    std::fs::create_dir_all(&sub).map_err(io(&sub))?;
    let mut entries = Vec::new();
    for inst in instances {
        let file = format!("instances/{}.json", inst.id);
        inst.save(&dir.join(&file))?;
        let (n, n_eq, n_ineq) = inst.problem.dimensions();
        entries.push(ManifestEntry {
            id: inst.id.clone(),
            file,
            family: inst.family,
            class: inst.class.clone(),
            scenario: inst.scenario.clone(),
            n,
            n_eq,
            n_ineq,
        });
    }
    let manifest = Manifest {
        format: MANIFEST_FORMAT.into(),
        version: FORMAT_VERSION,
        generator: generator.to_string(),
        instances: entries,
    };
    let path = dir.join("manifest.json");
    let text = serde_json::to_string_pretty(&manifest)
        .map_err(|e| ProblemError::invalid(e.to_string()))?;
    std::fs::write(&path, text + "\n").map_err(io(&path))
}

/// Reads a corpus manifest.
pub fn read_manifest(dir: &Path) -> Result<Manifest, ProblemError> {
    let path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&path).map_err(io(&path))?;
    let m: Manifest = serde_json::from_str(&text)
        .map_err(|e| corrupt(&path, format!("not a valid manifest: {e}")))?;
    if m.format != MANIFEST_FORMAT || m.version != FORMAT_VERSION {
        return Err(corrupt(
            &path,
            format!(
                "format {:?} version {} is not {MANIFEST_FORMAT:?} {FORMAT_VERSION}",
                m.format, m.version
            ),
        ));
    }
    Ok(m)
}

/// The instance files of a corpus folder, in manifest order.
pub fn instance_paths(dir: &Path) -> Result<Vec<PathBuf>, ProblemError> {
    Ok(read_manifest(dir)?
        .instances
        .iter()
        .map(|e| dir.join(&e.file))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_matches_its_reference_values() {
        // Reference values of FNV-1a 64 (Fowler, Noll, Vo; published test vectors).
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }
}
