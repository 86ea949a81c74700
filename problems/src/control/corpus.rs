//! Corpus instances from a simulated trajectory: the instances a controller met along a
//! closed-loop run, every k-th tick, each with the state that produced it.

use std::collections::BTreeMap;

use dynamics::Model;

use super::{run_closed_loop, Controller, RunOptions, Scenario, Summary};
use crate::corpus::Instance;
use crate::{task_properties, ProblemError};

/// Runs `controller` in `scenario` with `options` and keeps the instance of every `every`-th
/// tick (ticks 0, every, 2·every, …) as a corpus instance: class `trajectory`, the scenario's
/// name, the simulated time, the state, and as parameters the tick, Δt, `every`, whether that
/// tick's solve failed and the COM error there. Returns the instances and the run's summary.
pub fn corpus_from_sim(
    model: &Model,
    scenario: &Scenario,
    controller: &mut dyn Controller,
    every: usize,
    options: &RunOptions,
) -> Result<(Vec<Instance>, Summary), ProblemError> {
    if every == 0 {
        return Err(ProblemError::invalid("--every must be at least 1"));
    }
    let mut options = options.clone();
    options.keep_every = Some(every);
    let family = controller.kind().family();
    let solver = controller.solver().to_string();
    let mut out = Vec::new();
    let summary = run_closed_loop(model, scenario, controller, &options, &mut |rec, kept| {
        if let Some(k) = kept {
            let mut parameters = BTreeMap::new();
            parameters.insert("tick".to_string(), k.step as f64);
            parameters.insert("dt".to_string(), scenario.dt);
            parameters.insert("every".to_string(), every as f64);
            parameters.insert("failed".to_string(), f64::from(u8::from(rec.failed)));
            parameters.insert("com_error".to_string(), rec.com_error);
            out.push(Instance {
                id: format!(
                    "{}-{}-{}-t{:06}",
                    scenario.name,
                    family.name(),
                    solver,
                    k.step
                ),
                family,
                class: "trajectory".into(),
                scenario: scenario.name.clone(),
                time: k.time,
                robot: model.name().to_string(),
                state: Some(k.state),
                seed: 0,
                parameters,
                properties: k
                    .instance
                    .tasks
                    .iter()
                    .map(|(n, m)| task_properties(n, m))
                    .collect(),
                problem: k.instance.problem,
            });
        }
        Ok(())
    })?;
    Ok((out, summary))
}
