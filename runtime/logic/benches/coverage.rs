//! Coverage testing, the learner's hot loop: a 14-literal clause like the
//! paper's initial hs (six structural and eight spatial literals) tested
//! against 10,000 seeded random primitive states. Prints tests per second
//! (median of 5 runs) and how many states the clause covers. No assertions.
//!
//! `cargo bench -p faber-logic --bench coverage`

use faber_compiler::ir::{
    self, Attr, Constraint, Extent, LinExpr, PredId, Rel, SortId, SpatialBody, SpatialDef,
};
use faber_logic::{Database, Options, StateIndex};
use std::time::Instant;

const BACKGROUND: &str = "
attached(hook_a_handle, hook_a_hook).
attached(hook_b_handle, hook_b_hook).
attached_side(hook_a_handle, hook_a_hook, right).
attached_side(hook_b_handle, hook_b_hook, left).
attached_end(hook_a_handle, hook_a_hook, back).
attached_end(hook_b_handle, hook_b_hook, back).
attached_angle(hook_a_handle, hook_a_hook, right_angle).
attached_angle(hook_b_handle, hook_b_hook, right_angle).
num_attachment(hook_a_handle, hook_a_hook, none, 1).
num_attachment(hook_b_handle, hook_b_hook, none, 1).
narrower(hook_a_hook, hook_a_handle).
narrower(hook_b_hook, hook_b_handle).
";

const HS: &str = "
tool_pose(Handle, Box) :-
    attached(Handle, Hook),
    attached_side(Handle, Hook, right),
    attached_end(Handle, Hook, back),
    attached_angle(Handle, Hook, right_angle),
    num_attachment(Handle, Hook, _Hook2, 1),
    narrower(Hook, Handle),
    in_tube1(Box, Tube),
    in_tube2(Hook, Tube),
    in_tube_side1(Box, Tube, right),
    in_tube_side2(Hook, Tube, right),
    in_tube_end1(Box, Tube, back),
    in_tube_end2(Hook, Tube, back),
    touching1(Hook, Box, back),
    touching2(Handle, Box, right).
";

fn c(terms: Vec<(f64, u32, Attr)>, rel: Rel) -> Constraint {
    Constraint {
        expr: LinExpr {
            terms,
            constant: 0.0,
        },
        rel,
        tolerance: 0.01,
        span: None,
    }
}

fn def(params: usize, body: SpatialBody) -> SpatialDef {
    SpatialDef {
        pred: PredId(0),
        params: vec![SortId(0); params],
        tolerance: 0.01,
        body,
    }
}

fn setup(db: &mut Database) {
    use Attr::*;
    let inside = || {
        SpatialBody::All(vec![
            c(vec![(1.0, 1, Xmin), (-1.0, 0, Xmin)], Rel::Le),
            c(vec![(1.0, 0, Xmax), (-1.0, 1, Xmax)], Rel::Le),
            c(vec![(1.0, 1, Ymin), (-1.0, 0, Ymin)], Rel::Le),
            c(vec![(1.0, 0, Ymax), (-1.0, 1, Ymax)], Rel::Le),
        ])
    };
    let (left, right, front, back) = (
        db.intern("left"),
        db.intern("right"),
        db.intern("front"),
        db.intern("back"),
    );
    let side = || SpatialBody::Cases {
        param: 2,
        cases: vec![
            (
                left,
                vec![c(vec![(1.0, 0, Xmax), (-1.0, 1, Xmid)], Rel::Le)],
            ),
            (
                right,
                vec![c(vec![(-1.0, 0, Xmin), (1.0, 1, Xmid)], Rel::Le)],
            ),
        ],
    };
    let end = || SpatialBody::Cases {
        param: 2,
        cases: vec![
            (
                front,
                vec![c(vec![(1.0, 0, Ymax), (-1.0, 1, Ymid)], Rel::Le)],
            ),
            (
                back,
                vec![c(vec![(-1.0, 0, Ymin), (1.0, 1, Ymid)], Rel::Le)],
            ),
        ],
    };
    for (name, body) in [
        ("in_tube1", inside()),
        ("in_tube2", inside()),
        ("in_tube_side1", side()),
        ("in_tube_side2", side()),
        ("in_tube_end1", end()),
        ("in_tube_end2", end()),
    ] {
        let n = if name.starts_with("in_tube_") { 3 } else { 2 };
        let s = db.intern(name);
        db.add_spatial(s, def(n, body));
    }
    let t1 = db.intern("touching1");
    db.add_spatial(
        t1,
        def(
            3,
            SpatialBody::Cases {
                param: 2,
                cases: vec![
                    (
                        back,
                        vec![c(vec![(1.0, 0, Ymin), (-1.0, 1, Ymax)], Rel::Eq)],
                    ),
                    (
                        front,
                        vec![c(vec![(1.0, 0, Ymax), (-1.0, 1, Ymin)], Rel::Eq)],
                    ),
                ],
            },
        ),
    );
    let t2 = db.intern("touching2");
    db.add_spatial(
        t2,
        def(
            3,
            SpatialBody::Cases {
                param: 2,
                cases: vec![
                    (
                        right,
                        vec![c(vec![(1.0, 0, Xmin), (-1.0, 1, Xmax)], Rel::Eq)],
                    ),
                    (
                        left,
                        vec![c(vec![(1.0, 0, Xmax), (-1.0, 1, Xmin)], Rel::Eq)],
                    ),
                ],
            },
        ),
    );
}

