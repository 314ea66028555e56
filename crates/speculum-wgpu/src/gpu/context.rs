//! The GPU context: instance, adapter, device and queue, created headless
//! or for a window ([`GpuContext::for_window`]).
//!
//! ```text
//! backend choice      Backend::Vulkan | Backend::Gl | Backend::Auto (primary native API, then GL)
//!                     WGPU_BACKEND=vulkan|vk|gl|gles|opengl|auto overrides the default
//! optional features   CLIP_DISTANCES, TIMESTAMP_QUERY, DEPTH32FLOAT_STENCIL8, MULTIVIEW: requested
//!                     when the adapter has them (MULTIVIEW by MultiviewRequest: not on lavapipe
//!                     by default)
//! errors              no adapter / no device / wgpu validation errors are GpuError values;
//!                     nothing panics
//! ```
//!
//! A context can also wrap a device that the caller already has
//! ([`GpuContext::from_existing`]), so an engine can render mirrors with its
//! own device.

use std::sync::{Arc, Mutex};

use crate::error::GpuError;
use crate::gpu::created::{Counter, Created, Kind};
use crate::gpu::formats::{COLOR_FORMAT, depth_stencil_format};

/// Which graphics API to run on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Backend {
    /// The platform's primary API (Vulkan, Metal or DX12), falling back to GL.
    #[default]
    Auto,
    /// Vulkan only (Mesa's lavapipe works without a GPU).
    Vulkan,
    /// OpenGL / GLES through EGL only (Mesa's llvmpipe works without a GPU).
    Gl,
}

impl Backend {
    /// The environment variable read by [`Backend::from_env`].
    pub const ENV_VAR: &'static str = "WGPU_BACKEND";

    /// Parses a backend name: `vulkan`/`vk`, `gl`/`gles`/`opengl`, or
    /// `auto` (also the empty string). Case and surrounding spaces are
    /// ignored.
    ///
    /// ```
    /// use speculum_wgpu::Backend;
    /// assert_eq!(Backend::parse("Vulkan").unwrap(), Backend::Vulkan);
    /// assert_eq!(Backend::parse(" gl ").unwrap(), Backend::Gl);
    /// assert!(Backend::parse("dx9").is_err());
    /// ```
    pub fn parse(name: &str) -> Result<Backend, GpuError> {
        match name.trim().to_ascii_lowercase().as_str() {
            "" | "auto" => Ok(Backend::Auto),
            "vulkan" | "vk" => Ok(Backend::Vulkan),
            "gl" | "gles" | "opengl" => Ok(Backend::Gl),
            _ => Err(GpuError::UnknownBackend {
                value: name.to_owned(),
            }),
        }
    }

    /// The backend named by `WGPU_BACKEND`, or [`Backend::Auto`] when it is
    /// unset.
    pub fn from_env() -> Result<Backend, GpuError> {
        match std::env::var(Self::ENV_VAR) {
            Ok(value) => Backend::parse(&value),
            Err(std::env::VarError::NotPresent) => Ok(Backend::Auto),
            Err(std::env::VarError::NotUnicode(v)) => Err(GpuError::UnknownBackend {
                value: v.to_string_lossy().into_owned(),
            }),
        }
    }

    /// The name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Auto => "auto",
            Backend::Vulkan => "vulkan",
            Backend::Gl => "gl",
        }
    }

    /// The wgpu backend sets to try, in order.
    fn attempts(self) -> &'static [wgpu::Backends] {
        const AUTO: [wgpu::Backends; 2] = [wgpu::Backends::PRIMARY, wgpu::Backends::GL];
        const VULKAN: [wgpu::Backends; 1] = [wgpu::Backends::VULKAN];
        const GL: [wgpu::Backends; 1] = [wgpu::Backends::GL];
        match self {
            Backend::Auto => &AUTO,
            Backend::Vulkan => &VULKAN,
            Backend::Gl => &GL,
        }
    }
}

/// How to create a [`GpuContext`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ContextOptions {
    /// Which API to use.
    pub backend: Backend,
    /// Request `Features::CLIP_DISTANCES` when the adapter has it.
    pub clip_distances: bool,
    /// Request `Features::TIMESTAMP_QUERY` when the adapter has it.
    pub timestamps: bool,
    /// When to request `Features::MULTIVIEW` (see [`MultiviewRequest`]).
    pub multiview: MultiviewRequest,
}

