//! The techniques: each prepares its inputs (checks, blocks, stencil bases,
//! clip planes) and records a plan with the draw primitives. `drawing`
//! (the plan and what it is drawn from, with the questions every technique
//! asks of it), `recording` (what it records with: encoder, pipelines,
//! pass blocks) and `draws` (the draws they share) come first; no technique
//! imports the orchestration above it (`crate::frame`).

pub mod background;
pub mod clip_planes;
pub mod drawing;
pub mod draws;
pub mod glossy;
pub mod pyramid;
pub mod recording;
pub mod stencil;
pub mod stencil_first;
pub mod texture;
pub mod virtual_vertex;
