//! The simulator's integration tests (`tests/`: physics through the whole
//! robot, perception over noisy views, the arm's kinematics) and its
//! benches (`benches/`: whole trials and bare stepping, perception), in a
//! crate of their own. They compile the shipped domains, which needs the
//! compiler; kept here, faber-sim's own dependency tree, dev-dependencies
//! included, holds no compiler and no parser (`cargo tree -p faber-sim`).
//! The crate has no code of its own.
