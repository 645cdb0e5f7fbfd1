//! The robot of a scene: its URDF file read beside the file the scene is
//! written in, and checked to be URDF, before a simulator is built from it.
//!
//! A scene's `robot "…"` entry names its file relative to the file the
//! entry is written in (the span's file, as the [`SourceMap`] names it: the
//! loader's display name, so the same [`FsLoader`] reads it). A missing or
//! unreadable file is `E1001` and a file that is not URDF is `E1002`, each
//! at the `robot` entry (see [`crate::codes::ROBOT`]).
//!
//! Also [`domain_file`]: the domain a folder holds, for the commands that
//! build a world from `DOMAIN` (`faber sim domains/tube_pull`).

use crate::{Error, FsLoader};
use faber_compiler::SourceMap;
use faber_compiler::diag::Diagnostic;
use faber_compiler::ir::Scene;
use faber_compiler::resolve::normalise_path;
use faber_compiler::span::Span;
use std::path::{Path, PathBuf};

/// Where a scene's robot file is: its path joined to the folder of the file
/// the `robot` entry is written in, else of `domain_file`. None when the
/// scene has no robot.
pub fn robot_path(sources: &SourceMap, scene: &Scene, domain_file: &Path) -> Option<PathBuf> {
    let robot = scene.robot.as_ref()?;
    let written_in = robot
        .span
        .map(|s| PathBuf::from(&sources.get(s.file).name))
        .unwrap_or_else(|| domain_file.to_path_buf());
    let dir = written_in
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    Some(normalise_path(&dir.join(&robot.path)))
}

/// The text of `scene`'s robot file (None when the scene has no robot),
/// read through `loader` relative to the file the scene's `robot` entry is
/// written in ([`robot_path`]) and checked to parse as URDF. A file that
/// cannot be read is an `E1001` error and one that is not URDF an `E1002`
/// error, at the entry ([`Error::Invalid`]); without a span to point at,
/// a usage error saying the same.
pub fn robot_urdf(
    sources: &SourceMap,
    loader: &FsLoader,
    scene: &Scene,
    domain_file: &Path,
) -> Result<Option<String>, Error> {
    let (Some(robot), Some(path)) = (&scene.robot, robot_path(sources, scene, domain_file)) else {
        return Ok(None);
    };
    let span = robot.span.or(scene.span);
    let text = match loader.read(&path) {
        Ok((_, text)) => text,
        Err(e) => {
            let why = match &e {
                Error::Io { error, .. } if error.kind() == std::io::ErrorKind::NotFound => {
                    "no such file".to_string()
                }
                Error::Io { error, .. } => error.to_string(),
                other => other.to_string(),
            };
            let message = format!(
                "robot file `{}` not found: {}: {why}",
                robot.path,
                loader.display(&path)
            );
            return Err(at(
                span,
                "E1001",
                message,
                "the robot file is read from here",
                "the path is relative to the file that holds the `robot` entry",
            ));
        }
    };
    if let Err(e) = urdf_rs::read_from_string(&text) {
        let first = e.to_string();
        let first = first.lines().next().unwrap_or_default().to_string();
        let message = format!(
            "robot file `{}` is not valid URDF: {}: {first}",
            robot.path,
            loader.display(&path)
        );
        return Err(at(
            span,
            "E1002",
            message,
            "this robot file",
            "a URDF file is XML with one `<robot name=\"…\">` element of links and joints",
        ));
    }
    Ok(Some(text))
}

/// An error at `span` (or, without one, a usage error with the message).
fn at(span: Option<Span>, code: &'static str, message: String, label: &str, help: &str) -> Error {
    match span {
        Some(s) => {
            let mut d = Diagnostic::error(code, s, message);
            d.primary_label = label.to_string();
            d.help = Some(help.to_string());
            Error::Invalid(vec![d])
        }
        None => Error::usage(format!("{message} [{code}]")),
    }
}

/// The domain file a command names: a `.fab` file as given, or a folder's
/// domain, the file named after the folder (`domains/tube_pull` →
/// `domains/tube_pull/tube_pull.fab`), else the folder's only `.fab` file.
pub fn domain_file(path: &Path) -> Result<PathBuf, Error> {
    if !path.is_dir() {
        return if path.exists() {
            Ok(path.to_path_buf())
        } else {
            Err(Error::Missing(path.to_path_buf()))
        };
    }
    let named = path
        .file_name()
        .map(|n| path.join(format!("{}.fab", n.to_string_lossy())));
    if let Some(p) = named.filter(|p| p.is_file()) {
        return Ok(p);
    }
    let entries = std::fs::read_dir(path).map_err(|error| Error::Io {
        path: path.to_path_buf(),
        error,
    })?;
    let mut fabs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "fab"))
        .collect();
    fabs.sort();
    match fabs.len() {
        1 => Ok(fabs.remove(0)),
        0 => Err(Error::usage(format!(
            "{} holds no `.fab` file",
            path.display()
        ))),
        _ => Err(Error::usage(format!(
            "{} holds several `.fab` files and none is named after the folder; name the file",
            path.display()
        ))),
    }
}