/// When a context requests `Features::MULTIVIEW`, with which stereo frames
/// into a layered target are drawn in one render pass
/// ([`crate::StereoMode::Multiview`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MultiviewRequest {
    /// Where the adapter has it and its driver draws it as two render
    /// passes would: not on lavapipe (Mesa's Vulkan software driver; seen
    /// with Mesa 22.3.6), whose second view loses every triangle its
    /// clipper cuts (they are drawn into the first layer), so a multiview
    /// frame there differs from the per-eye frame wherever a triangle
    /// crosses the edge of the view volume.
    #[default]
    Auto,
    /// Wherever the adapter has it, lavapipe included: for tests of
    /// multiview on lavapipe, with scenes whose triangles need no
    /// clipping.
    Always,
    /// Never: stereo frames are drawn per eye.
    Never,
}

impl Default for ContextOptions {
    fn default() -> Self {
        ContextOptions {
            backend: Backend::Auto,
            clip_distances: true,
            timestamps: true,
            multiview: MultiviewRequest::Auto,
        }
    }
}

impl ContextOptions {
    /// The defaults, with the backend taken from `WGPU_BACKEND`.
    pub fn from_env() -> Result<ContextOptions, GpuError> {
        Ok(ContextOptions {
            backend: Backend::from_env()?,
            ..ContextOptions::default()
        })
    }
}

/// What the device can do, as far as this crate cares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capabilities {
    /// `Features::CLIP_DISTANCES` is enabled: passes can clip by a world
    /// plane in the vertex shader instead of an oblique near plane.
    pub clip_distances: bool,
    /// `Features::TIMESTAMP_QUERY` is enabled: [`crate::low_level::GpuProfiler`] works.
    pub timestamps: bool,
    /// 4x multisampling of [`COLOR_FORMAT`] and [`crate::low_level::DEPTH_STENCIL_FORMAT`].
    pub msaa4: bool,
    /// `Features::DEPTH32FLOAT_STENCIL8` is enabled: targets use a float
    /// depth buffer with reversed Z (near -> 1), whose relative precision
    /// is about the same at any distance, so very small `near` or very
    /// distant objects still sort right. Without it, `Depth24PlusStencil8`
    /// with standard depth.
    pub float_depth: bool,
    /// Sample-rate shading (`DownlevelFlags::MULTISAMPLED_SHADING`): with
    /// 4x multisampling, ray-cast sphere mirrors and water run their
    /// fragment shader per sample, so their outlines are anti-aliased.
    /// Known only with an adapter; `false` without one.
    pub sample_shading: bool,
    /// `Features::MULTIVIEW` is enabled (requested where the adapter
    /// offers it, as [`ContextOptions::multiview`] says): one render pass
    /// draws both layers of a stereo frame's layered target
    /// ([`crate::StereoMode::Multiview`]).
    pub multiview: bool,
    /// Largest 2D texture side.
    pub max_texture_side: u32,
    /// Alignment of dynamic uniform-buffer offsets.
    pub uniform_offset_alignment: u32,
}

impl Capabilities {
    /// The depth-stencil format of this device's targets:
    /// `Depth32FloatStencil8` with [`float_depth`](Self::float_depth), else
    /// [`crate::low_level::DEPTH_STENCIL_FORMAT`].
    pub fn depth_stencil_format(&self) -> wgpu::TextureFormat {
        depth_stencil_format(self.float_depth)
    }

    fn of_device(device: &wgpu::Device, adapter: Option<&wgpu::Adapter>) -> Capabilities {
        let features = device.features();
        let limits = device.limits();
        let float_depth = features.contains(wgpu::Features::DEPTH32FLOAT_STENCIL8);
        let depth_format = depth_stencil_format(float_depth);
        // Without an adapter to ask, 4x is assumed: WebGPU guarantees it for
        // rgba8unorm and both depth-stencil formats.
        let msaa4 = adapter.is_none_or(|a| {
            [COLOR_FORMAT, depth_format].iter().all(|&format| {
                a.get_texture_format_features(format)
                    .flags
                    .sample_count_supported(4)
            })
        });
        Capabilities {
            clip_distances: features.contains(wgpu::Features::CLIP_DISTANCES),
            timestamps: features.contains(wgpu::Features::TIMESTAMP_QUERY),
            msaa4,
            float_depth,
            sample_shading: adapter.is_some_and(|a| {
                a.get_downlevel_capabilities()
                    .flags
                    .contains(wgpu::DownlevelFlags::MULTISAMPLED_SHADING)
            }),
            multiview: features.contains(wgpu::Features::MULTIVIEW),
            max_texture_side: limits.max_texture_dimension_2d,
            uniform_offset_alignment: limits.min_uniform_buffer_offset_alignment,
        }
    }
}

