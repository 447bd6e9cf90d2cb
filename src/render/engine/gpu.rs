//! Headless GPU context: instance, adapter selection (real GPU preferred, software
//! Vulkan such as Mesa lavapipe accepted), device and queue.

use crate::render::RenderError;

/// The texture format used for every offscreen target: sRGB-encoded storage, blending in
/// linear space.
pub const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Short description of the adapter in use, for logs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterSummary {
    /// The adapter's name.
    pub name: String,
    /// Discrete, integrated, CPU (lavapipe), ...
    pub device_type: wgpu::DeviceType,
    /// Vulkan, Metal, DX12, GL, ...
    pub backend: wgpu::Backend,
    /// The driver's description.
    pub driver: String,
}

impl AdapterSummary {
    /// True when the adapter is a software rasteriser (lavapipe, llvmpipe, WARP...).
    pub fn is_software(&self) -> bool {
        self.device_type == wgpu::DeviceType::Cpu
    }
}

impl std::fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ({:?}, {:?}{}{})",
            self.name,
            self.device_type,
            self.backend,
            if self.driver.is_empty() { "" } else { ", " },
            self.driver
        )
    }
}

/// A wgpu device + queue with no window or surface.
#[derive(Clone, Debug)]
pub struct GpuContext {
    /// The wgpu instance.
    pub instance: wgpu::Instance,
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter is.
    pub info: AdapterSummary,
}

/// Rank used to prefer real GPUs over software ones (lower is better).
pub(crate) fn device_type_rank(t: wgpu::DeviceType) -> u8 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    }
}

fn backend_rank(b: wgpu::Backend) -> u8 {
    match b {
        wgpu::Backend::Vulkan | wgpu::Backend::Metal | wgpu::Backend::Dx12 => 0,
        _ => 1,
    }
}

impl GpuContext {
    /// Create a device without any window. Backends come from `WGPU_BACKEND` (default: all
    /// native backends); `WGPU_ADAPTER_NAME` selects an adapter by name substring. Otherwise a
    /// real GPU is preferred and a CPU adapter (Mesa lavapipe) is the fallback.
    pub fn headless() -> Result<GpuContext, RenderError> {
        pollster::block_on(Self::headless_async())
    }

    /// [`GpuContext::headless`] as a future (for callers with their own executor).
    pub async fn headless_async() -> Result<GpuContext, RenderError> {
        let desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        let backends = desc.backends;
        let instance = wgpu::Instance::new(desc);

        let adapter = match std::env::var("WGPU_ADAPTER_NAME") {
            Ok(_) => wgpu::util::initialize_adapter_from_env_or_default(&instance, None)
                .await
                .ok(),
            Err(_) => None,
        };
        let adapter = match adapter {
            Some(a) => Some(a),
            None => {
                let mut adapters = instance.enumerate_adapters(backends).await;
                adapters.sort_by_key(|a| {
                    let i = a.get_info();
                    (device_type_rank(i.device_type), backend_rank(i.backend))
                });
                match adapters.into_iter().next() {
                    Some(a) => Some(a),
                    None => instance
                        .request_adapter(&wgpu::RequestAdapterOptions {
                            power_preference: wgpu::PowerPreference::HighPerformance,
                            force_fallback_adapter: true,
                            compatible_surface: None,
                            ..Default::default()
                        })
                        .await
                        .ok(),
                }
            }
        };
        let adapter = adapter.ok_or(RenderError::NoAdapter)?;
        let raw = adapter.get_info();
        let info = AdapterSummary {
            name: raw.name.clone(),
            device_type: raw.device_type,
            backend: raw.backend,
            driver: raw.driver_info.clone(),
        };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("hexevo render device"),
                required_features: wgpu::Features::empty(),
                // The best the adapter offers: large figures need big textures.
                required_limits: adapter.limits(),
                ..Default::default()
            })
            .await
            .map_err(|e| RenderError::RequestDevice {
                adapter: info.to_string(),
                message: e.to_string(),
            })?;
        Ok(GpuContext {
            instance,
            adapter,
            device,
            queue,
            info,
        })
    }

    /// Largest width/height of a 2D texture on this device.
    pub fn max_texture_size(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}

/// Keeps Mesa's Vulkan device-select layer from probing for a Wayland display when a
/// headless context is made. The layer (an implicit layer every Mesa install enables) sees
/// that wgpu enables `VK_KHR_wayland_surface` on its instance and calls
/// `wl_display_connect`, which prints "error: XDG_RUNTIME_DIR is invalid or not set in the
/// environment." twice where that variable is unset (CI, ssh, containers), although
/// nothing is wrong. The layer only reorders the adapters, and [`GpuContext::headless`]
/// ranks them itself, so it is switched off with its documented `NODEVICE_SELECT=1`
/// (unless the user set the variable). The studio, which opens a window on the user's
/// display, must not call this.
///
/// Call it before any thread starts: changing the environment is only sound while the
/// process has a single thread.
pub fn quiet_headless_probe() {
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}
