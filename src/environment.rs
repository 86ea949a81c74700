//! What a report says about where and with what it was produced: the CPU model and core count
//! (from `/proc/cpuinfo`), the git commit of the source, and the version of every solver.

use serde::{Deserialize, Serialize};

/// The machine and source a run happened on.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Environment {
    /// CPU model name (`/proc/cpuinfo`'s `model name`), or "unknown CPU".
    pub cpu: String,
    /// Logical CPUs available to the process.
    pub logical_cpus: usize,
    /// Physical cores (distinct `physical id`/`core id` pairs), when `/proc/cpuinfo` says.
    pub physical_cores: Option<usize>,
    /// `git rev-parse --short HEAD` of the source, "unknown" outside a git checkout; marked
    /// when tracked files outside `reports/` differ from it.
    pub commit: String,
    /// The allocator's policy the solvers ran under ([`solvers::memory`]); empty in records
    /// written before it was recorded.
    #[serde(default)]
    pub allocator: String,
}

impl Environment {
    /// The environment of this process.
    pub fn current() -> Self {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let (cpu, physical_cores) = parse_cpuinfo(&cpuinfo);
        Self {
            cpu,
            logical_cpus: std::thread::available_parallelism().map_or(0, |n| n.get()),
            physical_cores,
            commit: git_commit(),
            allocator: solvers::memory::policy()
                .map_or("", |p| p.describe())
                .to_string(),
        }
    }

    /// One line for a report header.
    pub fn describe(&self) -> String {
        let cores = match self.physical_cores {
            Some(p) => format!("{} logical CPUs ({p} physical cores)", self.logical_cpus),
            None => format!("{} logical CPUs", self.logical_cpus),
        };
        let mut line = format!("{}, {cores}; commit {}", self.cpu, self.commit);
        if !self.allocator.is_empty() {
            line.push_str("; allocator: ");
            line.push_str(&self.allocator);
        }
        line
    }
}

/// The CPU model and the number of physical cores in the text of `/proc/cpuinfo`.
pub fn parse_cpuinfo(text: &str) -> (String, Option<usize>) {
    let field = |line: &str, key: &str| {
        let (k, v) = line.split_once(':')?;
        (k.trim() == key).then(|| v.trim().to_string())
    };
    let cpu = text
        .lines()
        .find_map(|l| field(l, "model name"))
        .filter(|m| !m.is_empty())
        .unwrap_or_else(|| "unknown CPU".to_string());
    let mut cores = std::collections::BTreeSet::new();
    let mut physical = None;
    for line in text.lines() {
        if let Some(p) = field(line, "physical id") {
            physical = Some(p);
        } else if let Some(c) = field(line, "core id") {
            cores.insert((physical.clone(), c));
        }
    }
    (cpu, (!cores.is_empty()).then_some(cores.len()))
}

/// The short commit of the source tree this program was built from.
fn git_commit() -> String {
    let repo = env!("CARGO_MANIFEST_DIR");
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(repo)
            .args(args)
            .stderr(std::process::Stdio::null())
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let Some(commit) = git(&["rev-parse", "--short", "HEAD"]).filter(|c| !c.is_empty()) else {
        return "unknown".into();
    };
    // The reports themselves change during a run: only the source counts.
    let dirty = git(&[
        "status",
        "--porcelain",
        "--untracked-files=no",
        "--",
        ".",
        ":(exclude)reports",
    ])
    .is_some_and(|s| !s.is_empty());
    if dirty {
        format!("{commit} (with uncommitted changes)")
    } else {
        commit
    }
}

/// The version of a package in this build's `Cargo.lock`.
pub fn locked_version(package: &str) -> Option<&'static str> {
    let lock: &'static str = include_str!("../Cargo.lock");
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == format!("name = \"{package}\"") {
            let v = lines.next()?.trim();
            return v
                .strip_prefix("version = \"")
                .and_then(|v| v.strip_suffix('"'));
        }
    }
    None
}

