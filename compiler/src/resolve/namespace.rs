//! World items across modules: which scenes, states, demos and problems of
//! a used module a file sees, under which names, and which of them reach
//! the checker.
//!
//! - `use "f.fab";` imports every world item of `f` under its own name; an
//!   item the file defines itself shadows an imported one of that name (so
//!   a variant of a domain may define its own `cube_out`).
//! - `use "f.fab"::{a, b};` imports `a` and `b` only.
//! - `use "f.fab" as m;` imports none by its plain name.
//!
//! In every case `m::a` names `a` of `f`, where `m` is the alias or else
//! `f`'s `module` name (its file stem if it has none). Imports are not
//! passed on: a module sees what it defines and what it imports itself.
//!
//! The checker knows one namespace per kind, so this pass renames. An item
//! keeps its name when the root file sees it under that name and becomes
//! `module::name` otherwise; every reference to a world item (a demo's
//! scene and state, a learning task's demo, an example's state, a scene's
//! base, a problem's scene) is rewritten to the name of the item it
//! resolves to in its own module. A used module's world items reach the
//! checker when the root imports that module wholesale or when a checked
//! item refers to them; the others are left out (they are checked when
//! their own file is).

use super::Program;
use crate::ast::{Ident, Item, StateRef};
use crate::diag::Diagnostic;
use crate::span::{FileId, SourceMap, Span};
use std::collections::{HashMap, HashSet};

/// The kinds of named world items, each its own namespace (as in the checker).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
enum Kind {
    Scene,
    State,
    Demo,
    Problem,
}

/// A named world item: its module (an index into the program) and its kind and name.
type Key = (usize, Kind, String);

/// The name and kind a world item is defined with, if it has one.
fn defined_name(item: &Item) -> Option<(Kind, &Ident)> {
    match item {
        Item::Scene(s) => Some((Kind::Scene, &s.name)),
        Item::State(s) => Some((Kind::State, &s.name)),
        Item::Demo(d) => Some((Kind::Demo, &d.name)),
        Item::Problem(p) => Some((Kind::Problem, &p.name)),
        _ => None,
    }
}

/// Is the item a world item (named or not), which belongs to its module?
fn is_world(item: &Item) -> bool {
    matches!(
        item,
        Item::Scene(_)
            | Item::State(_)
            | Item::Demo(_)
            | Item::Problem(_)
            | Item::Learn(_)
            | Item::Hypothesis(_)
            | Item::Examples(_)
    )
}

/// The references to world items an item makes, with the kind each names.
fn references(item: &mut Item) -> Vec<(Kind, &mut Ident)> {
    let mut out = vec![];
    match item {
        Item::Scene(s) => out.extend(s.base.as_mut().map(|b| (Kind::Scene, b))),
        Item::Demo(d) => {
            out.extend(d.scene.as_mut().map(|s| (Kind::Scene, s)));
            if let Some(StateRef::Named(n)) = &mut d.state {
                out.push((Kind::State, n));
            }
        }
        Item::Learn(l) => out.push((Kind::Demo, &mut l.demo)),
        Item::Hypothesis(h) => {
            for e in &mut h.examples {
                if let StateRef::Named(n) = &mut e.state {
                    out.push((Kind::State, n));
                }
            }
        }
        Item::Examples(set) => {
            for e in &mut set.examples {
                if let StateRef::Named(n) = &mut e.state {
                    out.push((Kind::State, n));
                }
            }
        }
        Item::Problem(p) => out.extend(p.scene.as_mut().map(|s| (Kind::Scene, s))),
        _ => {}
    }
    out
}

/// What one module sees.
#[derive(Default)]
struct Scope {
    /// A name as the module writes it (`a` or `m::a`), by kind → the item.
    names: HashMap<(Kind, String), Key>,
    /// The modules it imports wholesale.
    globs: Vec<usize>,
}

/// The facts about the loaded modules that naming needs.
struct Table {
    /// Per module: its named world items → their item index.
    owned: Vec<HashMap<(Kind, String), usize>>,
    /// Per module: the prefix of its qualified names.
    module_name: Vec<String>,
    scopes: Vec<Scope>,
    root: usize,
}

