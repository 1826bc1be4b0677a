//! `report.png`: each configuration's error (log axis) against its GPU time, with the Pareto
//! front drawn through the configurations nothing beats in both.

use std::sync::OnceLock;

use plotters::prelude::*;

use super::Report;

/// Registers egui's bundled Ubuntu Light as the chart font (once).
fn font() -> &'static str {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    REGISTERED.get_or_init(|| {
        plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        )
        .is_ok()
    });
    "sans-serif"
}

/// The chart as an image.
pub fn draw(report: &Report) -> Result<image::RgbaImage, String> {
    let (w, h) = (1000_u32, 620_u32);
    let mut buffer = vec![0_u8; (w * h * 3) as usize];
    draw_into(report, &mut buffer, (w, h)).map_err(|e| format!("drawing the chart: {e}"))?;
    let rgb = image::RgbImage::from_raw(w, h, buffer).ok_or("chart buffer has the wrong size")?;
    Ok(image::DynamicImage::ImageRgb8(rgb).into_rgba8())
}

fn draw_into(
    report: &Report,
    buffer: &mut [u8],
    size: (u32, u32),
) -> Result<(), Box<dyn std::error::Error>> {
    let family = font();
    let root = BitMapBackend::with_buffer(buffer, size).into_drawing_area();
    root.fill(&WHITE)?;
    let rows = &report.configs;
    let max_t = rows.iter().map(|r| r.gpu_median_ms).fold(1e-3, f64::max);
    let errors = rows.iter().map(|r| r.all.rmse.max(1e-3));
    let min_e = errors.clone().fold(f64::INFINITY, f64::min).min(1.0);
    let max_e = errors.fold(0.0, f64::max).max(min_e * 2.0);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "Error against cost: {} at {}×{} on {}",
                report.preset,
                report.size.0,
                report.size.1,
                report.adapter.split(" (").next().unwrap_or(&report.adapter)
            ),
            (family, 22),
        )
        .margin(20)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..max_t * 1.25, (min_e / 1.5..max_e * 1.5).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("GPU time per frame, median (ms)")
        .y_desc("RMSE over all pixels (8-bit steps, log)")
        .label_style((family, 14))
        .axis_desc_style((family, 16))
        .draw()?;
    // One front and one colour per output: each is measured against its own reference.
    for (output, color) in [("classic", BLUE), ("gamma-correct", GREEN)] {
        let mut front: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.pareto && r.output == output)
            .map(|r| (r.gpu_median_ms, r.all.rmse.max(1e-3)))
            .collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(front, color.stroke_width(2)))?
            .label(format!("{output} Pareto front"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.output == output)
            .map(|r| (r.gpu_median_ms, r.all.rmse.max(1e-3)))
            .collect();
        chart
            .draw_series(
                points
                    .into_iter()
                    .map(|p| Circle::new(p, 5, color.filled())),
            )?
            .label(format!("{output} output"))
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
    }
    // Labels, nudged apart where configurations share a point.
    for (i, r) in rows.iter().enumerate() {
        let point = (r.gpu_median_ms, r.all.rmse.max(1e-3));
        let twins = rows[..i]
            .iter()
            .filter(|o| (o.all.rmse - r.all.rmse).abs() < 0.02 * r.all.rmse.max(1e-3))
            .count() as i32;
        chart.draw_series(std::iter::once(
            EmptyElement::at(point)
                + Text::new(
                    r.label.clone(),
                    (8, -4 + 15 * twins),
                    (family, 13).into_font().color(&BLACK),
                ),
        ))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((family, 14))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
