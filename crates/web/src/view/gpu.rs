//! Starting wgpu on a canvas: WebGPU where the browser has it, WebGL2 otherwise. Which backend
//! to want and which one runs are plain values (native too); the start itself is wasm-only.

#[cfg(target_arch = "wasm32")]
use idlab_render::wgpu;
#[cfg(target_arch = "wasm32")]
use web_sys::HtmlCanvasElement;

/// Which browser API draws the lab.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    /// navigator.gpu.
    WebGpu,
    /// A WebGL2 context (wgpu's GL backend).
    WebGl2,
}

impl Backend {
    /// The name the page shows.
    pub fn label(self) -> &'static str {
        match self {
            Backend::WebGpu => "WebGPU",
            Backend::WebGl2 => "WebGL2",
        }
    }
}

/// Which backends to try.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Want {
    /// WebGPU if the browser offers an adapter, else WebGL2.
    Best,
    /// Only WebGPU.
    WebGpu,
    /// Only WebGL2.
    WebGl2,
}

impl Want {
    /// Reads `?backend=webgpu|webgl2` from a URL query string; anything else is [`Want::Best`].
    pub fn from_query(search: &str) -> Want {
        let value = search
            .trim_start_matches('?')
            .split('&')
            .find_map(|kv| kv.strip_prefix("backend="));
        match value {
            Some("webgpu") => Want::WebGpu,
            Some("webgl2") | Some("webgl") => Want::WebGl2,
            _ => Want::Best,
        }
    }
}

/// A device drawing to a canvas.
#[cfg(target_arch = "wasm32")]
#[derive(Debug)]
pub struct Gpu {
    /// The canvas's surface.
    pub surface: wgpu::Surface<'static>,
    /// The adapter the device came from.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Which API is underneath.
    pub backend: Backend,
    /// Surface format chosen (the canvas's preferred one).
    pub format: wgpu::TextureFormat,
}

/// What the page says when neither API is there.
pub const NO_GPU_MESSAGE: &str = "This lab draws its 3D view with WebGPU or WebGL2, and this \
browser offers neither. Use a current Chrome, Edge, Firefox or Safari, and check that hardware \
acceleration (or WebGL) is not switched off in the browser's settings.";

/// Starts wgpu on `canvas`. WebGPU is tried first when `want` allows it and the browser gives
/// an adapter; otherwise WebGL2. A canvas keeps the first context it hands out, so callers
/// retrying with another backend need a fresh canvas.
#[cfg(target_arch = "wasm32")]
pub async fn start(canvas: HtmlCanvasElement, want: Want) -> Result<Gpu, String> {
    let webgpu = want != Want::WebGl2 && wgpu::util::is_browser_webgpu_supported().await;
    if want == Want::WebGpu && !webgpu {
        return Err("WebGPU is not available in this browser".into());
    }
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = if webgpu {
        wgpu::Backends::BROWSER_WEBGPU
    } else {
        wgpu::Backends::GL
    };
    let instance = wgpu::Instance::new(desc);
    let surface = instance
        .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
        .map_err(|e| format!("cannot draw on the canvas: {e}"))?;
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::default(),
            force_fallback_adapter: false,
            compatible_surface: Some(&surface),
            apply_limit_buckets: false,
        })
        .await
        .map_err(|e| format!("no graphics adapter: {e}"))?;
    let backend = if adapter.get_info().backend == wgpu::Backend::BrowserWebGpu {
        Backend::WebGpu
    } else {
        Backend::WebGl2
    };
    let required_limits = match backend {
        Backend::WebGpu => wgpu::Limits::default().using_resolution(adapter.limits()),
        Backend::WebGl2 => {
            wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits())
        }
    };
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some("idlab"),
            required_features: wgpu::Features::empty(),
            required_limits,
            ..Default::default()
        })
        .await
        .map_err(|e| format!("cannot open the graphics device: {e}"))?;
    let caps = surface.get_capabilities(&adapter);
    let format = caps
        .formats
        .first()
        .copied()
        .ok_or_else(|| "the canvas offers no texture format".to_string())?;
    Ok(Gpu {
        surface,
        adapter,
        device,
        queue,
        backend,
        format,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_backend_query_parses() {
        assert_eq!(Want::from_query("?backend=webgl2"), Want::WebGl2);
        assert_eq!(Want::from_query("?backend=webgl"), Want::WebGl2);
        assert_eq!(Want::from_query("?x=1&backend=webgpu"), Want::WebGpu);
        assert_eq!(Want::from_query("?backend=vulkan"), Want::Best);
        assert_eq!(Want::from_query(""), Want::Best);
    }
}
