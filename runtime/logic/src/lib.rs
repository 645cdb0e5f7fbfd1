//! The Horn-clause engine (work in progress).
