//! One seed of a study (`faber study --task DIR --index I`, what each
//! local process and each Slurm array task runs): the learning run as
//! `faber learn --seed N -o DIR/seed-N/learned.fab` runs it (resumed from
//! its checkpoint when one is there), then the held-out evaluation, then
//! `result.json`, written last and atomically: a seed is done exactly when
//! its result is there. A failure writes `failed.json` with the reason
//! and exits 1; progress lines go to standard error (the task's log).

use super::super::Exit;
use super::folder::{Folder, domain_digest};
use crate::learning;
use faber_compiler::ir::{self, Medium};
use faber_driver::write_atomic;
use faber_learn::eval::{self, EvalOptions};
use faber_learn::run::{Event, LearnOptions, Provenance, Worlds, learn};
use faber_learn::scenario::Scenario;
use faber_learn::study::{SeedResult, eval_seed};
use faber_sim::worlds::SimWorlds;
use std::time::Instant;

/// Runs the seed at `index` of the study in `folder`.
pub fn run(folder: &Folder, index: u64) -> Exit {
    if index >= folder.options.seeds {
        return super::super::usage(format!(
            "--index {index}: the study has {} seeds",
            folder.options.seeds
        ));
    }
    let seed = folder.options.first + index;
    if folder.result(seed).is_some() {
        eprintln!("seed {seed}: done already");
        return Exit::Ok;
    }
    let failed = folder.seed_dir(seed).join("failed.json");
    match go(folder, seed) {
        Ok(()) => {
            let _ = std::fs::remove_file(&failed);
            Exit::Ok
        }
        Err(reason) => {
            eprintln!("seed {seed}: failed: {reason}");
            let attempt = std::env::var("SLURM_RESTART_COUNT")
                .ok()
                .and_then(|n| n.parse::<u32>().ok())
                .map_or(1, |n| n + 1);
            let v = serde_json::json!({"seed": seed, "reason": reason, "attempt": attempt});
            let _ = write_atomic(&failed, v.to_string());
            Exit::Finding
        }
    }
}

