//! Read PDDL ([`model`](super::model)) → faber's untyped [`ast::Module`].
