//! From a scene to what the GPU draws, once per scene (and again only when
//! the camera changes a tessellation): the drawables with their bounds,
//! their layout in the uploaded scene, the ray-cast scene buffer and its
//! hierarchies, and the virtual-vertex method's scope and refinement.
//! Built on [`crate::draw`].

pub mod bounds;
pub mod drawables;
pub mod layout;
pub mod raycast;
pub mod virtual_vertex;
