//! The command line's typed options: `clap::ValueEnum`s over the library's enums and the
//! value parsers of solver names.
//!
//! The library crates do not depend on clap. Each of their enums that an option takes keeps its
//! one list of values (`ALL`) and its one spelling of each (`name()`); the wrappers here make
//! a `ValueEnum` of exactly those ([`named!`]), so clap checks the option, lists the possible
//! values in `--help` and in its error for an unknown one, and the spellings cannot drift apart
//! from the ones reports and files use. The solver names come from the library's
//! [`solvers::SOLVER_NAMES`], [`solvers::SOLVER_ALIASES`] and [`solvers::HQP_SOLVER_NAMES`] the
//! same way.

use std::ffi::OsStr;
use std::time::Duration;

use clap::builder::{EnumValueParser, PossibleValue, PossibleValuesParser, TypedValueParser};
use problems::control::{ComReference, ContactModelKind, ControllerKind};
use problems::corpus::Family;
use problems::singular::StackClass;
use solvers::{ToleranceProfile, SOLVER_ALIASES, SOLVER_NAMES};

/// A `ValueEnum` newtype over a library enum that has `ALL` (its values, in order) and
/// `name(self) -> &'static str` (the spelling of each).
macro_rules! named {
    ($(#[$doc:meta])* $wrapper:ident($lib:ty)) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct $wrapper(pub $lib);

        impl clap::ValueEnum for $wrapper {
            fn value_variants<'a>() -> &'a [Self] {
                const N: usize = <$lib>::ALL.len();
                static ALL: [$wrapper; N] = {
                    let mut out = [$wrapper(<$lib>::ALL[0]); N];
                    let mut i = 1;
                    while i < N {
                        out[i] = $wrapper(<$lib>::ALL[i]);
                        i += 1;
                    }
                    out
                };
                &ALL
            }

            fn to_possible_value(&self) -> Option<PossibleValue> {
                Some(PossibleValue::new(self.0.name()))
            }
        }
    };
}

named!(
    /// A tolerance profile (`high`, `mid`, `low`, `default`: [`ToleranceProfile::name`]).
    Tol(ToleranceProfile)
);
named!(
    /// A corpus family ([`Family::name`]).
    FamilyArg(Family)
);
named!(
    /// A singular-stack class ([`StackClass::name`]).
    ClassArg(StackClass)
);
named!(
    /// A contact model of the simulator ([`ContactModelKind::name`]).
    ContactModelArg(ContactModelKind)
);
named!(
    /// A balance controller ([`ControllerKind::name`]).
    ControllerArg(ControllerKind)
);
named!(
    /// A COM reference ([`ComReference::name`]).
    ComReferenceArg(ComReference)
);

/// The spelling of a program-side `ValueEnum` value (the one clap accepts).
pub fn value_name(v: &impl clap::ValueEnum) -> String {
    v.to_possible_value()
        .map(|p| p.get_name().to_string())
        .unwrap_or_default()
}

/// The names of `values`, comma-separated (a list option as it is typed).
pub fn joined<T: Copy>(values: &[T], name: impl Fn(T) -> &'static str) -> String {
    values
        .iter()
        .map(|&v| name(v))
        .collect::<Vec<_>>()
        .join(",")
}

/// A value parser that trims the value before `P` parses it, so that the items of a
/// comma-separated list may have spaces around them (`--tol "high, mid"`), as they could when
/// the lists were split by hand.
#[derive(Clone)]
pub struct Trimmed<P>(pub P);

impl<P: TypedValueParser> TypedValueParser for Trimmed<P> {
    type Value = P::Value;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<Self::Value, clap::Error> {
        match value.to_str() {
            Some(s) => self.0.parse_ref(cmd, arg, OsStr::new(s.trim())),
            None => self.0.parse_ref(cmd, arg, value),
        }
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        self.0.possible_values()
    }
}

/// The parser of one item of a comma-separated list of `T`.
pub fn list_of<T: clap::ValueEnum + Clone + Send + Sync + 'static>() -> Trimmed<EnumValueParser<T>>
{
    Trimmed(EnumValueParser::new())
}

/// Names a solver option takes: the QP solvers, their aliases and the HQP methods.
pub fn solver_name() -> Trimmed<PossibleValuesParser> {
    Trimmed(PossibleValuesParser::new(
        solvers::SOLVER_NAMES
            .iter()
            .chain(solvers::SOLVER_ALIASES.iter().map(|(alias, _)| alias))
            .chain(solvers::HQP_SOLVER_NAMES)
            .copied(),
    ))
}

/// Names a built-in QP solver option takes: the QP solvers and their aliases.
pub fn qp_solver_name() -> Trimmed<PossibleValuesParser> {
    Trimmed(PossibleValuesParser::new(
        solvers::SOLVER_NAMES
            .iter()
            .chain(solvers::SOLVER_ALIASES.iter().map(|(alias, _)| alias))
            .copied(),
    ))
}

/// Names a list of built-in QP solvers takes: `all`, the QP solvers and their aliases.
pub fn qp_solver_name_or_all() -> Trimmed<PossibleValuesParser> {
    Trimmed(PossibleValuesParser::new(
        std::iter::once(&"all")
            .chain(solvers::SOLVER_NAMES)
            .chain(solvers::SOLVER_ALIASES.iter().map(|(alias, _)| alias))
            .copied(),
    ))
}

/// The argument group of a run of many solves (`battery`, `sequences`): which built-in solvers,
/// at which profile, with which time limit per solve.
#[derive(clap::Args, Clone, Debug)]
pub struct SolveRunArgs {
    /// Built-in solvers, comma-separated, or `all`.
    #[arg(long, default_value = "all", value_delimiter = ',', value_parser = qp_solver_name_or_all())]
    pub solvers: Vec<String>,
    /// Tolerance profile of every solve (and of the success judgement).
    #[arg(long, default_value = "mid")]
    pub tol: Tol,
    /// Time limit of one solve (s).
    #[arg(long, default_value_t = 1.0)]
    pub time_limit: f64,
}

/// The argument group of a resumable run's folder (`battery`, `sequences`).
#[derive(clap::Args, Clone, Debug)]
pub struct ResumableOut {
    /// Output folder; a run resumes from what it holds.
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Start over instead of resuming.
    #[arg(long)]
    pub fresh: bool,
}

/// Parses a tolerance profile name.
pub fn parse_profile(s: &str) -> Result<ToleranceProfile, String> {
    ToleranceProfile::from_name(s).ok_or_else(|| {
        format!("unknown tolerance profile {s:?} (expected high, mid, low or default)")
    })
}

/// Parses a time limit in seconds.
pub fn parse_time_limit(t: f64) -> Result<Duration, String> {
    if t.is_finite() && t > 0.0 {
        Ok(Duration::from_secs_f64(t))
    } else {
        Err(format!(
            "time limit must be a positive number of seconds, got {t}"
        ))
    }
}

/// Resolves a list of built-in solver names (`all` for every one; aliases resolved, each name
/// once).
pub fn parse_solvers<S: AsRef<str>>(spec: &[S]) -> Result<Vec<String>, String> {
    let mut out: Vec<String> = Vec::new();
    for raw in spec
        .iter()
        .map(|s| s.as_ref().trim())
        .filter(|s| !s.is_empty())
    {
        let names: Vec<String> = if raw == "all" {
            SOLVER_NAMES.iter().map(|s| s.to_string()).collect()
        } else if let Some((_, to)) = SOLVER_ALIASES.iter().find(|(a, _)| *a == raw) {
            vec![to.to_string()]
        } else if SOLVER_NAMES.contains(&raw) {
            vec![raw.to_string()]
        } else {
            return Err(format!(
                "unknown solver {raw:?} (expected all or some of {})",
                SOLVER_NAMES.join(", ")
            ));
        };
        for n in names {
            if !out.contains(&n) {
                out.push(n);
            }
        }
    }
    if out.is_empty() {
        return Err("no solver given".into());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solver_lists_resolve_aliases_and_reject_unknown_names() {
        assert_eq!(
            parse_solvers(&["active-set", "dr-ipm", "active-set-dual"]).unwrap(),
            vec!["active-set-dual", "dr-ipm"]
        );
        assert_eq!(parse_solvers(&["all"]).unwrap().len(), SOLVER_NAMES.len());
        assert!(parse_solvers(&["gurobi"])
            .unwrap_err()
            .contains("unknown solver"));
        assert!(parse_solvers(&[" ", ""]).is_err());
    }
}