/// Whether a context asked for with `request` requests
/// `Features::MULTIVIEW` of the adapter described by `info` (see
/// [`MultiviewRequest::Auto`]).
fn wants_multiview(request: MultiviewRequest, info: &wgpu::AdapterInfo) -> bool {
    let lavapipe = info.backend == wgpu::Backend::Vulkan && info.driver.contains("llvmpipe");
    match request {
        MultiviewRequest::Auto => !lavapipe,
        MultiviewRequest::Always => true,
        MultiviewRequest::Never => false,
    }
}

/// The instance descriptor for `backends`, with wgpu's debug flags and
/// backend options from the environment.
fn instance_descriptor(
    backends: wgpu::Backends,
    mut desc: wgpu::InstanceDescriptor,
) -> wgpu::InstanceDescriptor {
    desc.backends = backends;
    desc.flags = wgpu::InstanceFlags::from_build_config().with_env();
    desc.backend_options = wgpu::BackendOptions::from_env_or_default();
    desc
}

/// The adapter this crate asks for: high performance, no fallback, able to
/// present to `surface` when given.
fn adapter_request<'a>(
    surface: Option<&'a wgpu::Surface<'a>>,
) -> wgpu::RequestAdapterOptions<'a, 'a> {
    wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: surface,
        apply_limit_buckets: false,
    }
}

/// A context that presents to a window ([`GpuContext::for_window`]), with
/// what a window needs besides: the instance (to make the surface again
/// when it is lost) and the adapter (the surface's capabilities).
#[derive(Debug)]
pub struct WindowContext {
    /// The device and queue.
    pub ctx: GpuContext,
    /// The instance the surface was made by.
    pub instance: wgpu::Instance,
    /// The adapter of the device.
    pub adapter: wgpu::Adapter,
    /// The window's surface, not yet configured.
    pub surface: wgpu::Surface<'static>,
}

/// A device and queue, with what they can do.
///
/// Cloning is cheap (wgpu handles are reference counted).
#[derive(Debug, Clone)]
pub struct GpuContext {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter_info: Option<wgpu::AdapterInfo>,
    capabilities: Capabilities,
    /// Errors that reached the device's uncaptured-error handler (only for
    /// devices this crate created; [`GpuContext::scoped`] drains it).
    uncaptured: Arc<Mutex<Vec<String>>>,
    /// The objects this crate created on the device; also what tells this
    /// context (and its clones) from others.
    created: Arc<Counter>,
}

impl GpuContext {
    /// Creates a headless context, blocking until the device is ready.
    pub fn new(options: &ContextOptions) -> Result<GpuContext, GpuError> {
        pollster::block_on(Self::new_async(options))
    }

    /// Creates a headless context with [`ContextOptions::from_env`].
    pub fn from_env() -> Result<GpuContext, GpuError> {
        Self::new(&ContextOptions::from_env()?)
    }

    /// Creates a headless context.
    pub async fn new_async(options: &ContextOptions) -> Result<GpuContext, GpuError> {
        let mut failures = Vec::new();
        for &backends in options.backend.attempts() {
            let instance = wgpu::Instance::new(instance_descriptor(
                backends,
                wgpu::InstanceDescriptor::new_without_display_handle(),
            ));
            match instance.request_adapter(&adapter_request(None)).await {
                Ok(adapter) => return Self::open(&adapter, options).await,
                Err(e) => failures.push(format!("{backends:?}: {e}")),
            }
        }
        Err(GpuError::NoAdapter {
            backend: options.backend.name().to_owned(),
            details: failures.join("; "),
        })
    }