impl Table {
    /// The name the checker knows the item by.
    fn checked_name(&self, (m, kind, name): &Key) -> String {
        let root = &self.scopes[self.root];
        let plain = *m == self.root
            || root.names.get(&(*kind, name.clone())) == Some(&(*m, *kind, name.clone()))
            || (root.globs.contains(m)
                && !self.owned[self.root].contains_key(&(*kind, name.clone())));
        if plain {
            name.clone()
        } else {
            format!("{}::{name}", self.module_name[*m])
        }
    }
}

/// Applies the import rules to a loaded program: reports bad imports,
/// renames world items and their references, and drops the used modules'
/// world items that the root does not reach.
pub(super) fn scope(program: &mut Program, sources: &SourceMap, diags: &mut Vec<Diagnostic>) {
    let Some(root) = program.modules.len().checked_sub(1) else {
        return;
    };
    let index: HashMap<FileId, usize> = program
        .modules
        .iter()
        .enumerate()
        .map(|(i, m)| (m.file, i))
        .collect();
    let owned: Vec<HashMap<(Kind, String), usize>> = program
        .modules
        .iter()
        .map(|m| {
            m.ast
                .items
                .iter()
                .enumerate()
                .filter_map(|(i, it)| defined_name(it).map(|(k, n)| ((k, n.name.clone()), i)))
                .collect()
        })
        .collect();
    let module_name: Vec<String> = program
        .modules
        .iter()
        .map(|m| {
            m.ast
                .items
                .iter()
                .find_map(|i| match i {
                    Item::Module(n) => Some(n.name.clone()),
                    _ => None,
                })
                .unwrap_or_else(|| file_stem(&sources.get(m.file).name))
        })
        .collect();
    let mut table = Table {
        owned,
        module_name,
        scopes: vec![],
        root,
    };
    for m in 0..program.modules.len() {
        let scope = build_scope(program, m, &index, &table, diags);
        table.scopes.push(scope);
    }
    let keep = rename(program, &table);
    drop_unreached(program, &keep);
}

/// A file's stem: `domains/tube_pull/tube_pull.fab` → `tube_pull`.
fn file_stem(display: &str) -> String {
    let base = display.rsplit(['/', '\\']).next().unwrap_or(display);
    base.strip_suffix(".fab").unwrap_or(base).to_string()
}

/// The scope of module `m`: its own items, then what each of its `use`s imports.
fn build_scope(
    program: &Program,
    m: usize,
    index: &HashMap<FileId, usize>,
    table: &Table,
    diags: &mut Vec<Diagnostic>,
) -> Scope {
    let mut scope = Scope::default();
    for (k, n) in table.owned[m].keys() {
        scope.names.insert((*k, n.clone()), (m, *k, n.clone()));
    }
    let module = &program.modules[m];
    let mut aliases: HashMap<String, Span> = HashMap::new();
    for (item, file) in &module.uses {
        let (Some(Item::Use(u)), Some(&dep)) = (module.ast.items.get(*item), index.get(file))
        else {
            continue;
        };
        let prefix = match &u.alias {
            Some(a) => {
                if let Some(prev) = aliases.insert(a.name.clone(), a.span) {
                    diags.push(
                        Diagnostic::error(
                            "E0103",
                            a.span,
                            format!("the module name `{}` is given twice", a.name),
                        )
                        .with_primary_label("given again here")
                        .with_label(prev, "first given here"),
                    );
                }
                a.name.clone()
            }
            None => table.module_name[dep].clone(),
        };
        for (k, n) in table.owned[dep].keys() {
            scope
                .names
                .insert((*k, format!("{prefix}::{n}")), (dep, *k, n.clone()));
        }
        match (&u.alias, &u.names) {
            (Some(_), _) => {}
            (None, Some(names)) => {
                for n in names {
                    import_one(program, m, dep, n, table, &mut scope, diags);
                }
            }
            (None, None) => {
                scope.globs.push(dep);
                for (k, n) in table.owned[dep].keys() {
                    let key = (*k, n.clone());
                    if !table.owned[m].contains_key(&key) {
                        scope.names.entry(key).or_insert((dep, *k, n.clone()));
                    }
                }
            }
        }
    }
    scope
}

