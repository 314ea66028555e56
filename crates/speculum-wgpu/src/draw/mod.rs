//! Draw primitives: meshes and their tessellation, the uniform blocks,
//! shading, the draw state and pipeline keys, the shaders, the pipeline
//! cache, the uploaded GPU scene and the recorder of draws. Built on
//! [`crate::gpu`]; knows nothing of plans or techniques.

pub mod blocks;
pub mod gpu_scene;
pub mod mesh;
pub mod pipeline;
pub mod recorder;
pub mod shaders;
pub mod shading;
pub mod state;
