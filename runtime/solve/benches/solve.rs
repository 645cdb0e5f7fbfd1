//! The time per solve call on the paper's case: the final hs of
//! `domains/tube_pull/expected/final.fab` bound to the teacher's tool and
//! cube, four yaws, the scene's obstacles. Run with
//! `cargo bench -p faber-solve`.

use faber_compiler::SourceMap;
use faber_driver::compile_file;
use faber_solve::{Options, Problem, obstacles, spatial_literals};
use faber_tests::{FsLoader, workspace_root};
use std::path::Path;
use std::time::Instant;

fn main() -> Result<(), String> {
    let mut sources = SourceMap::new();
    let mut loader = FsLoader::relative_to(workspace_root());
    let path = Path::new("domains/tube_pull/expected/final.fab");
    let r = compile_file(&mut sources, &mut loader, path).map_err(|e| e.to_string())?;
    let d = r.value.ok_or("final.fab does not compile")?;
    let h = d.hypotheses.first().ok_or("no hypothesis")?;
    let b = [
        ("Handle", "hook_n3_handle"),
        ("Box", "cube"),
        ("Hook", "hook_n3_hook"),
        ("Tube", "tube"),
        ("Side", "right"),
        ("End", "back"),
    ];
    let tool_name = d.symbols.get("hook_n3").ok_or("no hook_n3")?;
    let tool = d
        .tools
        .iter()
        .find(|t| t.name == tool_name)
        .ok_or("no tool")?;
    let state = d.states.first().ok_or("no state")?;
    let scene = d.scenes.first().ok_or("no scene")?;
    let p = Problem {
        domain: &d,
        tool,
        state,
        hg: spatial_literals(&d, &h.hg, &b),
        hs: spatial_literals(&d, &h.hs, &b),
        obstacles: obstacles::from_scene(&d, scene, state),
    };
    let runs = 200u32;
    let start = Instant::now();
    for seed in 0..u64::from(runs) {
        let o = Options {
            seed,
            ..Options::default()
        };
        faber_solve::solve(&p, &o).map_err(|e| format!("{e:?}"))?;
    }
    let per = start.elapsed() / runs;
    println!(
        "solve: {} literals, 4 yaws: {:.1} µs per call ({runs} calls)",
        p.hs.len(),
        per.as_secs_f64() * 1e6
    );
    Ok(())
}
