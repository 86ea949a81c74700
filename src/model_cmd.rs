//! `hqpbench model ...` (being written).

/// Arguments of `hqpbench model`.
#[derive(clap::Args)]
pub struct ModelArgs {}

/// Runs `hqpbench model`.
pub fn run(_args: ModelArgs) -> Result<(), String> {
    Err("model commands are not built yet".into())
}
