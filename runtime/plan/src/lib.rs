//! The STRIPS planner (work in progress).
