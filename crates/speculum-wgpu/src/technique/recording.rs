//! What a technique records with: the device, the caller's encoder, the
//! pipelines, the uploaded scene and the frame's pass blocks; and one
//! render pass recorded from them ([`Recording::one_pass`]).

use crate::draw::gpu_scene::GpuScene;
use crate::draw::pipeline::PipelineCache;
use crate::draw::recorder::{PassInputs, PassTarget, Recorder};
use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::gpu::profiler::GpuProfiler;
use crate::gpu::uniform_array::UniformArray;

/// What a technique records with.
pub(crate) struct Recording<'a> {
    pub(crate) ctx: &'a GpuContext,
    pub(crate) encoder: &'a mut wgpu::CommandEncoder,
    pub(crate) pipelines: &'a mut PipelineCache,
    pub(crate) scene: &'a GpuScene,
    /// The frame's pass blocks, one per plan pass as the technique draws
    /// them (then the virtual-vertex blocks).
    pub(crate) uniforms: &'a UniformArray,
    pub(crate) bind_group: &'a wgpu::BindGroup,
    /// A multiview frame: the left eye's block count
    /// ([`PassInputs::right_eye_blocks`]).
    pub(crate) right_eye_blocks: Option<usize>,
    pub(crate) samples: u32,
    pub(crate) profiler: Option<&'a mut GpuProfiler>,
}

impl Recording<'_> {
    /// Records `draw` in one render pass into `target`, timed as `label`
    /// when profiling. The pass is ended whatever `draw` returns.
    pub(crate) fn one_pass(
        &mut self,
        target: PassTarget<'_>,
        label: &str,
        draw: impl FnOnce(&mut Recorder<'_>) -> Result<(), GpuError>,
    ) -> Result<(), GpuError> {
        let timestamps = self
            .profiler
            .as_mut()
            .and_then(|p| p.timestamp_writes(label));
        let mut recorder = Recorder::begin(
            &mut *self.encoder,
            target,
            PassInputs {
                pipelines: &mut *self.pipelines,
                scene: self.scene,
                pass_uniforms: self.uniforms,
                pass_bind_group: self.bind_group,
                right_eye_blocks: self.right_eye_blocks,
            },
            timestamps,
        );
        let result = draw(&mut recorder);
        recorder.end();
        result
    }
}
