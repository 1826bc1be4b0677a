//! `report.png`: each configuration's error (log axis) against its GPU time, with the Pareto
//! front drawn through the configurations nothing beats in both (one frame each, in the two
//! encodings at Clamp). `refinement.png`: idle refinement's error against its frames, with
//! the seconds each count took.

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

/// Where each label goes (its top-left corner, pixels): right of its point, moved down until
/// it overlaps no label placed before it and no point. `sizes` are the labels' widths and
/// heights.
#[must_use]
pub fn label_positions(points: &[(i32, i32)], sizes: &[(i32, i32)]) -> Vec<(i32, i32)> {
    // The points' dots (radius 5) are in the way too.
    let mut placed: Vec<(i32, i32, i32, i32)> = points
        .iter()
        .map(|&(x, y)| (x - 6, y - 6, 12, 12))
        .collect();
    let mut out = Vec::with_capacity(points.len());
    for (&(x, y), &(w, h)) in points.iter().zip(sizes) {
        let mut at = (x + 8, y - h / 2);
        let overlaps = |at: (i32, i32), placed: &[(i32, i32, i32, i32)]| {
            placed.iter().any(|&(px, py, pw, ph)| {
                at.0 < px + pw && px < at.0 + w && at.1 < py + ph && py < at.1 + h
            })
        };
        while overlaps(at, &placed) {
            at.1 += 2;
        }
        placed.push((at.0, at.1, w, h));
        out.push(at);
    }
    out
}

/// The rows of one frame each at Clamp: a refinement's many frames, and a transformed
/// output's own reference, have charts or fronts of their own.
fn single_frames(report: &Report) -> Vec<&super::ConfigRow> {
    report
        .configs
        .iter()
        .filter(|r| {
            r.refined_frames == 0 && ["classic", "gamma-correct"].contains(&r.output.as_str())
        })
        .collect()
}

