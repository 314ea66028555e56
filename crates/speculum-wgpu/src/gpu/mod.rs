//! The device layer: the context and what it can do, texture formats and
//! the depth order, render targets and readback, uniform arrays, the
//! profiler, and the count of GPU objects created. Nothing here knows
//! about scenes, meshes or techniques.

pub mod context;
pub mod created;
pub mod formats;
pub(crate) mod occlusion;
pub mod profiler;
pub mod target;
pub mod uniform_array;