/// `use "f.fab"::{…, name, …}` in module `m`: every item of that name in
/// `dep`, or an error when it has none or `m` defines the name too.
fn import_one(
    program: &Program,
    m: usize,
    dep: usize,
    name: &Ident,
    table: &Table,
    scope: &mut Scope,
    diags: &mut Vec<Diagnostic>,
) {
    let found: Vec<Kind> = table.owned[dep]
        .keys()
        .filter(|(_, n)| *n == name.name)
        .map(|(k, _)| *k)
        .collect();
    if found.is_empty() {
        let others = table.owned[dep].keys().map(|(_, n)| n.as_str());
        let mut d = Diagnostic::error(
            "E0104",
            name.span,
            format!(
                "`{}` defines no scene, state, demo or problem `{}`",
                table.module_name[dep], name.name
            ),
        )
        .with_primary_label("not in that module");
        if let Some(near) = crate::check::closest(&name.name, others) {
            d = d.with_help(format!("a world item with a similar name exists: `{near}`"));
        } else {
            d = d.with_help(
                "only world items are imported by name; the vocabulary (sorts, objects, predicates, tools, actions) of every used module is shared",
            );
        }
        diags.push(d);
        return;
    }
    for k in found {
        if let Some(&own) = table.owned[m].get(&(k, name.name.clone())) {
            let item = &program.modules[m].ast.items[own];
            let span = defined_name(item).map_or(item.span(), |(_, n)| n.span);
            diags.push(
                Diagnostic::error(
                    "E0103",
                    name.span,
                    format!(
                        "`{}` is imported from `{}` and defined in this file too",
                        name.name, table.module_name[dep]
                    ),
                )
                .with_primary_label("imported here")
                .with_label(span, "defined here"),
            );
            continue;
        }
        scope
            .names
            .insert((k, name.name.clone()), (dep, k, name.name.clone()));
    }
}

/// Renames the reached world items and their references; returns the
/// reached items as (module, item index).
fn rename(program: &mut Program, table: &Table) -> HashSet<(usize, usize)> {
    let root = table.root;
    let mut work: Vec<(usize, usize)> = vec![];
    for (i, it) in program.modules[root].ast.items.iter().enumerate() {
        if is_world(it) {
            work.push((root, i));
        }
    }
    for &dep in &table.scopes[root].globs {
        for (i, it) in program.modules[dep].ast.items.iter().enumerate() {
            let shadowed = defined_name(it)
                .is_some_and(|(k, n)| table.owned[root].contains_key(&(k, n.name.clone())));
            if is_world(it) && !shadowed {
                work.push((dep, i));
            }
        }
    }
    let mut keep: HashSet<(usize, usize)> = HashSet::new();
    while let Some((m, i)) = work.pop() {
        if !keep.insert((m, i)) {
            continue;
        }
        let item = &mut program.modules[m].ast.items[i];
        if let Some((k, n)) = defined_name(item) {
            let new = table.checked_name(&(m, k, n.name.clone()));
            set_defined_name(item, new);
        }
        for (kind, r) in references(item) {
            match table.scopes[m].names.get(&(kind, r.name.clone())) {
                Some(key) => {
                    r.name = table.checked_name(key);
                    if let Some(&j) = table.owned[key.0].get(&(key.1, key.2.clone())) {
                        work.push((key.0, j));
                    }
                }
                // Unknown: the checker says so. Qualified, so that a used
                // module's reference never lands on the root's item.
                None if m != root && !r.name.contains("::") => {
                    r.name = format!("{}::{}", table.module_name[m], r.name);
                }
                None => {}
            }
        }
    }
    keep
}

fn set_defined_name(item: &mut Item, name: String) {
    match item {
        Item::Scene(s) => s.name.name = name,
        Item::State(s) => s.name.name = name,
        Item::Demo(d) => d.name.name = name,
        Item::Problem(p) => p.name.name = name,
        _ => {}
    }
}

