//! Arrays of uniform blocks in one buffer, each block at an aligned offset,
//! bound one block at a time (or one per binding) with a dynamic offset.
//!
//! ```text
//! offset(i) = i * stride,   stride = round_up(size_of block, min_uniform_buffer_offset_alignment)
//! capacity  the blocks the buffer holds; UniformArray::write grows it (a new buffer) only
//!           when more blocks are written than it holds, else writes in place
//! ```

use crate::error::GpuError;
use crate::gpu::context::GpuContext;

/// `value` rounded up to a multiple of `alignment` (a power of two, as wgpu
/// guarantees for its alignments).
pub(crate) fn align_up(value: u64, alignment: u64) -> u64 {
    value.div_ceil(alignment) * alignment
}

/// An array of uniform blocks in one buffer, each at an aligned offset.
#[derive(Debug)]
pub struct UniformArray {
    buffer: wgpu::Buffer,
    label: &'static str,
    stride: u64,
    count: usize,
    capacity: usize,
    block_size: u64,
}

impl UniformArray {
    /// Uploads `blocks`, one per stride.
    pub fn new<T: bytemuck::Pod>(
        ctx: &GpuContext,
        label: &'static str,
        blocks: &[T],
    ) -> Result<UniformArray, GpuError> {
        let block_size = core::mem::size_of::<T>() as u64;
        let stride = align_up(
            block_size,
            u64::from(ctx.capabilities().uniform_offset_alignment.max(1)),
        );
        // A buffer of at least one stride, so an empty array still binds.
        let capacity = blocks.len().max(1);
        let buffer = Self::buffer(ctx, label, stride * capacity as u64)?;
        let mut array = UniformArray {
            buffer,
            label,
            stride,
            count: 0,
            capacity,
            block_size,
        };
        array.write(ctx, blocks)?;
        Ok(array)
    }

    fn buffer(ctx: &GpuContext, label: &'static str, size: u64) -> Result<wgpu::Buffer, GpuError> {
        ctx.scoped("create uniform buffer", |_| {
            ctx.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        })
    }

    /// Replaces the blocks by `blocks` (of the block type this array was
    /// made with): written in place when they fit, else into a new buffer
    /// of twice the blocks' number. Returns `true` when the buffer is new:
    /// bind groups made by `UniformArray::bind_group` must then be made
    /// again.
    ///
    /// # Errors
    ///
    /// [`GpuError::InvalidInput`] for blocks of another size, and wgpu
    /// errors of the new buffer.
    pub fn write<T: bytemuck::Pod>(
        &mut self,
        ctx: &GpuContext,
        blocks: &[T],
    ) -> Result<bool, GpuError> {
        if core::mem::size_of::<T>() as u64 != self.block_size {
            return Err(GpuError::InvalidInput {
                what: self.label.into(),
                reason: format!(
                    "blocks of {} bytes written to an array of {}-byte blocks",
                    core::mem::size_of::<T>(),
                    self.block_size
                ),
            });
        }
        let grown = blocks.len() > self.capacity;
        if grown {
            self.capacity = 2 * blocks.len();
            self.buffer = Self::buffer(ctx, self.label, self.stride * self.capacity as u64)?;
        }
        self.count = blocks.len();
        if !blocks.is_empty() {
            let mut bytes = vec![0u8; (self.stride * blocks.len() as u64) as usize];
            for (i, block) in blocks.iter().enumerate() {
                let at = i * self.stride as usize;
                bytes[at..at + self.block_size as usize].copy_from_slice(bytemuck::bytes_of(block));
            }
            ctx.queue().write_buffer(&self.buffer, 0, &bytes);
        }
        Ok(grown)
    }

    /// Number of blocks.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there are no blocks.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The dynamic offset of block `index`, or `None` past the end.
    pub fn offset(&self, index: usize) -> Option<u32> {
        (index < self.count)
            .then(|| u32::try_from(index as u64 * self.stride).ok())
            .flatten()
    }

    /// A bind group exposing one block at a time (dynamic offset).
    pub(crate) fn bind_group(
        &self,
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        label: &'static str,
    ) -> wgpu::BindGroup {
        self.bind_group_of(ctx, layout, label, 1)
    }

    /// A bind group exposing one block at each of `bindings` bindings
    /// (0, 1, ...), each with its own dynamic offset: a multiview pass
    /// binds each eye's block of one pass (`Layouts::pass_multiview`).
    pub(crate) fn bind_group_of(
        &self,
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        label: &'static str,
        bindings: u32,
    ) -> wgpu::BindGroup {
        let entries: Vec<_> = (0..bindings)
            .map(|binding| wgpu::BindGroupEntry {
                binding,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &self.buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(self.block_size),
                }),
            })
            .collect();
        ctx.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout,
            entries: &entries,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn align_up_rounds_to_the_next_multiple() {
        assert_eq!(align_up(176, 256), 256);
        assert_eq!(align_up(256, 256), 256);
        assert_eq!(align_up(257, 256), 512);
        assert_eq!(align_up(0, 256), 0);
    }
}
