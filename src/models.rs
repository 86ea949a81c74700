//! Where the program's models come from: the built-in dynamics models and URDF files by name
//! (`model inspect`), and the robot descriptions of the closed loop (`sim --robot`, `corpus
//! generate --from-sim --robot`).

use std::path::Path;

use dynamics::sample_models;
use dynamics::Model;

/// The built-in models: name and description.
pub(crate) const BUILT_IN: [(&str, &str); 4] = [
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

/// The model called `name`: a built-in one ([`BUILT_IN`]) or a URDF file.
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

/// The robot of `--robot` (the thesis humanoid without it).
pub(crate) fn robot_of(path: Option<&Path>) -> Result<problems::robot::Robot, String> {
    match path {
        None => Ok(problems::robot::Robot::thesis()),
        Some(p) => problems::robot::Robot::load(p).map_err(|e| e.to_string()),
    }
}
