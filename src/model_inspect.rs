//! `hqpbench model inspect`: the dynamics quantities of a robot model at a state.

use dynamics::nalgebra::{DMatrix, DVector};
use dynamics::{
    centroidal_dynamics, com_velocity, contact_kinematics, crba, initial_posture,
    nonlinear_effects, normalize_configuration, validate_velocity, Data, Model,
};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

use crate::models::load_model;

#[derive(clap::Args)]
pub(crate) struct InspectArgs {
    /// thesis-humanoid, thesis-humanoid-noarms (ch. 5, 67.5 kg), thesis-humanoid-arms-ch5
    /// (ch. 5, 77.5 kg), simple-humanoid (the embedded URDF), or a path to a URDF file.
    #[arg(long)]
    model: String,
    /// JSON file {"q": [...], "v": [...]} ("v" optional, zero by default). q = [base position
    /// (3), quaternion w, x, y, z (4), joint angles]; v = [base [ω; v] in base coordinates (6),
    /// joint rates], in the order of `joint_names`. A quaternion whose norm is within 1e-6 of 1
    /// is normalised, otherwise it is an error. Without a file: the model's initial posture and
    /// zero velocity.
    #[arg(long)]
    state: Option<PathBuf>,
    /// Print one JSON object instead of a readable summary.
    #[arg(long)]
    json: bool,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    q: Vec<f64>,
    #[serde(default)]
    v: Option<Vec<f64>>,
}

/// The state to inspect: from the file, validated (lengths, finite values, unit quaternion within
/// 1e-6, then normalised), or the initial posture at rest.
fn load_state(model: &Model, path: Option<&Path>) -> Result<(DVector<f64>, DVector<f64>), String> {
    let Some(path) = path else {
        return Ok((initial_posture(model), DVector::zeros(model.nv())));
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read state file '{}': {e}", path.display()))?;
    let state: StateFile = serde_json::from_str(&text).map_err(|e| {
        format!(
            "state file '{}' is not a JSON object {{\"q\": [...], \"v\": [...]}} of numbers: {e}",
            path.display()
        )
    })?;
    let mut q = DVector::from_vec(state.q);
    let v = DVector::from_vec(state.v.unwrap_or_else(|| vec![0.0; model.nv()]));
    normalize_configuration(model, &mut q)
        .map_err(|e| format!("state file '{}': {e}", path.display()))?;
    validate_velocity(model, &v).map_err(|e| format!("state file '{}': {e}", path.display()))?;
    Ok((q, v))
}

fn rows(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|r| Value::from(m.row(r).iter().copied().collect::<Vec<f64>>()))
            .collect(),
    )
}

fn vec_json(v: &[f64]) -> Value {
    Value::from(v.to_vec())
}

pub(crate) fn inspect(args: InspectArgs) -> Result<(), String> {
    let model = load_model(&args.model)?;
    let (q, v) = load_state(&model, args.state.as_deref())?;
    let mut data = Data::new(&model);
    let err = |e: dynamics::ModelError| e.to_string();
    let m = crba(&model, &mut data, &q).map_err(err)?.clone();
    let h = nonlinear_effects(&model, &mut data, &q, &v)
        .map_err(err)?
        .clone();
    let (ag, bg) = centroidal_dynamics(&model, &mut data, &q, &v).map_err(err)?;
    let (ag, bg, hg) = (ag.clone(), *bg, data.hg);
    let cdot = *com_velocity(&model, &mut data, &q, &v).map_err(err)?;
    let com = data.com;
    contact_kinematics(&model, &mut data, &q, &v).map_err(err)?;
    let contacts: Vec<Value> = model
        .contact_points()
        .iter()
        .enumerate()
        .map(|(c, cp)| {
            let j = data.contact_jacobian.rows(3 * c, 3).into_owned();
            json!({
                "name": cp.name,
                "body": model.bodies()[cp.body].name,
                "position": vec_json(data.contact_positions[c].as_slice()),
                "jacobian": rows(&j),
                "bias": vec_json(data.contact_bias.rows(3 * c, 3).into_owned().as_slice()),
            })
        })
        .collect();
    if args.json {
        let out = json!({
            "model": model.name(),
            "nq": model.nq(),
            "nv": model.nv(),
            "nbodies": model.nbodies(),
            "mass": model.mass(),
            "joint_names": model.joint_names(),
            "velocity_names": model.velocity_names(),
            "q": vec_json(q.as_slice()),
            "v": vec_json(v.as_slice()),
            "com": vec_json(com.as_slice()),
            "com_velocity": vec_json(cdot.as_slice()),
            "M": rows(&m),
            "h": vec_json(h.as_slice()),
            "A_G": rows(&ag),
            "h_G": vec_json(hg.as_slice()),
            "b_G": vec_json(bg.as_slice()),
            "contacts": contacts,
        });
        return crate::output::print(&crate::output::json_line(&out)?);
    }
    let fmt = |x: &[f64]| {
        x.iter()
            .map(|v| format!("{v:9.4}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(o, "model        {}", model.name());
    let _ = writeln!(
        o,
        "size         nq = {}, nv = {}, {} bodies, mass {:.4} kg",
        model.nq(),
        model.nv(),
        model.nbodies(),
        model.mass()
    );
    let _ = writeln!(o, "joints       {}", model.joint_names().join(", "));
    let _ = writeln!(o, "COM          {}", fmt(com.as_slice()));
    let _ = writeln!(o, "COM velocity {}", fmt(cdot.as_slice()));
    let diag: Vec<f64> = (0..m.nrows()).map(|i| m[(i, i)]).collect();
    let _ = writeln!(o, "M diagonal   {}", fmt(&diag));
    let _ = writeln!(o, "h            {}", fmt(h.as_slice()));
    let _ = writeln!(o, "h_G          {}", fmt(hg.as_slice()));
    let _ = writeln!(o, "b_G          {}", fmt(bg.as_slice()));
    let _ = writeln!(
        o,
        "A_G          6 × {} (use --json for the matrices)",
        ag.ncols()
    );
    if model.contact_points().is_empty() {
        let _ = writeln!(o, "contacts     none");
    }
    for (c, cp) in model.contact_points().iter().enumerate() {
        let _ = writeln!(
            o,
            "contact      {:10} on {:8} at {}   J̇q̇ {}",
            cp.name,
            model.bodies()[cp.body].name,
            fmt(data.contact_positions[c].as_slice()),
            fmt(data.contact_bias.rows(3 * c, 3).into_owned().as_slice())
        );
    }
    crate::output::print(&o)
}