    /// Creates a context that presents to a window: for each backend the
    /// options allow (as [`GpuContext::new`] tries them), an instance with
    /// the window's display, a surface of `window`, and an adapter that can
    /// present to it. Returns the context with the instance, adapter and
    /// surface (not yet configured) it was made from, blocking until the
    /// device is ready.
    ///
    /// # Errors
    ///
    /// [`GpuError::NoAdapter`] naming each backend tried and why (no
    /// surface, or no adapter compatible with it), and the device errors
    /// of [`GpuContext::new`].
    pub fn for_window<W>(options: &ContextOptions, window: W) -> Result<WindowContext, GpuError>
    where
        W: wgpu::WindowHandle + wgpu::wgt::WgpuHasDisplayHandle + Clone + 'static,
    {
        let mut failures = Vec::new();
        for &backends in options.backend.attempts() {
            let instance = wgpu::Instance::new(instance_descriptor(
                backends,
                wgpu::InstanceDescriptor::new_with_display_handle(Box::new(window.clone())),
            ));
            let surface = match instance.create_surface(window.clone()) {
                Ok(surface) => surface,
                Err(e) => {
                    failures.push(format!("{backends:?}: no surface: {e}"));
                    continue;
                }
            };
            match pollster::block_on(instance.request_adapter(&adapter_request(Some(&surface)))) {
                Ok(adapter) => {
                    let ctx = pollster::block_on(Self::open(&adapter, options))?;
                    return Ok(WindowContext {
                        ctx,
                        instance,
                        adapter,
                        surface,
                    });
                }
                Err(e) => failures.push(format!("{backends:?}: {e}")),
            }
        }
        Err(GpuError::NoAdapter {
            backend: options.backend.name().to_owned(),
            details: failures.join("; "),
        })
    }

