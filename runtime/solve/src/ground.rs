//! Ground spatial literals from a clause body: substitute the bindings of
//! its variables (by their source names) and keep the positive spatial
//! atoms, the ones the solver turns into constraints. Structural and
//! negated literals are the logic engine's business, not geometry's.

use faber_ir::ir::{Clause, Domain, PredKind, Term};

/// The ground spatial atoms of `clause`'s body with its variables bound by
/// name (`("Handle", "hook_n3_handle")`), in body order. A literal with a
/// variable left unbound, or a binding to a name the domain does not know,
/// is left out.
pub fn spatial_literals(domain: &Domain, clause: &Clause, bindings: &[(&str, &str)]) -> Vec<Term> {
    clause
        .body
        .iter()
        .flat_map(|g| conjuncts(domain, g))
        .filter(|a| is_spatial(domain, a))
        .filter_map(|a| substitute(domain, clause, a, bindings))
        .collect()
}

/// The conjuncts of a clause body, `','/2` flattened, in order; other
/// control constructs (`\+`, `;`, `->`) are not conjuncts of atoms and are
/// left out.
pub fn conjuncts<'a>(domain: &Domain, body: &'a Term) -> Vec<&'a Term> {
    let mut out = vec![];
    push_conjuncts(domain, body, &mut out);
    out
}

fn push_conjuncts<'a>(domain: &Domain, body: &'a Term, out: &mut Vec<&'a Term>) {
    match body {
        Term::Compound(f, args) if domain.name(*f) == "," && args.len() == 2 => {
            push_conjuncts(domain, &args[0], out);
            push_conjuncts(domain, &args[1], out);
        }
        Term::Compound(f, _) if matches!(domain.name(*f), "\\+" | ";" | "->") => {}
        t => out.push(t),
    }
}

/// True when the atom's predicate is declared `spatial`.
fn is_spatial(domain: &Domain, atom: &Term) -> bool {
    let Some((f, arity)) = atom.key() else {
        return false;
    };
    domain
        .predicate(domain.name(f), arity)
        .is_some_and(|p| domain.pred(p).kind == PredKind::Spatial)
}

/// The atom with its variables replaced by the bound objects' atoms.
fn substitute(
    domain: &Domain,
    clause: &Clause,
    atom: &Term,
    bindings: &[(&str, &str)],
) -> Option<Term> {
    match atom {
        Term::Var(v) => {
            let name = domain.name(*clause.var_names.get(*v as usize)?);
            let (_, object) = bindings.iter().find(|(n, _)| *n == name)?;
            Some(Term::Atom(domain.symbols.get(object)?))
        }
        Term::Compound(f, args) => {
            let args = args
                .iter()
                .map(|a| substitute(domain, clause, a, bindings))
                .collect::<Option<Vec<_>>>()?;
            Some(Term::Compound(*f, args))
        }
        t => Some(t.clone()),
    }
}
