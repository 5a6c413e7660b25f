// The lab scene: lambert-shaded boxes and cylinders, the pen trace as round dots on the
// drawing surface, and unlit axis bars over everything. Colours arrive in linear light; `params.z` says whether the target wants
// sRGB-encoded values written (a non-sRGB swapchain format).

struct Globals {
    view_proj: mat4x4<f32>,
    // World-from-surface: origin at the centre of the drawing surface, z along its normal.
    surface: mat4x4<f32>,
    // Unit vector towards the light (world frame).
    light_dir: vec4<f32>,
    // x: trace dot radius (m), y: ambient fraction, z: 1 to sRGB-encode the output, w: trace
    // height above the surface (m).
    params: vec4<f32>,
    // x: viewport height (px), y: the projection's focal factor P[1][1], z: smallest trace dot
    // radius on screen (px).
    screen: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;

fn encode(c: vec3<f32>) -> vec3<f32> {
    if g.params.z < 0.5 {
        return c;
    }
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

struct SolidIn {
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) scale: vec4<f32>,
    @location(7) color: vec4<f32>,
};

struct SolidOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_solid(v: SolidIn) -> SolidOut {
    let m = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    let world = m * vec4<f32>(v.pos * v.scale.xyz, 1.0);
    var out: SolidOut;
    out.clip = g.view_proj * world;
    // The pose is rigid, so the inverse transpose of (pose * scale) is pose * (1 / scale).
    out.normal = (m * vec4<f32>(v.normal / v.scale.xyz, 0.0)).xyz;
    out.color = v.color;
    return out;
}

@fragment
fn fs_solid(in: SolidOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let key = max(dot(n, g.light_dir.xyz), 0.0);
    // A weak fill from below-behind so that faces away from the light keep their shape.
    let fill = 0.25 * max(-dot(n, g.light_dir.xyz), 0.0);
    let ambient = g.params.y;
    let k = ambient + (1.0 - ambient) * key + fill * (1.0 - ambient);
    return vec4<f32>(encode(in.color.rgb * min(k, 1.0)), in.color.a);
}

// Axes: the solids' vertex stage, the colour as it is (no lighting), so that each axis reads
// as its pure colour from any side.
@fragment
fn fs_flat(in: SolidOut) -> @location(0) vec4<f32> {
    return vec4<f32>(encode(in.color.rgb), in.color.a);
}

struct TraceIn {
    @location(0) corner: vec2<f32>,
    @location(1) xy: vec2<f32>,
    @location(2) rgb: vec3<f32>,
};

struct TraceOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) corner: vec2<f32>,
    @location(1) rgb: vec3<f32>,
};

@vertex
fn vs_trace(v: TraceIn) -> TraceOut {
    // The dot keeps its size in metres, but never shrinks below a few pixels on screen, so a
    // zoomed-out trace stays visible and a zoomed-in one stays sharp.
    let centre = g.view_proj * (g.surface * vec4<f32>(v.xy, g.params.w, 1.0));
    let m_per_px = 2.0 * max(centre.w, 1e-4) / (g.screen.x * g.screen.y);
    let radius = max(g.params.x, g.screen.z * m_per_px);
    let p = vec4<f32>(v.xy + v.corner * radius, g.params.w, 1.0);
    var out: TraceOut;
    out.clip = g.view_proj * (g.surface * p);
    out.corner = v.corner;
    out.rgb = v.rgb;
    return out;
}

@fragment
fn fs_trace(in: TraceOut) -> @location(0) vec4<f32> {
    if dot(in.corner, in.corner) > 1.0 {
        discard;
    }
    return vec4<f32>(encode(in.rgb), 1.0);
}
