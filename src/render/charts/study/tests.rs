//! Unit tests of the study charts.

use super::*;

fn distinct_colours(path: &Path) -> usize {
    let img = image::open(path).unwrap().to_rgb8();
    let mut seen = std::collections::BTreeSet::new();
    for p in img.pixels() {
        seen.insert(p.0);
    }
    seen.len()
}

/// Issue 21 item 29: a value label beside a dot at 0% or 100% goes on the side with
/// room (it was drawn under the dot); elsewhere on the side away from the defaults.
#[test]
fn sensitivity_labels_go_where_there_is_room() {
    let w = 0.05;
    assert!(label_x(0.0, 0.5, w) > 0.0, "at 0%: right of the dot");
    assert!(
        (label_x(0.3, 0.5, w) - (0.3 - 0.016 - w)).abs() < 1e-12,
        "left, away"
    );
    assert!(label_x(0.8, 0.5, w) > 0.8, "right, away");
    let x = label_x(1.0, 0.5, w);
    assert!(
        x + w < 1.0 && x >= -0.02,
        "at 100%: left of the dot, inside the chart"
    );
    assert!(label_x(0.0, 0.0, w) > 0.0, "at the defaults' 0%: right");
}

#[test]
fn the_study_charts_draw_what_they_are_given() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    let worlds = vec![
        (
            "defaults".to_string(),
            vec![Some(0.2), Some(0.9), None, Some(0.0), Some(0.5), Some(1.0)],
        ),
        ("calibrated".to_string(), vec![Some(0.6); 6]),
    ];
    claims_chart(&["a", "b", "c", "d", "e", "f"], &worlds, 900, 600, &a).unwrap();
    let b = dir.path().join("b.png");
    let mut other = worlds.clone();
    other[1].1[0] = Some(0.1);
    claims_chart(&["a", "b", "c", "d", "e", "f"], &other, 900, 600, &b).unwrap();
    assert_ne!(
        std::fs::read(&a).unwrap(),
        std::fs::read(&b).unwrap(),
        "a probability moves a bar"
    );
    assert!(distinct_colours(&a) > 4);
    let s = dir.path().join("s.png");
    sensitivity_chart(
        "claim 1",
        &[(
            "goal radius".into(),
            vec![("10".into(), 0.8), ("25".into(), 0.1)],
        )],
        0.4,
        900,
        500,
        &s,
    )
    .unwrap();
    assert_eq!(image::image_dimensions(&s).unwrap(), (900, 500));
    let h = dir.path().join("h.png");
    let m = vec![vec![1.0, 0.1], vec![f64::NAN, 0.9]];
    heatmaps(
        &[(
            "defaults".into(),
            vec!["x".into(), "y".into()],
            vec!["x".into(), "y".into()],
            m,
        )],
        600,
        400,
        &h,
    )
    .unwrap();
    assert!(distinct_colours(&h) > 4);
}
