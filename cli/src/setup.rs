//! What the world commands (`sim`, `demo`, `perceive`, `eval`, `learn`)
//! share to set a trial up from the command line: the domain's
//! [`Scenario`] with the scene's robot file read, the hypotheses to solve
//! with, a `--pose`, and how a scenario's or world's error ends the
//! command. The scenario itself (problem, scene, tools, places, roles and
//! the success test) is the library's, `faber_learn::scenario`.

use crate::cmd::{self, Exit};
use faber_compiler::SourceMap;
use faber_compiler::ir::{Domain, Hypothesis, Interner};
use faber_driver::FsLoader;
use faber_learn::scenario::{Scenario, ScenarioError};
use faber_world::{Pose, WorldError};
use std::path::{Path, PathBuf};

/// A scenario's error: an unknown name lists the names there are; every
/// error is a usage problem (exit 2).
pub fn scenario_error(e: ScenarioError) -> Exit {
    match e {
        ScenarioError::Unknown { what, name, known } => {
            let known: Vec<&str> = known.iter().map(String::as_str).collect();
            cmd::usage(cmd::unknown_name(what, &name, &known))
        }
        other => cmd::usage(other),
    }
}

/// The URDF text of the scenario's robot, read beside `domain_file`
/// (none when the scene names no robot); a missing or bad file is a
/// diagnostic at the `robot` entry.
pub fn robot(
    sources: &SourceMap,
    scenario: &Scenario,
    domain_file: &Path,
    json: bool,
) -> Result<Option<String>, Exit> {
    faber_driver::robot_urdf(sources, &FsLoader::new(), scenario.scene(), domain_file)
        .map_err(|e| cmd::report(sources, e, json))
}

/// A world error: the input cannot be simulated (exit 1 when the world
/// could not run it, 2 when the input is wrong).
pub fn world_error(e: WorldError) -> Exit {
    match &e {
        WorldError::MissingBehaviour { .. } | WorldError::Backend(_) => cmd::finding(e),
        _ => cmd::usage(e),
    }
}

/// The hypotheses to solve with, in `d`'s symbols: from `flag` (a file
/// compiled on its own, its symbols interned into `d`), else the domain's
/// own, else from `expected/final.fab` beside the domain when it exists.
pub fn hypotheses(
    d: &mut Domain,
    domain_file: &Path,
    flag: Option<&Path>,
    json: bool,
) -> Result<Vec<Hypothesis>, Exit> {
    let file = match flag {
        Some(f) => Some(f.to_path_buf()),
        None if !d.hypotheses.is_empty() => None,
        None => {
            let beside = domain_file
                .parent()
                .unwrap_or(Path::new(""))
                .join("expected")
                .join("final.fab");
            beside.is_file().then_some(beside)
        }
    };
    let Some(file) = file else {
        return Ok(d.hypotheses.clone());
    };
    let (h, _) = cmd::compile_domain(&file, json)?;
    let symbols: &Interner = &h.symbols;
    Ok(h.hypotheses
        .iter()
        .map(|x| x.translated(symbols, &mut d.symbols))
        .collect())
}

/// `X,Y,YAW`.
pub fn parse_pose(s: &str) -> Result<Pose, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("--pose takes X,Y,YAW (three numbers), not `{s}`"))?;
    match v.as_slice() {
        [x, y, yaw] if v.iter().all(|n| n.is_finite()) => Ok(Pose {
            x: *x,
            y: *y,
            yaw: *yaw,
        }),
        _ => Err(format!("--pose takes X,Y,YAW (three numbers), not `{s}`")),
    }
}

/// The relative path from `from`'s folder to `to`.
pub fn relative(from: &Path, to: &Path) -> String {
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let (a, b) = (abs(from), abs(to));
    let base: Vec<_> = a
        .parent()
        .map(|p| p.components().collect())
        .unwrap_or_default();
    let target: Vec<_> = b.components().collect();
    let common = base.iter().zip(&target).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..base.len() {
        out.push("..");
    }
    for c in &target[common..] {
        out.push(c);
    }
    out.to_string_lossy().replace('\\', "/")
}