/// Removes the used modules' world items that were not reached, keeping the
/// `uses` indices right.
fn drop_unreached(program: &mut Program, keep: &HashSet<(usize, usize)>) {
    let root = program.modules.len() - 1;
    for (m, module) in program.modules.iter_mut().enumerate() {
        if m == root {
            continue;
        }
        let items = std::mem::take(&mut module.ast.items);
        let mut new_index: HashMap<usize, usize> = HashMap::new();
        for (i, it) in items.into_iter().enumerate() {
            if !is_world(&it) || keep.contains(&(m, i)) {
                new_index.insert(i, module.ast.items.len());
                module.ast.items.push(it);
            }
        }
        for (i, _) in &mut module.uses {
            *i = new_index.get(i).copied().unwrap_or(*i);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::ir;
    use crate::resolve::Loader;
    use crate::{SourceMap, compile};

    /// The used file of these tests: a scene, a state, a demo and a problem.
    const BASE: &str = "module base;
object box: object;
fluent held(o: object);
action take(o: object) { add: held(o); }
scene desk { box at (0.0, 0.0, 0.05) size (0.1, 0.1, 0.1); }
state seen { box: (0.0, 0.0, 0.1, 0.1); }
demo shown { scene desk; action take(box); state seen; }
problem grab { goal: held(box); }
";

    struct Files;

    impl Loader for Files {
        fn load(&mut self, _from: &str, path: &str) -> Result<(String, String), String> {
            match path {
                "base.fab" => Ok((path.to_string(), BASE.to_string())),
                _ => Err(format!("{path}: no such file")),
            }
        }
    }

    fn domain(text: &str) -> ir::Domain {
        let mut sources = SourceMap::new();
        let root = sources.add("main.fab", text);
        let crate::Reported {
            value: d,
            diagnostics: diags,
        } = compile(&mut sources, root, &mut Files);
        assert!(diags.is_empty(), "{diags:#?}");
        d.unwrap_or_default()
    }

    fn names(d: &ir::Domain, of: impl Iterator<Item = ir::Symbol>) -> Vec<&str> {
        let mut v: Vec<&str> = of.map(|s| d.name(s)).collect();
        v.sort_unstable();
        v
    }

    #[test]
    fn a_file_may_define_a_problem_of_the_same_name_as_a_used_files() {
        let d = domain(
            "use \"base.fab\"::{desk};
scene near = desk with { box at (0.5, 0.0, 0.05); }
problem grab in near { goal: held(box); }
",
        );
        assert_eq!(names(&d, d.problems.iter().map(|p| p.name)), ["grab"]);
        assert_eq!(d.problems[0].scene.map(|s| d.name(s)), Some("near"));
        assert_eq!(names(&d, d.scenes.iter().map(|s| s.name)), ["desk", "near"]);
        assert!(d.demos.is_empty() && d.states.is_empty());
    }

    #[test]
    fn a_scene_variant_changes_only_what_it_gives() {
        let d = domain(
            "use \"base.fab\"::{desk};
scene near = desk with { box at (0.5, 0.0, 0.05) mass 0.2; }
",
        );
        let near = d.scenes.iter().find(|s| d.name(s.name) == "near");
        let p = near.map(|s| &s.placements[0]);
        assert_eq!(p.map(|p| p.position[0]), Some(0.5));
        assert_eq!(p.and_then(|p| p.size), Some([0.1, 0.1, 0.1]));
        assert_eq!(p.and_then(|p| p.mass), Some(0.2));
    }

    #[test]
    fn an_own_item_shadows_a_wholesale_import_and_the_used_demo_keeps_its_scene() {
        let d = domain(
            "use \"base.fab\";
scene desk { box at (0.5, 0.0, 0.05) size (0.1, 0.1, 0.1); }
",
        );
        assert_eq!(
            names(&d, d.scenes.iter().map(|s| s.name)),
            ["base::desk", "desk"]
        );
        assert_eq!(d.demos[0].scene.map(|s| d.name(s)), Some("base::desk"));
        assert_eq!(names(&d, d.problems.iter().map(|p| p.name)), ["grab"]);
    }

    #[test]
    fn an_alias_imports_nothing_plain_and_names_reach_through_it() {
        let d = domain(
            "use \"base.fab\" as b;
demo again { scene b::desk; action take(box); state b::seen; }
",
        );
        assert_eq!(names(&d, d.scenes.iter().map(|s| s.name)), ["base::desk"]);
        assert_eq!(names(&d, d.demos.iter().map(|s| s.name)), ["again"]);
        assert!(d.problems.is_empty());
    }
}