/// The version of the OSQP C library built (the vendored osqp-sys's `version.h`).
fn osqp_c_version() -> Option<&'static str> {
    let header: &'static str = include_str!("../vendor/osqp-sys/osqp/include/private/version.h");
    let line = header
        .lines()
        .find(|l| l.trim_start().starts_with("#define OSQP_VERSION"))?;
    line.split('"').nth(1)
}

/// The version of the QDLDL sources vendored beside osqp-sys (their CMakeLists.txt).
fn qdldl_version() -> Option<String> {
    let cmake: &'static str = include_str!("../vendor/osqp-sys/qdldl/CMakeLists.txt");
    let part = |name: &str| {
        cmake
            .lines()
            .find(|l| l.contains(&format!("set(QDLDL_VERSION_{name} ")))
            .and_then(|l| l.split('"').nth(1))
    };
    Some(format!(
        "{}.{}.{}",
        part("MAJOR")?,
        part("MINOR")?,
        part("PATCH")?
    ))
}

/// What a built-in solver is, with its version: the solvers written here carry the version of
/// this repository's solvers crate; Clarabel and OSQP the versions of the crates that wrap them.
pub fn builtin_version(solver: &str) -> String {
    let v = |p: &str| locked_version(p).unwrap_or("?");
    match solver {
        "clarabel" => format!("clarabel crate {} (Clarabel.rs)", v("clarabel")),
        "osqp" => format!(
            "osqp crate {} (OSQP {} C library, osqp-sys {} with QDLDL {} vendored)",
            v("osqp"),
            osqp_c_version().unwrap_or("?"),
            v("osqp-sys"),
            qdldl_version().as_deref().unwrap_or("?")
        ),
        _ => format!("hqp-solvers {} (this repository)", v("hqp-solvers")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpuinfo_gives_the_model_and_distinct_cores() {
        let text = "processor\t: 0\nmodel name\t: Intel(R) Xeon(R) Processor\nphysical id\t: 0\n\
                    core id\t\t: 0\n\nprocessor\t: 1\nmodel name\t: Intel(R) Xeon(R) Processor\n\
                    physical id\t: 0\ncore id\t\t: 0\n\nprocessor\t: 2\nphysical id\t: 1\n\
                    core id\t\t: 0\n";
        let (cpu, cores) = parse_cpuinfo(text);
        assert_eq!(cpu, "Intel(R) Xeon(R) Processor");
        // Two hyperthreads of one core, and one core of the second package.
        assert_eq!(cores, Some(2));
        assert_eq!(parse_cpuinfo(""), ("unknown CPU".to_string(), None));
    }

    #[test]
    fn versions_come_from_the_lock_file() {
        assert!(locked_version("clarabel").is_some_and(|v| v.starts_with("0.")));
        assert_eq!(locked_version("no-such-package"), None);
        assert_eq!(
            builtin_version("osqp"),
            "osqp crate 1.0.1 (OSQP 1.0.0 C library, osqp-sys 1.0.1 with QDLDL 0.1.9 vendored)"
        );
        assert!(builtin_version("dr-ipm").starts_with("hqp-solvers "));
    }

    #[test]
    fn the_allocator_policy_is_named_once_set_and_old_records_still_read() {
        let policy = solvers::memory::hold_freed_memory();
        let line = Environment::current().describe();
        assert!(
            line.ends_with(&format!("; allocator: {}", policy.describe())),
            "{line}"
        );
        let old = r#"{"cpu": "AMD EPYC", "logical_cpus": 2, "physical_cores": 2, "commit": "abc"}"#;
        let env: Environment = serde_json::from_str(old).unwrap();
        assert_eq!(env.allocator, "");
        assert_eq!(
            env.describe(),
            "AMD EPYC, 2 logical CPUs (2 physical cores); commit abc"
        );
    }
}
