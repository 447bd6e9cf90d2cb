// Path segments: each segment is one capsule (round-capped line) drawn as an oriented quad
// (4 vertices, 6 indices) expanded on the CPU; one indexed draw covers thousands of
// segments, which is far cheaper than instancing on software rasterisers (lavapipe).
// Positions in target pixels (y down); colours are linear-light premultiplied unorm16.

struct Globals {
    target_size: vec2f,
    _pad: vec2f,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertIn {
    @location(0) pos: vec2f,
    // (u along the segment, v across, segment length, half width), pixels.
    @location(1) uv_len_hw: vec4f,
    @location(2) color: vec4f,
};

struct VsOut {
    @builtin(position) clip: vec4f,
    @location(0) uv_len_hw: vec4f,
    @location(1) color: vec4f,
};

@vertex
fn vs_main(v: VertIn) -> VsOut {
    let ndc = v.pos / globals.target_size * 2.0 - 1.0;
    var out: VsOut;
    out.clip = vec4f(ndc.x, -ndc.y, 0.0, 1.0);
    out.uv_len_hw = v.uv_len_hw;
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    let u = in.uv_len_hw.x;
    let len = in.uv_len_hw.z;
    let du = u - clamp(u, 0.0, len);
    let d = length(vec2f(du, in.uv_len_hw.y)) - in.uv_len_hw.w;
    let cov = clamp(0.5 - d, 0.0, 1.0);
    return in.color * cov;
}
