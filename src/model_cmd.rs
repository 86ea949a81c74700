//! `hqpbench model ...`: inspect the dynamics quantities of a robot model at a state, and run the
//! scaling study of the centroidal algorithms: the arguments, the built-in models and the
//! dispatch; [`crate::model_inspect`] and [`crate::model_scaling`] are the two commands.

use dynamics::sample_models;
use dynamics::Model;
use std::path::Path;

use crate::model_inspect::{inspect, InspectArgs};
use crate::model_scaling::{scaling, ScalingArgs};

/// Arguments of `hqpbench model`.
#[derive(clap::Args)]
pub struct ModelArgs {
    #[command(subcommand)]
    cmd: ModelCmd,
}

#[derive(clap::Subcommand)]
enum ModelCmd {
    /// Print nq, nv, mass, joint names, COM, M, h, A_G, b_G and the contact points (position,
    /// Jacobian, J̇q̇) of a model at a state.
    Inspect(InspectArgs),
    /// Time the thesis's O(N) centroidal algorithm (A_G and b_G) against the CRBA + RNEA
    /// reference on generated chains and binary trees; write scaling.csv, scaling.svg and
    /// scaling.md. Run it from a release build.
    Scaling(ScalingArgs),
    /// List the built-in model names.
    List,
}

/// Runs `hqpbench model`.
pub fn run(args: ModelArgs) -> Result<(), String> {
    match args.cmd {
        ModelCmd::Inspect(a) => inspect(a),
        ModelCmd::Scaling(a) => scaling(a),
        ModelCmd::List => {
            for (name, what) in BUILT_IN {
                println!("{name:28} {what}");
            }
            println!(
                "{:28} a URDF file (floating base, fixed joints merged)",
                "PATH.urdf"
            );
            Ok(())
        }
    }
}

const BUILT_IN: [(&str, &str); 4] = [
    (
        "thesis-humanoid",
        "annex C.2 humanoid, 80 kg, nv = 24, 8 foot contacts",
    ),
    (
        "thesis-humanoid-noarms",
        "ch. 5 model without arms, point feet, 67.5 kg, nv = 14",
    ),
    (
        "thesis-humanoid-arms-ch5",
        "ch. 5 model with arms, point feet, 77.5 kg, nv = 20",
    ),
    (
        "simple-humanoid",
        "embedded simple_humanoid.urdf, 130.8 kg, nv = 35",
    ),
];

pub(crate) fn load_model(name: &str) -> Result<Model, String> {
    match name {
        "thesis-humanoid" => Ok(sample_models::thesis_humanoid()),
        "thesis-humanoid-noarms" => Ok(sample_models::thesis_humanoid_noarms()),
        "thesis-humanoid-arms-ch5" => Ok(sample_models::thesis_humanoid_arms_ch5()),
        "simple-humanoid" => Ok(sample_models::simple_humanoid()),
        path => {
            let p = Path::new(path);
            if !p.exists() {
                let names: Vec<&str> = BUILT_IN.iter().map(|(n, _)| *n).collect();
                return Err(format!(
                    "unknown model '{path}': not a built-in model ({}) and no such file",
                    names.join(", ")
                ));
            }
            dynamics::urdf::load(p).map_err(|e| format!("cannot load '{path}': {e}"))
        }
    }
}
