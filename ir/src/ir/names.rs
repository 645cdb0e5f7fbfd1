//! Names and indices: interned [`Symbol`]s, the [`Interner`] that owns them, and the
//! typed indices into a [`Domain`](super::Domain)'s tables.

use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// An interned name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Symbol(pub u32);

/// A fast, non-cryptographic hash for the symbol table (FNV-1a over the
/// name's bytes): names come from source text, not from an adversary that a
/// hash-flooding defence would matter against.
#[derive(Default, Clone, Copy)]
pub struct NameHasher(u64);

impl std::hash::Hasher for NameHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        let mut h = if self.0 == 0 {
            0xcbf2_9ce4_8422_2325
        } else {
            self.0
        };
        for b in bytes {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        self.0 = h;
    }
}

type NameMap = HashMap<String, Symbol, std::hash::BuildHasherDefault<NameHasher>>;

/// The symbol table: each distinct name once.
///
/// Only the names are serialised; the name index is rebuilt when a table is
/// read back (its `Deserialize` goes through [`Interner::from_names`]), so
/// the index is always complete.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(from = "InternerNames", into = "InternerNames")]
pub struct Interner {
    names: Vec<String>,
    index: NameMap,
}

/// The serialised form of an [`Interner`]: its names in symbol order.
#[derive(Serialize, Deserialize)]
struct InternerNames {
    names: Vec<String>,
}

impl From<InternerNames> for Interner {
    fn from(n: InternerNames) -> Interner {
        Interner::from_names(n.names)
    }
}

impl From<Interner> for InternerNames {
    fn from(i: Interner) -> InternerNames {
        InternerNames { names: i.names }
    }
}

impl Interner {
    /// A table of these names, symbol `i` being `names[i]` (a repeated name
    /// keeps its first symbol in the index).
    pub fn from_names(names: Vec<String>) -> Interner {
        let mut index = NameMap::default();
        for (i, n) in names.iter().enumerate() {
            index.entry(n.clone()).or_insert(Symbol(i as u32));
        }
        Interner { names, index }
    }

    /// Interns a name.
    pub fn intern(&mut self, name: &str) -> Symbol {
        if let Some(&s) = self.index.get(name) {
            return s;
        }
        let s = Symbol(self.names.len() as u32);
        self.names.push(name.to_string());
        self.index.insert(name.to_string(), s);
        s
    }

    /// Looks a name up without interning it.
    pub fn get(&self, name: &str) -> Option<Symbol> {
        self.index.get(name).copied()
    }

    /// The name behind a symbol of this table, or `None` for a symbol this
    /// table did not hand out (a symbol of another table).
    pub fn try_name(&self, s: Symbol) -> Option<&str> {
        self.names.get(s.0 as usize).map(String::as_str)
    }

    /// The name behind a symbol of this table. A symbol from another table
    /// is a bug of the caller: debug builds panic, release builds answer
    /// `"?"`. Where symbols cross a boundary, check with [`Interner::try_name`].
    pub fn name(&self, s: Symbol) -> &str {
        debug_assert!(
            (s.0 as usize) < self.names.len(),
            "symbol {} is not from this table of {} names",
            s.0,
            self.names.len()
        );
        self.try_name(s).unwrap_or("?")
    }

    /// Number of symbols.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
}

/// Index into [`Domain::sorts`](super::Domain::sorts).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct SortId(pub u32);

/// Index into [`Domain::predicates`](super::Domain::predicates).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct PredId(pub u32);

/// Index into [`Domain::objects`](super::Domain::objects).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ObjectId(pub u32);
