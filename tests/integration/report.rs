//! `report --quick`: every configuration present, errors finite, the expected orderings, a
//! converged reference, and the shading arithmetic within 1/255 on every extreme scene.

use crate::common;

use lightlab::report::{ReportOptions, run, write};
use lightlab::scene::preset::default_scene;

#[test]
fn quick_report_has_its_invariants() {
    let Some(mut shared) = common::gpu() else {
        return;
    };
    let options = ReportOptions {
        size: (160, 96),
        quick: true,
    };
    let adapter = lightlab::render::device::gpu::describe(&shared.gpu.info);
    let report = run(
        &mut shared.renderer,
        &adapter,
        "learnopengl",
        &default_scene(),
        None,
        options,
        &|_, _| {},
        &std::sync::atomic::AtomicBool::new(false),
    )
    .expect("the report runs");
    let dir = common::out_dir("report");
    write(&report, &dir).expect("the report is written");
    eprintln!("{}", lightlab::report::markdown(&report));

    let labels: Vec<&str> = report.configs.iter().map(|c| c.label.as_str()).collect();
    for wanted in [
        "MSAA 1",
        "MSAA 4",
        "supersampling 2×2",
        "supersampling 3×3",
        "general shader, MSAA 1",
        "overrides shader, MSAA 1",
        "gamma-correct, MSAA 1",
    ] {
        assert!(labels.contains(&wanted), "{wanted} missing from {labels:?}");
    }
    for c in &report.configs {
        for v in [
            c.all.rmse,
            c.all.mean,
            c.all.p99,
            c.all.max,
            c.edges.rmse,
            c.gpu_median_ms,
        ] {
            assert!(v.is_finite() && v >= 0.0, "{}: {v}", c.label);
        }
        assert!(c.all.pixels == 160 * 96 && c.edges.pixels > 0);
    }
    let row = |l: &str| {
        report
            .configs
            .iter()
            .find(|c| c.label == l)
            .expect("present")
    };
    assert!(row("MSAA 4").edges.rmse < row("MSAA 1").edges.rmse);
    assert!(row("supersampling 3×3").all.rmse < row("supersampling 2×2").all.rmse);
    // The shader variants compute the same picture.
    assert!((row("general shader, MSAA 1").all.rmse - row("MSAA 1").all.rmse).abs() < 0.05);
    assert!(report.configs.iter().any(|c| c.pareto));
    for r in &report.references {
        assert!(r.converged, "{} reference: {r:?}", r.output);
    }
    assert_eq!(
        report.precision.len(),
        1 + lightlab::scene::extremes::extreme_cases().len()
    );
    for p in &report.precision {
        assert!(p.pixels > 1000, "{}: {} pixels", p.scene, p.pixels);
        assert!(
            p.max <= 1.0,
            "{}: arithmetic error {} steps",
            p.scene,
            p.max
        );
    }
    for file in ["report.md", "report.json", "report.png", "refinement.png"] {
        assert!(dir.join(file).is_file(), "{file}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).expect("read"))
            .expect("valid JSON");
    assert_eq!(
        json["configs"].as_array().map(Vec::len),
        Some(report.configs.len())
    );
    let chart = image::open(dir.join("report.png")).expect("a PNG");
    assert!(chart.width() >= 800);
}
