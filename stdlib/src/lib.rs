//! faber's standard library: the sources of the `std::` modules, written in
//! faber and embedded here so that the folder holding them is the crate
//! that embeds them (no `include_str!` reaches outside a crate).
//!
//! - `geometry`: sides, ends and faces; `in_tube`, `in_tube_side`,
//!   `in_tube_end`, `touching`, `behind`, `in_front`, `left_of`, `right_of`;
//! - `tools`: the structural predicates the compiler derives from tool
//!   definitions;
//! - `gripper`: `pick_up`, `release`, `move_to` and their behaviours;
//! - `fit`: how a part sits on the object it acts on (`aligned`), for the
//!   domains that use it;
//! - `reach`: whether a tool reaches out of the container that holds the
//!   object it acts on (`reaches_out`), for the domains that use it;
//! - `lists`: list predicates in Edinburgh syntax, which the engine loads
//!   into every database (and the checker knows without a `use`).

/// `(module name, source)` of every module that `use std::NAME;` loads.
pub const MODULES: &[(&str, &str)] = &[
    ("geometry", include_str!("../geometry.fab")),
    ("tools", include_str!("../tools.fab")),
    ("gripper", include_str!("../gripper.fab")),
    ("fit", include_str!("../fit.fab")),
    ("reach", include_str!("../reach.fab")),
];

/// The source of `std::lists`, the engine's list library.
pub const LISTS: &str = include_str!("../lists.fab");

/// Every `.fab` file of the library as `(file name, source)`, `lists.fab`
/// included: what tests that walk shipped files compare against.
pub fn files() -> Vec<(String, &'static str)> {
    MODULES
        .iter()
        .map(|(n, s)| (format!("{n}.fab"), *s))
        .chain(std::iter::once(("lists.fab".to_string(), LISTS)))
        .collect()
}

#[cfg(test)]
mod tests {
    //! The embedded list matches the folder.

    #[test]
    fn every_fab_file_of_the_folder_is_embedded() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut on_disk: Vec<String> = std::fs::read_dir(dir)
            .map(|rd| {
                rd.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n.ends_with(".fab"))
                    .collect()
            })
            .unwrap_or_default();
        on_disk.sort();
        let mut embedded: Vec<String> = super::files().into_iter().map(|(n, _)| n).collect();
        embedded.sort();
        assert_eq!(on_disk, embedded);
    }
}
