// Instanced SDF shapes. Positions and sizes are in target pixels (y down); colours are
// linear-light, premultiplied alpha. Each instance is a screen-aligned quad covering the
// shape's bounding box plus an antialiasing margin; the fragment shader evaluates a signed
// distance (in pixels) and turns it into coverage.

struct Globals {
    target_size: vec2f,
    _pad: vec2f,
};

@group(0) @binding(0) var<uniform> globals: Globals;

const KIND_RECT: u32 = 0u;    // a = centre, b = half extents, params = (cos, sin, corner radius, _)
const KIND_CIRCLE: u32 = 1u;  // a = centre, params.x = radius
const KIND_SEGMENT: u32 = 2u; // a, b = ends, params.x = half width, params.y = 1 round caps / 0 butt
const KIND_CONE: u32 = 3u;    // a = apex, params = (axis.x, axis.y, range, half angle in radians)
const KIND_SOLID: u32 = 5u;   // a = min corner, b = max corner (whole pixels); fill only
const KIND_GLOW: u32 = 4u;    // a = centre, params.x = radius, b..params.yz = clip rect; fill = colour at the centre

struct ShapeIn {
    @location(0) kind: u32,
    @location(1) stroke_w: f32,
    @location(2) a: vec2f,
    @location(3) b: vec2f,
    @location(4) params: vec4f,
    @location(5) fill: vec4f,
    @location(6) stroke: vec4f,
};

struct VsOut {
    @builtin(position) clip: vec4f,
    @location(0) px: vec2f,
    @location(1) @interpolate(flat) kind: u32,
    @location(2) @interpolate(flat) stroke_w: f32,
    @location(3) @interpolate(flat) a: vec2f,
    @location(4) @interpolate(flat) b: vec2f,
    @location(5) @interpolate(flat) params: vec4f,
    @location(6) @interpolate(flat) fill: vec4f,
    @location(7) @interpolate(flat) stroke: vec4f,
};

fn to_clip(px: vec2f) -> vec4f {
    let n = px / globals.target_size * 2.0 - 1.0;
    return vec4f(n.x, -n.y, 0.0, 1.0);
}

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, inst: ShapeIn) -> VsOut {
    // Triangle strip: (0,0) (1,0) (0,1) (1,1).
    let corner = vec2f(f32(vi & 1u), f32((vi >> 1u) & 1u));
    var lo: vec2f;
    var hi: vec2f;
    switch inst.kind {
        case 0u: {
            let c = abs(inst.params.x);
            let s = abs(inst.params.y);
            let e = vec2f(c * inst.b.x + s * inst.b.y, s * inst.b.x + c * inst.b.y);
            lo = inst.a - e;
            hi = inst.a + e;
        }
        case 2u: {
            lo = min(inst.a, inst.b) - vec2f(inst.params.x);
            hi = max(inst.a, inst.b) + vec2f(inst.params.x);
        }
        case 3u: {
            lo = inst.a - vec2f(inst.params.z);
            hi = inst.a + vec2f(inst.params.z);
        }
        case 5u: {
            lo = inst.a;
            hi = inst.b;
        }
        default: {
            lo = inst.a - vec2f(inst.params.x);
            hi = inst.a + vec2f(inst.params.x);
        }
    }
    let pad = select(inst.stroke_w * 0.5 + 1.5, 0.0, inst.kind == 5u);
    lo -= vec2f(pad);
    hi += vec2f(pad);
    let px = mix(lo, hi, corner);

    var out: VsOut;
    out.clip = to_clip(px);
    out.px = px;
    out.kind = inst.kind;
    out.stroke_w = inst.stroke_w;
    out.a = inst.a;
    out.b = inst.b;
    out.params = inst.params;
    out.fill = inst.fill;
    out.stroke = inst.stroke;
    return out;
}

fn sd_box(p: vec2f, b: vec2f, r: f32) -> f32 {
    let q = abs(p) - b + vec2f(r);
    return length(max(q, vec2f(0.0))) + min(max(q.x, q.y), 0.0) - r;
}

fn sd_segment(p: vec2f, a: vec2f, b: vec2f) -> f32 {
    let pa = p - a;
    let ba = b - a;
    let h = clamp(dot(pa, ba) / max(dot(ba, ba), 1e-6), 0.0, 1.0);
    return length(pa - ba * h);
}

// Circular sector with its axis along +y; c = (sin, cos) of the half angle.
fn sd_pie(p: vec2f, c: vec2f, r: f32) -> f32 {
    let q = vec2f(abs(p.x), p.y);
    let l = length(q) - r;
    let m = length(q - c * clamp(dot(q, c), 0.0, r));
    return max(l, m * sign(c.y * q.x - c.x * q.y));
}

fn coverage(in: VsOut, d: f32) -> vec4f {
    let cf = clamp(0.5 - d, 0.0, 1.0);
    var cs = 0.0;
    if (in.stroke_w > 0.0) {
        cs = clamp(0.5 - (abs(d) - in.stroke_w * 0.5), 0.0, 1.0);
    }
    return in.stroke * cs + in.fill * cf * (1.0 - in.stroke.a * cs);
}

// One fragment entry point per kind (one pipeline each): software rasterisers such as
// lavapipe evaluate every branch of a switch on a varying, so kinds are not mixed.

@fragment
fn fs_rect(in: VsOut) -> @location(0) vec4f {
    let rel = in.px - in.a;
    let c = in.params.x;
    let s = in.params.y;
    let local = vec2f(c * rel.x + s * rel.y, -s * rel.x + c * rel.y);
    return coverage(in, sd_box(local, in.b, in.params.z));
}

@fragment
fn fs_circle(in: VsOut) -> @location(0) vec4f {
    return coverage(in, length(in.px - in.a) - in.params.x);
}

@fragment
fn fs_segment(in: VsOut) -> @location(0) vec4f {
    var d: f32;
    if (in.params.y > 0.5) {
        d = sd_segment(in.px, in.a, in.b) - in.params.x;
    } else {
        let ba = in.b - in.a;
        let len = length(ba);
        let dir = select(vec2f(1.0, 0.0), ba / len, len > 1e-6);
        let rel = in.px - (in.a + in.b) * 0.5;
        let local = vec2f(dot(rel, dir), dot(rel, vec2f(-dir.y, dir.x)));
        d = sd_box(local, vec2f(len * 0.5, in.params.x), 0.0);
    }
    return coverage(in, d);
}

@fragment
fn fs_cone(in: VsOut) -> @location(0) vec4f {
    let rel = in.px - in.a;
    let axis = in.params.xy;
    let local = vec2f(dot(rel, vec2f(-axis.y, axis.x)), dot(rel, axis));
    let h = in.params.w;
    return coverage(in, sd_pie(local, vec2f(sin(h), cos(h)), in.params.z));
}

@fragment
fn fs_glow(in: VsOut) -> @location(0) vec4f {
    // Soft radial glow, smooth to zero at the radius, clipped to a rectangle.
    let inside = clamp(in.px - in.b + 0.5, vec2f(0.0), vec2f(1.0))
        * clamp(in.params.yz - in.px + 0.5, vec2f(0.0), vec2f(1.0));
    let t = clamp(length(in.px - in.a) / max(in.params.x, 1e-3), 0.0, 1.0);
    let k = 1.0 - t * t;
    return in.fill * (k * k * exp(-2.0 * t * t) * inside.x * inside.y);
}

@fragment
fn fs_solid(in: VsOut) -> @location(0) vec4f {
    return in.fill;
}
