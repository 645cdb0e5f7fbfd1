//! A tiny driver: `cargo run -p faber-logic --example pl FILE.pl 'GOAL'`
//! prints each answer as `['X'=...]` (the differential-test format).

use faber_logic::{Database, Options, toplevel};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: pl FILE.pl GOAL");
        std::process::exit(2);
    }
    let text = std::fs::read_to_string(&args[1]).unwrap_or_default();
    let mut db = Database::new();
    for d in &db.consult_text(&args[1], &text).diagnostics {
        eprintln!("{}: {}", d.code, d.message);
    }
    let read = db.query_text(&args[2]);
    for d in &read.diagnostics {
        eprintln!("{}: {}", d.code, d.message);
    }
    let Some(q) = read.value else {
        std::process::exit(2);
    };
    let mut sols = db.solve(&q, Options::default(), None);
    for a in sols.by_ref() {
        match a {
            Ok(a) => println!("{}", toplevel::format_bindings_list(&db, &a)),
            Err(e) => {
                println!("error({})", e.formal());
                eprintln!("{e}");
                break;
            }
        }
    }
    print!("{}", sols.output());
}