struct Rng(u64);
impl Rng {
    fn f(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn states(db: &mut Database, n: usize) -> Vec<StateIndex> {
    let names = [
        "tube",
        "cube",
        "hook_a_handle",
        "hook_a_hook",
        "hook_b_handle",
        "hook_b_hook",
    ]
    .map(|s| db.intern(s));
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    (0..n)
        .map(|_| {
            let tube = Extent {
                xmin: 0.0,
                ymin: 0.0,
                xmax: 0.2,
                ymax: 1.0,
            };
            let cx = 0.02 + rng.f() * 0.13;
            let cy = 0.05 + rng.f() * 0.85;
            let cube = Extent {
                xmin: cx,
                ymin: cy,
                xmax: cx + 0.05,
                ymax: cy + 0.05,
            };
            let hy = cube.ymax + (rng.f() - 0.5) * 0.03;
            let hook = Extent {
                xmin: cube.xmin,
                ymin: hy,
                xmax: cube.xmax + 0.02,
                ymax: hy + 0.02,
            };
            let hx = cube.xmax + (rng.f() - 0.5) * 0.03;
            let handle = Extent {
                xmin: hx,
                ymin: 0.0,
                xmax: hx + 0.02,
                ymax: hook.ymax,
            };
            let other = Extent {
                xmin: 0.5,
                ymin: 0.5,
                xmax: 0.6,
                ymax: 0.6,
            };
            StateIndex::from_extents(vec![
                (names[0], tube),
                (names[1], cube),
                (names[2], handle),
                (names[3], hook),
                (names[4], other),
                (names[5], other),
            ])
        })
        .collect()
}

fn main() {
    let mut db = Database::new();
    setup(&mut db);
    let r = db.consult_text("background.pl", BACKGROUND);
    if !r.diagnostics.is_empty() {
        eprintln!("background: {:?}", r.diagnostics);
        return;
    }
    let mut sources = faber_compiler::SourceMap::new();
    let f = sources.add("hs.pl", HS);
    let (clauses, diags) = faber_compiler::prolog::parse_program(&sources, f, db.symbols_mut());
    if !diags.is_empty() || clauses.is_empty() {
        eprintln!("hs: {diags:?}");
        return;
    }
    let hs = &clauses[0];
    let lits = hs.body.len();
    let n = 10_000;
    let sts = states(&mut db, n);
    let tp = db.intern("tool_pose");
    let (h, c) = (db.intern("hook_a_handle"), db.intern("cube"));
    let example = ir::Term::Compound(tp, vec![ir::Term::Atom(h), ir::Term::Atom(c)]);
    let cov = match db.prepare_coverage(hs) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{e}");
            return;
        }
    };
    let mut rates = Vec::new();
    let mut covered = 0;
    for _ in 0..5 {
        let mut cv = db.coverer(Options::default());
        covered = 0;
        let t = Instant::now();
        for s in &sts {
            if cv.covers(&cov, &example, s).unwrap_or(false) {
                covered += 1;
            }
        }
        rates.push(n as f64 / t.elapsed().as_secs_f64());
    }
    rates.sort_by(f64::total_cmp);
    println!(
        "coverage: {lits}-literal hs clause x {n} primitive states: {covered} covered; median {:.0} tests/s ({:.2} us/test)",
        rates[2],
        1e6 / rates[2]
    );
}