    /// The device of `adapter` with the features the options ask for and
    /// the adapter has, wgpu's uncaptured errors recorded.
    async fn open(
        adapter: &wgpu::Adapter,
        options: &ContextOptions,
    ) -> Result<GpuContext, GpuError> {
        let available = adapter.features();
        let mut wanted = wgpu::Features::empty();
        if options.clip_distances {
            wanted |= wgpu::Features::CLIP_DISTANCES;
        }
        if options.timestamps {
            wanted |= wgpu::Features::TIMESTAMP_QUERY;
        }
        wanted |= wgpu::Features::DEPTH32FLOAT_STENCIL8;
        if wants_multiview(options.multiview, &adapter.get_info()) {
            wanted |= wgpu::Features::MULTIVIEW;
        }
        let required_features = wanted & available;
        let device_desc = wgpu::DeviceDescriptor {
            label: Some("speculum device"),
            required_features,
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        };
        let (device, queue) =
            adapter
                .request_device(&device_desc)
                .await
                .map_err(|e| GpuError::RequestDevice {
                    details: e.to_string(),
                })?;

        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&uncaptured);
        // wgpu's default handler panics; this one records the error so that
        // the next `scoped` call returns it.
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            if let Ok(mut list) = sink.lock() {
                list.push(error.to_string());
            }
        }));

        Ok(GpuContext {
            capabilities: Capabilities::of_device(&device, Some(adapter)),
            adapter_info: Some(adapter.get_info()),
            device,
            queue,
            uncaptured,
            created: Arc::default(),
        })
    }

    /// Wraps a device the caller already has.
    ///
    /// The crate uses whatever of `CLIP_DISTANCES`, `TIMESTAMP_QUERY`,
    /// `DEPTH32FLOAT_STENCIL8` and `MULTIVIEW` the device was created with. With `adapter`, 4x multisampling is checked
    /// against the adapter's format features; without, it is assumed, as
    /// WebGPU guarantees 4x for `rgba8unorm` and `depth24plus-stencil8`.
    /// The device's uncaptured-error handler is left alone; errors of this
    /// crate's operations are caught with error scopes.
    pub fn from_existing(
        device: wgpu::Device,
        queue: wgpu::Queue,
        adapter: Option<&wgpu::Adapter>,
    ) -> GpuContext {
        GpuContext {
            capabilities: Capabilities::of_device(&device, adapter),
            adapter_info: adapter.map(wgpu::Adapter::get_info),
            device,
            queue,
            uncaptured: Arc::new(Mutex::new(Vec::new())),
            created: Arc::default(),
        }
    }

    /// The device.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The adapter's description, when known.
    pub fn adapter_info(&self) -> Option<&wgpu::AdapterInfo> {
        self.adapter_info.as_ref()
    }

    /// One line naming the adapter and its API, for logs and reports.
    pub fn describe(&self) -> String {
        match &self.adapter_info {
            Some(info) => format!(
                "{} ({:?}, {}, driver {} {})",
                info.name,
                info.backend,
                info.device_type_name(),
                info.driver,
                info.driver_info
            ),
            None => "caller-provided device".to_owned(),
        }
    }

    /// What the device can do.
    pub fn capabilities(&self) -> Capabilities {
        self.capabilities
    }

    /// Runs `f` inside wgpu error scopes and returns the first error that
    /// wgpu reported for it (validation, out of memory or internal), or one
    /// that reached the uncaptured-error handler meanwhile.
    pub fn scoped<T>(
        &self,
        operation: &'static str,
        f: impl FnOnce(&wgpu::Device) -> T,
    ) -> Result<T, GpuError> {
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let internal = self.device.push_error_scope(wgpu::ErrorFilter::Internal);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f(&self.device);
        let errors = [
            pollster::block_on(validation.pop()),
            pollster::block_on(internal.pop()),
            pollster::block_on(oom.pop()),
        ];
        if let Some(error) = errors.into_iter().flatten().next() {
            return Err(GpuError::Wgpu {
                operation,
                details: error.to_string(),
            });
        }
        self.take_uncaptured(operation)?;
        Ok(value)
    }

    /// How many GPU objects of each kind this crate has created on this
    /// context so far (all its clones together): compare two snapshots
    /// with [`Created::since`].
    pub fn created(&self) -> Created {
        self.created.snapshot()
    }

    /// Whether `other` is this context or one of its clones. (wgpu's
    /// device handles of two instances can compare equal, so the context
    /// carries its own identity: a device wrapped twice with
    /// [`GpuContext::from_existing`] gives two contexts that are not the
    /// same; share clones of one instead.)
    pub fn same_device(&self, other: &GpuContext) -> bool {
        Arc::ptr_eq(&self.created, &other.created)
    }

    /// Creates a buffer (counted).
    pub(crate) fn create_buffer(&self, desc: &wgpu::BufferDescriptor<'_>) -> wgpu::Buffer {
        self.created.note(Kind::Buffer);
        self.device.create_buffer(desc)
    }

    /// Creates a texture (counted).
    pub(crate) fn create_texture(&self, desc: &wgpu::TextureDescriptor<'_>) -> wgpu::Texture {
        self.created.note(Kind::Texture);
        self.device.create_texture(desc)
    }

    /// Creates a view of `texture` (counted).
    pub(crate) fn create_texture_view(
        &self,
        texture: &wgpu::Texture,
        desc: &wgpu::TextureViewDescriptor<'_>,
    ) -> wgpu::TextureView {
        self.created.note(Kind::TextureView);
        texture.create_view(desc)
    }

    /// Creates a bind group (counted).
    pub(crate) fn create_bind_group(
        &self,
        desc: &wgpu::BindGroupDescriptor<'_>,
    ) -> wgpu::BindGroup {
        self.created.note(Kind::BindGroup);
        self.device.create_bind_group(desc)
    }

    /// Creates a bind group layout (counted).
    pub(crate) fn create_bind_group_layout(
        &self,
        desc: &wgpu::BindGroupLayoutDescriptor<'_>,
    ) -> wgpu::BindGroupLayout {
        self.created.note(Kind::Layout);
        self.device.create_bind_group_layout(desc)
    }

    /// Creates a pipeline layout (counted).
    pub(crate) fn create_pipeline_layout(
        &self,
        desc: &wgpu::PipelineLayoutDescriptor<'_>,
    ) -> wgpu::PipelineLayout {
        self.created.note(Kind::Layout);
        self.device.create_pipeline_layout(desc)
    }

    /// Creates a render pipeline (counted).
    pub(crate) fn create_render_pipeline(
        &self,
        desc: &wgpu::RenderPipelineDescriptor<'_>,
    ) -> wgpu::RenderPipeline {
        self.created.note(Kind::Pipeline);
        self.device.create_render_pipeline(desc)
    }

    /// Creates a shader module (counted).
    pub(crate) fn create_shader_module(
        &self,
        desc: wgpu::ShaderModuleDescriptor<'_>,
    ) -> wgpu::ShaderModule {
        self.created.note(Kind::ShaderModule);
        self.device.create_shader_module(desc)
    }

    /// Creates a query set (counted).
    pub(crate) fn create_query_set(&self, desc: &wgpu::QuerySetDescriptor<'_>) -> wgpu::QuerySet {
        self.created.note(Kind::QuerySet);
        self.device.create_query_set(desc)
    }

    /// Blocks until all submitted work has finished.
    pub fn wait_idle(&self) -> Result<(), GpuError> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| GpuError::Readback {
                details: e.to_string(),
            })
    }

    fn take_uncaptured(&self, operation: &'static str) -> Result<(), GpuError> {
        let mut list = match self.uncaptured.lock() {
            Ok(list) => list,
            Err(poisoned) => poisoned.into_inner(),
        };
        if list.is_empty() {
            return Ok(());
        }
        let details = list.join("; ");
        list.clear();
        Err(GpuError::Wgpu { operation, details })
    }
}

