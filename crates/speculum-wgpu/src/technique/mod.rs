//! The techniques: each records a frame's plan with the draw primitives.
//! `frame` (the frame and its queries) and `draws` (the draws they share)
//! come first; no technique imports the orchestration above it
//! ([`crate::frame`]).

pub mod background;
pub mod clip_planes;
pub mod draws;
pub mod frame;
pub mod stencil;
pub mod stencil_first;
pub mod texture;
pub mod virtual_vertex;
