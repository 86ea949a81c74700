//! `hqpbench model ...`: inspect the dynamics quantities of a robot model at a state, and run the
//! scaling study of the centroidal algorithms: the arguments, the built-in models and the
//! dispatch; [`crate::model_inspect`] and [`crate::model_scaling`] are the two commands,
//! [`crate::models`] the models they load by name.

use crate::model_inspect::{inspect, InspectArgs};
use crate::model_scaling::{scaling, ScalingArgs};
use crate::models::BUILT_IN;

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