trait DeviceTypeName {
    fn device_type_name(&self) -> &'static str;
}

impl DeviceTypeName for wgpu::AdapterInfo {
    fn device_type_name(&self) -> &'static str {
        match self.device_type {
            wgpu::DeviceType::Other => "other",
            wgpu::DeviceType::IntegratedGpu => "integrated GPU",
            wgpu::DeviceType::DiscreteGpu => "discrete GPU",
            wgpu::DeviceType::VirtualGpu => "virtual GPU",
            wgpu::DeviceType::Cpu => "CPU",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The creation counter is only as complete as the calls routed through
    /// it: no file of the crate but this one may call wgpu's create methods.
    #[test]
    fn every_gpu_object_is_created_through_the_counting_methods() {
        fn files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
            for entry in std::fs::read_dir(dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    files(&path, out);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    out.push(path);
                }
            }
        }
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut all = Vec::new();
        for dir in ["src", "examples"] {
            if root.join(dir).is_dir() {
                files(&root.join(dir), &mut all);
            }
        }
        assert!(all.len() > 20, "found only {} sources", all.len());
        let mut direct = vec![".create_view(".to_owned()];
        for call in [
            "create_buffer(",
            "create_texture(",
            "create_bind_group(",
            "create_bind_group_layout(",
            "create_pipeline_layout(",
            "create_render_pipeline(",
            "create_shader_module(",
            "create_query_set(",
        ] {
            direct.push(format!("device.{call}"));
            direct.push(format!("device().{call}"));
        }
        for path in all {
            if path.ends_with("gpu/context.rs") || path.starts_with(root.join("examples")) {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            // Doc examples are the caller's code: they may create what they like.
            let code: String = text
                .lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .collect::<Vec<_>>()
                .join("\n");
            for call in &direct {
                assert!(
                    !code.contains(call.as_str()),
                    "{} calls {call} directly: use the GpuContext method that counts it",
                    path.display()
                );
            }
        }
    }

    #[test]
    fn multiview_is_requested_on_lavapipe_only_when_always() {
        let info = |backend, driver: &str| wgpu::AdapterInfo {
            backend,
            driver: driver.into(),
            ..wgpu::AdapterInfo::new(wgpu::DeviceType::Cpu, backend)
        };
        let lavapipe = info(wgpu::Backend::Vulkan, "llvmpipe");
        let gpu = info(wgpu::Backend::Vulkan, "NVIDIA");
        use MultiviewRequest::{Always, Auto, Never};
        assert!(!wants_multiview(Auto, &lavapipe));
        assert!(wants_multiview(Always, &lavapipe));
        assert!(!wants_multiview(Never, &lavapipe));
        assert!(wants_multiview(Auto, &gpu));
        assert!(wants_multiview(Always, &gpu));
        assert!(!wants_multiview(Never, &gpu));
    }

    #[test]
    fn backend_names_parse_and_unknown_names_are_errors() {
        for (text, want) in [
            ("auto", Backend::Auto),
            ("", Backend::Auto),
            ("VK", Backend::Vulkan),
            ("vulkan", Backend::Vulkan),
            ("gles", Backend::Gl),
            ("OpenGL", Backend::Gl),
        ] {
            assert_eq!(Backend::parse(text), Ok(want), "{text:?}");
        }
        let err = Backend::parse("metalx").unwrap_err();
        assert!(err.to_string().contains("\"metalx\""), "{err}");
    }
}