fn draw_into(
    report: &Report,
    buffer: &mut [u8],
    size: (u32, u32),
) -> Result<(), Box<dyn std::error::Error>> {
    let family = font();
    let root = BitMapBackend::with_buffer(buffer, size).into_drawing_area();
    root.fill(&WHITE)?;
    let rows = single_frames(report);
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
    // Labels right of their points, moved down past every label already placed where
    // configurations share (or nearly share) a point, with a line back to a moved one's.
    let label_font = (family, 13).into_font().color(&BLACK);
    let points: Vec<(i32, i32)> = rows
        .iter()
        .map(|r| chart.backend_coord(&(r.gpu_median_ms, r.all.rmse.max(1e-3))))
        .collect();
    let sizes: Vec<(i32, i32)> = rows
        .iter()
        .map(|r| {
            // The estimate is of the glyphs alone: add the line's leading and a gap.
            let (w, h) = root
                .estimate_text_size(&r.label, &label_font)
                .map_or((8 * r.label.len() as i32, 14), |(w, h)| {
                    (w as i32, h as i32)
                });
            (w + 6, h.max(13) + 3)
        })
        .collect();
    for ((r, &point), at) in rows
        .iter()
        .zip(&points)
        .zip(label_positions(&points, &sizes))
    {
        if at.1 - point.1 > 12 {
            root.draw(&PathElement::new(
                vec![point, (at.0 - 2, at.1 + 6)],
                BLACK.mix(0.4),
            ))?;
        }
        root.draw(&Text::new(r.label.clone(), at, label_font.clone()))?;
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

/// The refinement chart as an image (None when the report has no refinement rows).
pub fn draw_refinement(report: &Report) -> Result<Option<image::RgbaImage>, String> {
    if !report.configs.iter().any(|r| r.refined_frames > 0) {
        return Ok(None);
    }
    let (w, h) = (820_u32, 460_u32);
    let mut buffer = vec![0_u8; (w * h * 3) as usize];
    draw_refinement_into(report, &mut buffer, (w, h))
        .map_err(|e| format!("drawing the refinement chart: {e}"))?;
    let rgb = image::RgbImage::from_raw(w, h, buffer).ok_or("chart buffer has the wrong size")?;
    Ok(Some(image::DynamicImage::ImageRgb8(rgb).into_rgba8()))
}

fn draw_refinement_into(
    report: &Report,
    buffer: &mut [u8],
    size: (u32, u32),
) -> Result<(), Box<dyn std::error::Error>> {
    let family = font();
    let root = BitMapBackend::with_buffer(buffer, size).into_drawing_area();
    root.fill(&WHITE)?;
    let refined: Vec<&super::ConfigRow> = report
        .configs
        .iter()
        .filter(|r| r.refined_frames > 0)
        .collect();
    let max_e = refined.iter().map(|r| r.all.rmse).fold(1.0, f64::max);
    let min_e = refined.iter().map(|r| r.all.rmse).fold(0.5, f64::min);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "Idle refinement: {} at {}×{}",
                report.preset, report.size.0, report.size.1
            ),
            (family, 20),
        )
        .margin(20)
        .x_label_area_size(45)
        .y_label_area_size(70)
        // x is log2 of the frames: 4, 16 and 64 sit evenly.
        .build_cartesian_2d(1.5_f64..6.8, (min_e / 1.5..max_e * 1.5).log_scale())?;
    chart
        .configure_mesh()
        .x_labels(6)
        .x_label_formatter(&|x| format!("{:.0}", x.exp2()))
        .x_desc("jittered frames averaged (log)")
        .y_desc("RMSE over all pixels (8-bit steps, log)")
        .label_style((family, 14))
        .axis_desc_style((family, 16))
        .draw()?;
    // The goal: half a step.
    chart.draw_series(LineSeries::new(
        [(1.5, 0.5), (6.8, 0.5)],
        BLACK.mix(0.4).stroke_width(1),
    ))?;
    let outputs: Vec<String> = {
        let mut o: Vec<String> = refined.iter().map(|r| r.output.clone()).collect();
        o.dedup();
        o
    };
    let label_font = (family, 13).into_font().color(&BLACK);
    for (series, (output, color)) in outputs.iter().zip([BLUE, RED, GREEN]).enumerate() {
        let points: Vec<(f64, f64, f64)> = refined
            .iter()
            .filter(|r| &r.output == output)
            .map(|r| {
                (
                    f64::from(r.refined_frames).log2(),
                    r.all.rmse,
                    r.gpu_median_ms,
                )
            })
            .collect();
        chart
            .draw_series(LineSeries::new(
                points.iter().map(|p| (p.0, p.1)),
                color.stroke_width(2),
            ))?
            .label(output.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        for &(frames, rmse, ms) in &points {
            chart.draw_series([Circle::new((frames, rmse), 4, color.filled())])?;
            let at = chart.backend_coord(&(frames, rmse));
            // The first series labelled above its points, the others below.
            let dy = if series == 0 { -18 } else { 6 };
            root.draw(&Text::new(
                format!("{rmse:.2} in {:.2} s", ms / 1000.0),
                (at.0 + 7, at.1 + dy),
                label_font.clone(),
            ))?;
        }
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

#[cfg(test)]
mod tests {
    use super::label_positions;

    #[test]
    fn labels_of_configurations_at_one_point_never_overlap() {
        // Three configurations on (almost) the same point, one apart, as MSAA 1, the
        // overrides shader and gamma-correct MSAA 1 are in the classic scene's report.
        let points = [(100, 200), (101, 200), (98, 203), (400, 200)];
        let sizes = [(120, 14), (160, 14), (150, 14), (60, 14)];
        let at = label_positions(&points, &sizes);
        for i in 0..at.len() {
            for j in 0..i {
                let (a, b) = (at[i], at[j]);
                let apart = a.0 >= b.0 + sizes[j].0
                    || b.0 >= a.0 + sizes[i].0
                    || a.1 >= b.1 + sizes[j].1
                    || b.1 >= a.1 + sizes[i].1;
                assert!(apart, "labels {j} and {i} overlap: {at:?}");
            }
        }
        assert_eq!(
            at[3],
            (408, 193),
            "a label with room stays beside its point"
        );
        for (i, a) in at.iter().enumerate() {
            for &(x, y) in &points {
                let on = x + 6 > a.0
                    && x - 6 < a.0 + sizes[i].0
                    && y + 6 > a.1
                    && y - 6 < a.1 + sizes[i].1;
                assert!(!on, "label {i} covers the point at ({x}, {y})");
            }
        }
    }
}