fn go(folder: &Folder, seed: u64) -> Result<(), String> {
    let o = &folder.options;
    let dir = folder.seed_dir(seed);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut sources = faber_compiler::SourceMap::new();
    let reported =
        faber_driver::compile_file(&mut sources, &mut faber_driver::FsLoader::new(), &o.domain)
            .map_err(|e| e.to_string())?;
    let d = reported
        .value
        .ok_or_else(|| format!("{} no longer compiles", o.domain.display()))?;
    if domain_digest(&d) != o.domain_digest {
        return Err(format!(
            "{} has changed since the study began: its seeds would not be one study",
            o.domain.display()
        ));
    }
    let task = d
        .learning
        .first()
        .cloned()
        .ok_or("the domain has no learning task")?;
    let scenario = Scenario::of_task(d.clone(), 0, None).map_err(|e| e.to_string())?;
    let urdf = faber_driver::robot_urdf(
        &sources,
        &faber_driver::FsLoader::new(),
        scenario.scene(),
        &o.domain,
    )
    .map_err(|e| e.to_string())?;
    let worlds = SimWorlds::for_task(d.clone(), urdf, &task);
    let output = folder.learned(seed);
    let checkpoint = learning::checkpoint_path(&output);
    let resume = if checkpoint.exists() {
        let c = learning::read_checkpoint(&checkpoint)?;
        eprintln!(
            "seed {seed}: resuming from its checkpoint ({} trials recorded)",
            c.trials.len()
        );
        Some(c)
    } else {
        None
    };
    learning::writable(&output, &checkpoint)?;
    let _lock = learning::Lock::take(&output)?;
    let provenance = Provenance {
        domain: o.domain_digest.clone(),
        from: None,
    };
    let options = LearnOptions {
        seed: Some(seed),
        start: None,
        resume: resume.as_ref(),
        policy: o.policy,
        provenance: Some(&provenance),
    };
    let mut saver = learning::Saver::new(checkpoint, resume.as_ref().map_or(0, |c| c.trials.len()));
    let replayed = resume.as_ref().map_or(0, |c| c.trials.len() as u32);
    let start = Instant::now();
    let learned = learn(
        scenario.clone(),
        &worlds,
        &options,
        &mut |c| saver.save(c),
        &mut |e| {
            if let Event::Done(r) = e {
                // The demonstration is trial 1: the checkpoint's records are
                // trials 2 ..= replayed + 1.
                eprintln!(
                    "seed {seed}: trial {} ({}): {}{}",
                    r.trial,
                    r.world,
                    match r.label {
                        Some(ir::Label::Positive) => "positive",
                        Some(ir::Label::Negative) => "negative",
                        None => "no example",
                    },
                    if r.trial <= replayed + 1 {
                        " (replayed from the checkpoint)"
                    } else {
                        ""
                    }
                );
            }
        },
    )
    .map_err(|e| e.to_string())?;
    if let Some(e) = &saver.error {
        return Err(format!("could not save the checkpoint: {e}"));
    }
    let learn_seconds = start.elapsed().as_secs_f64();
    learning::write_results(
        &o.domain,
        &output,
        &learned,
        seed,
        &d,
        &learning::demo_tool(&d, &task),
    )?;
    // The held-out runs, in the learner's symbols (which extend the
    // domain's), in each scene asked for.
    let mut held_out = scenario.clone();
    held_out.domain_mut().symbols = learned.symbols.clone();
    let scenes: Vec<Option<ir::Symbol>> = if o.scenes.is_empty() {
        vec![None]
    } else {
        o.scenes
            .iter()
            .map(|n| {
                d.scenes
                    .iter()
                    .find(|s| d.name(s.name) == n)
                    .map(|s| Some(s.name))
                    .ok_or_else(|| format!("the domain has no scene `{n}`"))
            })
            .collect::<Result<_, _>>()?
    };
    let held: Vec<Scenario> = scenes
        .iter()
        .map(|scene| Scenario::of_task(held_out.domain().clone(), 0, *scene))
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    let scene_names: Vec<String> = held
        .iter()
        .map(|s| d.name(s.scene().name).to_string())
        .collect();
    // The k-th scene's held-out runs of `h` in `medium`: the same
    // situations whatever the hypothesis and the world.
    let evaluate = |k: usize, h: &ir::Hypothesis, medium: Medium| {
        let options = EvalOptions {
            medium,
            runs: o.held_out,
            seed: eval_seed(seed).wrapping_add(k as u64),
        };
        eval::evaluate(&held[k], h, &worlds, options, &|_| {}).map_err(|e| e.to_string())
    };
    let start = Instant::now();
    let mut runs = vec![];
    for (k, name) in scene_names.iter().enumerate() {
        eprintln!("seed {seed}: {} held-out scenes in `{name}`", o.held_out);
        runs.extend(evaluate(k, &learned.hypothesis, Medium::Sim)?);
    }
    // The transfer gap: the first medium's hypothesis and the final one on
    // the same scenes in the last medium's world.
    let transfer = match (o.transfer, learned.after_media.first(), task.media.last()) {
        (true, Some(first), Some(&last)) if task.media.len() > 1 => {
            let successes = |runs: Vec<faber_learn::eval::EvalRun>| {
                runs.iter().filter(|r| r.success).count() as u32
            };
            let mut t = faber_learn::study::Transfer {
                world: worlds.name(last),
                scenes: 0,
                first_in_sim: 0,
                first_in_last: 0,
                final_in_last: 0,
            };
            for k in 0..held.len() {
                eprintln!(
                    "seed {seed}: the transfer gap, {} scenes three times",
                    o.held_out
                );
                t.scenes += o.held_out;
                t.first_in_sim += successes(evaluate(k, first, Medium::Sim)?);
                t.first_in_last += successes(evaluate(k, first, last)?);
                t.final_in_last += successes(evaluate(k, &learned.hypothesis, last)?);
            }
            Some(t)
        }
        _ => None,
    };
    let eval_seconds = start.elapsed().as_secs_f64();
    let text = |c: &ir::Clause| {
        faber_compiler::print::ir_clause(
            c,
            &learned.symbols,
            faber_compiler::unlower::VarNames::Table(&c.var_names),
        )
    };
    let result = SeedResult::new(
        seed,
        &learned,
        &|m| worlds.name(m),
        (text(&learned.hypothesis.hg), text(&learned.hypothesis.hs)),
        scene_names,
        &runs,
        (learn_seconds, eval_seconds),
    );
    let result = SeedResult { transfer, ..result };
    let json = serde_json::to_string_pretty(&result).map_err(|e| e.to_string())?;
    write_atomic(&dir.join("result.json"), json).map_err(|e| e.to_string())?;
    eprintln!(
        "seed {seed}: done: {:.0} % of {} held-out scenes; trials {}",
        result.held_out_rate * 100.0,
        runs.len(),
        result
            .media
            .iter()
            .map(|m| format!("{} {}", m.world, m.trials))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
