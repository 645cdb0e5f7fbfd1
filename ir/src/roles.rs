//! What each object of a scene is to a trial: the one classification that
//! the simulator, the camera, perception, the scenario and the commands
//! share (before, each classified the scene's placements its own way).
//!
//! A placement's role follows from its shape, its size and the domain's
//! tool definitions, never from its name:
//! - the **table** is the largest box whose top is at or below z = 0;
//! - a **tube** is a [`Shape::Tube`] (two walls and an open channel): the
//!   container a target object is got out of;
//! - a **tool** is a [`Shape::Tool`] (or a box that names a tool): the
//!   robot grasps it; its parts are the tool definition's;
//! - a **cube** is a box of a size whose top is above the table: an object
//!   on the table (the target of a trial when it has a mass and is the
//!   object of the task);
//! - anything else (a box at or below the table's top that is not the
//!   table) is **other**.

use crate::ir::{Domain, Placement, Scene, Shape};

/// What a scene placement is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// The table: the largest box whose top is at or below z = 0.
    Table,
    /// A tube (a [`Shape::Tube`]): a container with an open channel.
    Tube,
    /// A box on the table.
    Cube,
    /// A tool.
    Tool,
    /// Anything else.
    Other,
}

/// The height of a placement's top face, when it has a size.
fn top(p: &Placement) -> Option<f64> {
    p.size.map(|s| p.position[2] + s[2] / 2.0)
}

/// The role of each placement of `scene`, in the placements' order.
pub fn roles(domain: &Domain, scene: &Scene) -> Vec<Role> {
    let table = scene
        .placements
        .iter()
        .enumerate()
        .filter(|(_, p)| p.shape == Shape::Box && top(p).is_some_and(|t| t <= 1e-3))
        .max_by(|(_, a), (_, b)| {
            let area = |p: &Placement| p.size.map_or(0.0, |s| s[0] * s[1]);
            area(a).total_cmp(&area(b))
        })
        .map(|(i, _)| i);
    scene
        .placements
        .iter()
        .enumerate()
        .map(|(i, p)| match p.shape {
            _ if Some(i) == table => Role::Table,
            Shape::Tube { .. } => Role::Tube,
            Shape::Tool => Role::Tool,
            Shape::Box if domain.tools.iter().any(|t| t.name == p.object) => Role::Tool,
            Shape::Box if p.size.is_some() && top(p).is_some_and(|t| t > 1e-3) => Role::Cube,
            Shape::Box => Role::Other,
        })
        .collect()
}

/// The objects of `scene` with `role`, in the placements' order.
pub fn with_role(domain: &Domain, scene: &Scene, role: Role) -> Vec<crate::ir::Symbol> {
    scene
        .placements
        .iter()
        .zip(roles(domain, scene))
        .filter(|(_, r)| *r == role)
        .map(|(p, _)| p.object)
        .collect()
}
