//! The driver's registry of diagnostic codes (`E10xx`: files a compiled
//! domain names, read when a world is built from it), in the one format of
//! [`CodeInfo`] (see `faber_compiler::codes`; `faber explain` chains this
//! table after the engine's).
//!
//! The examples are run by this module's test: a block is a faber file
//! (`world.fab`), followed by the files it names, each after a line
//! `% file NAME:` (its text is the lines that follow, up to the next such
//! line). The files are written to a temporary folder and the scene's
//! robot read with [`crate::robot_urdf`]: the erroneous example must report
//! its code, the corrected one must read cleanly.

pub use faber_compiler::CodeInfo;

/// The driver's codes (sorted by code).
pub const ROBOT: &[CodeInfo] = &[
    CodeInfo {
        code: "E1001",
        title: "robot file not found",
        explanation: r#"A scene's `robot "…"` entry names a URDF file that cannot be read. The
path is relative to the file the `robot` entry is written in (for a
scene variant, the file of the base scene's entry), not to the folder
the command runs in.

Erroneous example:

    module arm_world;
    scene bench_world { robot "arms/arm.urdf" at (0.0, -0.25, 0.3); }
    % file arm.urdf:
    <robot name="arm"><link name="base"/></robot>

Corrected example:

    module arm_world;
    scene bench_world { robot "arm.urdf" at (0.0, -0.25, 0.3); }
    % file arm.urdf:
    <robot name="arm"><link name="base"/></robot>

Check the spelling and the `../` steps against where the files lie."#,
    },
    CodeInfo {
        code: "E1002",
        title: "robot file is not valid URDF",
        explanation: r#"The file a scene's `robot "…"` entry names was read but does not parse
as URDF (XML with one `<robot name="…">` element holding `<link>` and
`<joint>` elements); the message gives the URDF reader's complaint.

Erroneous example:

    module arm_world;
    scene bench_world { robot "arm.urdf" at (0.0, -0.25, 0.3); }
    % file arm.urdf:
    <robot name="arm"><link name="base">

Corrected example:

    module arm_world;
    scene bench_world { robot "arm.urdf" at (0.0, -0.25, 0.3); }
    % file arm.urdf:
    <robot name="arm"><link name="base"/></robot>

Whether the arm is one faber can drive is checked when the world is
built (`faber sim`)."#,
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Error, FsLoader, compile_file, robot_urdf};
    use faber_compiler::SourceMap;
    use faber_compiler::codes::{examples, format_problems};
    use std::path::Path;

    /// The files of an example block: `world.fab` first, then each
    /// `% file NAME:` section.
    fn files(block: &str) -> Vec<(String, String)> {
        let mut out = vec![("world.fab".to_string(), String::new())];
        for line in block.lines() {
            if let Some(name) = line
                .strip_prefix("% file ")
                .and_then(|r| r.strip_suffix(':'))
            {
                out.push((name.to_string(), String::new()));
            } else if let Some((_, text)) = out.last_mut() {
                text.push_str(line);
                text.push('\n');
            }
        }
        out
    }

    /// Runs one example in a fresh folder: the codes reported.
    fn run(code: &str, which: usize, block: &str) -> Vec<&'static str> {
        let dir = std::env::temp_dir().join(format!(
            "faber-driver-codes-{}-{code}-{which}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        for (name, text) in files(block) {
            let p = dir.join(&name);
            std::fs::create_dir_all(p.parent().unwrap_or(&dir)).expect("temp folder");
            std::fs::write(&p, text).expect("writes");
        }
        let mut sources = SourceMap::new();
        let mut loader = FsLoader::relative_to(&dir);
        let reported = compile_file(&mut sources, &mut loader, Path::new("world.fab"))
            .expect("world.fab is readable");
        let mut codes: Vec<&'static str> = reported
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| d.code)
            .collect();
        if let Some(d) = &reported.value {
            for scene in &d.scenes {
                match robot_urdf(&sources, &loader, scene, Path::new("world.fab")) {
                    Ok(_) => {}
                    Err(Error::Invalid(diags)) => codes.extend(diags.iter().map(|d| d.code)),
                    Err(e) => panic!("{code}: {e}"),
                }
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
        codes
    }

    #[test]
    fn the_registry_keeps_the_format_and_every_example_does_what_it_says() {
        let problems = format_problems(ROBOT, |c| c.starts_with("E10") && c.len() == 5);
        assert!(problems.is_empty(), "{problems:#?}");
        for c in ROBOT {
            let ex = examples(c.explanation);
            assert_eq!(
                run(c.code, 0, &ex[0]),
                vec![c.code],
                "{}: the erroneous example",
                c.code
            );
            assert_eq!(
                run(c.code, 1, &ex[1]),
                Vec::<&str>::new(),
                "{}: the corrected example",
                c.code
            );
        }
    }

    #[test]
    fn the_robot_path_is_relative_to_the_file_of_the_robot_entry() {
        let dir = std::env::temp_dir().join(format!("faber-driver-robot-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).expect("temp folder");
        std::fs::create_dir_all(dir.join("robots")).expect("temp folder");
        std::fs::write(
            dir.join("sub/base.fab"),
            "module base;\nscene w { robot \"../robots/arm.urdf\" at (0.0, 0.0, 0.0); }\n",
        )
        .expect("writes");
        std::fs::write(
            dir.join("main.fab"),
            "module main;\nuse \"sub/base.fab\";\n",
        )
        .expect("writes");
        let urdf = "<robot name=\"arm\"><link name=\"base\"/></robot>\n";
        std::fs::write(dir.join("robots/arm.urdf"), urdf).expect("writes");
        let mut sources = SourceMap::new();
        let mut loader = FsLoader::relative_to(&dir);
        let d = compile_file(&mut sources, &mut loader, Path::new("main.fab"))
            .expect("readable")
            .value
            .expect("compiles");
        let got = robot_urdf(&sources, &loader, &d.scenes[0], Path::new("main.fab"));
        let path = crate::robot::robot_path(&sources, &d.scenes[0], Path::new("main.fab"));
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(got.ok().flatten().as_deref(), Some(urdf));
        assert_eq!(path, Some(Path::new("robots/arm.urdf").to_path_buf()));
    }
}
