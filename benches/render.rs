//! Renderer benchmarks (criterion). Needs a GPU adapter (or Mesa lavapipe).
//!
//! * `figure_1024_end_to_end`: adapter + device creation, figure build, render, readback
//!   and PNG encode of a 1024 x 1024 two-panel figure.
//! * `frame_1024_768x300_paths`: with the device up, prepare (instance generation + upload),
//!   render and read back a 1024 x 1024 frame with 768 paths of 300 points (~230k segments),
//!   with 4x MSAA (the offscreen default) and without.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use hexevo::render::{demo, GpuContext, Offscreen};

fn figure_end_to_end(c: &mut Criterion) {
    let mut g = c.benchmark_group("render");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("figure_1024_end_to_end", |b| {
        b.iter(|| {
            let ctx = GpuContext::headless().expect("GPU adapter");
            let mut off = Offscreen::new(&ctx);
            let fig = demo::demo_figure();
            let img = off.render_figure(&fig, 1024, 1024).expect("render");
            let mut png = Vec::new();
            img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
                .expect("png");
            black_box(png.len())
        })
    });
    g.finish();
}

fn frame_many_paths(c: &mut Criterion) {
    let ctx = GpuContext::headless().expect("GPU adapter");
    eprintln!("adapter: {}", ctx.info);
    let scene = demo::stress_scene(768, 300);
    let mut g = c.benchmark_group("render");
    g.sample_size(20).measurement_time(Duration::from_secs(10));
    for samples in [4u32, 1] {
        let mut off = Offscreen::with_sample_count(&ctx, samples);
        off.render_scene(&scene, 1024, 1024).expect("warm-up");
        g.bench_function(format!("frame_1024_768x300_paths_msaa{samples}"), |b| {
            b.iter(|| black_box(off.render_scene(&scene, 1024, 1024).expect("render")))
        });
    }
    g.finish();
}

criterion_group!(benches, figure_end_to_end, frame_many_paths);
criterion_main!(benches);
