//! The look-dev loop: watched files, the A/B comparison, `lightlab diff`, the Shader window.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable};
use lightlab::app::action::DiskChoice;
use lightlab::app::action::{Changed, Kind};
use lightlab::app::action::{Mode, Source};
use lightlab::app::{Action, LightlabApp};
use lightlab::scene::{Map, Scene, preset};

use super::{editor, editor_sharp, frame, latest, scratch, select, slide};

/// A preset in `dir` whose diffuse map is `diffuse.png` there (a flat colour image).
fn preset_with_texture(dir: &Path, rgb: [u8; 3]) -> (PathBuf, PathBuf) {
    let png = dir.join("diffuse.png");
    write_png(&png, rgb);
    let mut scene = preset::default_scene();
    scene.materials[0].diffuse_map = Map::File(PathBuf::from("diffuse.png"));
    let path = dir.join("scene.ron");
    preset::save(&scene, &path).expect("save");
    (path, png)
}

fn write_png(path: &Path, rgb: [u8; 3]) {
    let [r, g, b] = rgb;
    image::RgbaImage::from_pixel(16, 16, image::Rgba([r, g, b, 255]))
        .save(path)
        .expect("png");
}

/// How many pixels are bluer and less red in `after` than in `before`.
fn turned_bluer(before: &image::RgbaImage, after: &image::RgbaImage) -> usize {
    before
        .pixels()
        .zip(after.pixels())
        .filter(|(a, b)| b.0[2] > a.0[2] && b.0[0] < a.0[0])
        .count()
}

fn changed(path: &Path, kind: Kind) -> Action {
    Action::FileChanged(Changed {
        path: std::path::absolute(path).expect("absolute"),
        kind,
        since: Instant::now(),
    })
}

/// Opens `path`. Unless `watching`, the editor's own watcher is off, so the test's events
/// are the only ones (a real save's event would otherwise arrive a moment later too).
fn open_watching(harness: &mut Harness<'_, LightlabApp>, path: &Path, watching: bool) {
    if !watching {
        harness.state_mut().apply(Action::WatchFiles(false));
    }
    harness.state_mut().open_path(path);
    harness.run();
    assert_eq!(harness.state().path(), Some(path), "{}", latest(harness));
}

fn open(harness: &mut Harness<'_, LightlabApp>, path: &Path) {
    open_watching(harness, path, false);
}

#[test]
fn rewriting_a_referenced_png_changes_the_frame_through_the_watcher() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("watch-png");
    let (path, png) = preset_with_texture(&dir, [200, 40, 40]);
    open_watching(&mut harness, &path, true);
    let before = frame(&harness);
    assert!(
        harness
            .state()
            .watched_files()
            .iter()
            .any(|(p, k)| *k == Kind::Texture && p.ends_with("diffuse.png")),
        "{:?}",
        harness.state().watched_files()
    );
    write_png(&png, [40, 40, 200]);
    // The real watcher: its event wakes the editor, the file is read after its quiet time.
    let start = Instant::now();
    while frame(&harness) == before {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "no new frame: {}",
            latest(&harness)
        );
        std::thread::sleep(Duration::from_millis(30));
        harness.run();
    }
    let after = frame(&harness);
    let bluer = turned_bluer(&before, &after);
    assert!(bluer > 1000, "{bluer} pixels turned bluer");
    assert!(!harness.state().is_dirty(), "a texture is not an edit");
    assert!(
        harness.state().live().last_latency.is_some(),
        "{}",
        latest(&harness)
    );
}

/// How many image files the viewport's renderer read on the window's thread, and how many
/// on its worker.
fn image_reads(harness: &Harness<'_, LightlabApp>) -> (u64, u64) {
    harness
        .state()
        .viewport()
        .expect("viewport")
        .renderer
        .image_files_read()
}

/// Steps the editor until no image loads and its frame differs from `before` (at most
/// 10 s).
fn frame_after(
    harness: &mut Harness<'_, LightlabApp>,
    before: &image::RgbaImage,
) -> image::RgbaImage {
    let start = Instant::now();
    loop {
        let loading = harness
            .state()
            .viewport()
            .expect("viewport")
            .renderer
            .images_loading();
        let now = frame(harness);
        if !loading && now != *before {
            return now;
        }
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "no new frame: {}",
            latest(harness)
        );
        std::thread::sleep(Duration::from_millis(10));
        // Steps, not `run`: the window repaints while an image loads.
        harness.step();
    }
}

#[test]
fn image_files_are_read_off_the_windows_thread_and_their_frame_drawn_when_they_are_there() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("image-worker");
    // The classic scene before: its maps are built in.
    let before = frame(&harness);
    let (path, png) = preset_with_texture(&dir, [200, 40, 40]);
    open(&mut harness, &path);
    let red = frame_after(&mut harness, &before);
    let (here, worker) = image_reads(&harness);
    assert_eq!(here, 0, "the window's thread read no image file");
    assert!(worker >= 1, "the worker read diffuse.png");
    // Saved again in another tool: read on the worker too, the frame drawn when it is in.
    write_png(&png, [40, 40, 200]);
    harness.state_mut().apply(changed(&png, Kind::Texture));
    harness.run();
    let blue = frame_after(&mut harness, &red);
    let bluer = turned_bluer(&red, &blue);
    assert!(bluer > 1000, "{bluer} pixels turned bluer");
    let (here, again) = image_reads(&harness);
    assert_eq!(here, 0, "the window's thread read no image file");
    assert!(again > worker, "the worker read diffuse.png again");
    assert!(
        harness.state().live().last_latency.is_some(),
        "{}",
        latest(&harness)
    );
}

#[test]
fn watching_again_reads_the_images_again_and_every_frame_meanwhile_keeps_their_textures() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("watch-again");
    let (path, png) = preset_with_texture(&dir, [200, 40, 40]);
    // Large enough that reading it takes longer than drawing the panels beside the view
    // (whose thumbnail asks for it first).
    image::RgbaImage::from_pixel(2048, 2048, image::Rgba([200, 40, 40, 255]))
        .save(&png)
        .expect("png");
    let before = frame(&harness);
    harness.state_mut().apply(Action::WatchFiles(false));
    harness.state_mut().open_path(&path);
    let red = frame_after(&mut harness, &before);
    let (_, read) = image_reads(&harness);
    // Watching on again reads every image again (it may have changed meanwhile).
    harness.state_mut().apply(Action::WatchFiles(true));
    let start = Instant::now();
    loop {
        harness.step();
        // No frame shows a stand-in (or the placeholder) while the file is read.
        assert!(frame(&harness) == red, "a frame without the texture");
        let viewport = harness.state().viewport().expect("viewport");
        if !viewport.renderer.images_loading() {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(10), "still loading");
        std::thread::sleep(Duration::from_millis(5));
    }
    harness.run();
    assert_eq!(frame(&harness), red);
    let (here, again) = image_reads(&harness);
    assert_eq!(here, 0, "the window's thread read no image file");
    assert!(again > read, "diffuse.png was read again");
}

#[test]
fn deleting_a_watched_texture_keeps_the_last_good_texture_and_says_so() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("watch-delete");
    let (path, png) = preset_with_texture(&dir, [30, 160, 60]);
    open(&mut harness, &path);
    let before = frame(&harness);
    std::fs::remove_file(&png).expect("delete");
    harness.state_mut().apply(changed(&png, Kind::Texture));
    harness.run();
    let message = latest(&harness);
    assert!(
        message.contains("diffuse.png was deleted or moved")
            && message.contains("last good texture"),
        "{message}"
    );
    // A frame drawn now still uses the texture (no magenta placeholder).
    harness
        .state_mut()
        .viewport_mut()
        .expect("viewport")
        .request();
    harness.run();
    assert_eq!(frame(&harness), before);
    // A half-written image (not a PNG yet) is refused the same way.
    std::fs::write(&png, b"\x89PNG\r\n").expect("write");
    harness.state_mut().apply(changed(&png, Kind::Texture));
    harness.run();
    assert!(
        latest(&harness).contains("last good texture"),
        "{}",
        latest(&harness)
    );
    harness
        .state_mut()
        .viewport_mut()
        .expect("viewport")
        .request();
    harness.run();
    assert_eq!(frame(&harness), before);
}

/// The template with `bad` after the first line containing `marker`; the new line's number.
fn broken_template(marker: &str, bad: &str) -> (String, usize) {
    let mut lines: Vec<&str> = lightlab::render::shaders::compose::LIGHTING_WGSL
        .lines()
        .collect();
    let at = lines
        .iter()
        .position(|l| l.contains(marker))
        .expect("marker");
    lines.insert(at + 1, bad);
    (lines.join("\n") + "\n", at + 2)
}

#[test]
fn a_shader_broken_where_the_scene_does_not_look_is_refused_with_its_line() {
    let Some(mut harness) = editor() else { return };
    // No spotlight in the scene: the spot block is not in its shader.
    let mut scene = harness.state().scene().clone();
    scene.spot_lights.clear();
    harness.state_mut().apply(Action::Edit(Box::new(scene)));
    harness.run();
    let before = frame(&harness);
    let dir = scratch("watch-shader");
    let path = dir.join("lighting.wgsl");
    let (text, line) = broken_template("spot_max = max(spot_max", "        let = 3;");
    std::fs::write(&path, text).expect("write");
    harness.state_mut().apply(changed(&path, Kind::Shader));
    harness.run();
    let message = latest(&harness);
    let at = format!("{}:{line}:", path.display());
    assert!(
        message.starts_with(&at) && message.contains("last good shader"),
        "{message} (expected {at})"
    );
    let banner = harness
        .state()
        .live()
        .shader_error
        .clone()
        .expect("a banner");
    assert!(
        banner.contains(&format!("lighting.wgsl:{line}:")),
        "{banner}"
    );
    harness
        .state_mut()
        .viewport_mut()
        .expect("viewport")
        .request();
    harness.run();
    assert_eq!(frame(&harness), before, "the last good pipeline draws");
    // A good save replaces it and takes the banner away.
    std::fs::write(&path, lightlab::render::shaders::compose::LIGHTING_WGSL).expect("write");
    harness.state_mut().apply(changed(&path, Kind::Shader));
    harness.run();
    assert!(
        harness.state().live().shader_error.is_none(),
        "{}",
        latest(&harness)
    );
}

#[test]
fn a_half_written_preset_does_not_replace_the_scene_and_a_whole_one_does() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("watch-preset");
    let path = dir.join("scene.ron");
    preset::save(&preset::default_scene(), &path).expect("save");
    open(&mut harness, &path);
    let before = harness.state().scene().clone();
    let mut theirs = before.clone();
    theirs.materials[0].shininess = 64.0;
    let text = preset::to_ron(&theirs);
    std::fs::write(&path, &text[..text.len() / 2]).expect("write half");
    harness.state_mut().apply(changed(&path, Kind::Preset));
    harness.run();
    assert_eq!(harness.state().scene(), &before);
    assert!(
        latest(&harness).contains("does not read as a preset"),
        "{}",
        latest(&harness)
    );
    std::fs::write(&path, &text).expect("write whole");
    harness.state_mut().apply(changed(&path, Kind::Preset));
    harness.run();
    assert_eq!(harness.state().scene().materials[0].shininess, 64.0);
    assert!(!harness.state().is_dirty(), "the file is the saved state");
    assert!(
        harness
            .state()
            .messages()
            .all()
            .iter()
            .any(|m| m.text.starts_with("Reloaded")),
        "{}",
        latest(&harness)
    );
    // A reload is one undo step.
    harness.state_mut().apply(Action::Undo);
    assert_eq!(harness.state().scene(), &before);
}

#[test]
fn a_preset_changed_on_disk_with_unsaved_edits_asks_before_anything_changes() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("watch-dirty");
    let path = dir.join("scene.ron");
    preset::save(&preset::default_scene(), &path).expect("save");
    open(&mut harness, &path);
    select(&mut harness, "Point light 0");
    slide(&mut harness, "Diffuse intensity", 4.0);
    let mine = harness.state().scene().clone();
    assert!(harness.state().is_dirty());
    let mut theirs = preset::default_scene();
    theirs.materials[0].shininess = 8.0;
    preset::save(&theirs, &path).expect("save theirs");
    harness.state_mut().apply(changed(&path, Kind::Preset));
    harness.run();
    assert_eq!(harness.state().scene(), &mine, "nothing changed yet");
    harness.get_by_label("Changed on disk");
    harness.get_by_label("Keep mine").click();
    harness.run();
    assert_eq!(harness.state().scene(), &mine);
    assert!(harness.query_by_label("Changed on disk").is_none());
    // Asked again on the next change; Compare shows the file as A beside the edits.
    theirs.materials[0].shininess = 9.0;
    preset::save(&theirs, &path).expect("save theirs");
    harness.state_mut().apply(changed(&path, Kind::Preset));
    harness.run();
    harness.get_by_label("Compare").click();
    harness.run();
    assert_eq!(harness.state().scene(), &mine);
    let a = harness.state().comparison().a.as_ref().expect("A");
    assert_eq!(a.scene.materials[0].shininess, 9.0);
    // The same file again (a second event of that save) does not ask again.
    harness.state_mut().apply(changed(&path, Kind::Preset));
    harness.run();
    assert!(harness.query_by_label("Changed on disk").is_none());
    // Reload takes the next save; undo brings the edits back.
    theirs.materials[0].shininess = 10.0;
    preset::save(&theirs, &path).expect("save theirs");
    harness.state_mut().apply(changed(&path, Kind::Preset));
    harness.run();
    harness.get_by_label("Changed on disk");
    harness
        .state_mut()
        .apply(Action::DiskChoice(DiskChoice::Reload));
    harness.run();
    assert_eq!(harness.state().scene().materials[0].shininess, 10.0);
    harness.state_mut().apply(Action::Undo);
    assert_eq!(harness.state().scene(), &mine);
}

/// The viewport's rectangle in window pixels.
fn viewport_pixels(harness: &Harness<'_, LightlabApp>) -> (u32, u32, u32, u32) {
    let rect = harness
        .state()
        .viewport()
        .and_then(|v| v.shown_rect)
        .expect("shown");
    let ppp = harness.ctx.pixels_per_point();
    (
        (rect.min.x * ppp).round() as u32,
        (rect.min.y * ppp).round() as u32,
        (rect.width() * ppp).round() as u32,
        (rect.height() * ppp).round() as u32,
    )
}

fn fresh(harness: &mut Harness<'_, LightlabApp>, scene: &Scene) -> image::RgbaImage {
    let size = harness
        .state()
        .viewport()
        .and_then(lightlab::app::viewport::Viewport::size)
        .expect("size");
    harness
        .state_mut()
        .viewport_mut()
        .expect("viewport")
        .render_exact(scene, size, None)
        .expect("renders")
        .image
}

#[test]
fn hold_as_a_then_an_edit_shows_a_split_of_the_held_and_the_edited_frame() {
    let Some(mut harness) = editor() else { return };
    harness.state_mut().apply(Action::ShowHelpers(false));
    harness.state_mut().apply(Action::ShowGrid(false));
    harness.run();
    harness.get_by_label("Compare…").click();
    harness.run();
    let held = frame(&harness);
    harness.get_by_label("Hold as A").click();
    harness.run();
    let mut edited = harness.state().scene().clone();
    edited.materials[0].shininess = 4.0;
    edited.background = [0.3, 0.1, 0.1];
    harness.state_mut().apply(Action::Edit(Box::new(edited)));
    harness.run();
    let live_scene = harness.state().render_scene();
    let expected_b = fresh(&mut harness, &live_scene);
    assert_ne!(held, expected_b);
    let window = harness.render().expect("window");
    let (x0, y0, w, h) = viewport_pixels(&harness);
    let split = (harness.state().comparison().split * w as f32).round() as u32;
    // Only what the Compare window (and its shadow) leaves visible: it floats at the bottom
    // left, over the lights panel and perhaps the viewport's corner.
    let ppp = harness.ctx.pixels_per_point();
    let hold = harness.get_by_label("Hold as A").rect();
    let covered = egui::Rect::from_min_max(
        hold.left_top() - egui::vec2(32.0, 56.0),
        egui::pos2(hold.left() + 440.0, f32::INFINITY),
    );
    // ...and not under the orientation widget in the viewport's corner.
    let widget = lightlab::app::viewport::orientation::area(
        harness
            .state()
            .viewport()
            .and_then(|v| v.shown_rect)
            .expect("shown"),
    )
    .expand(1.0);
    let visible = |x: u32, y: u32| {
        let at = egui::pos2((x0 + x) as f32 / ppp, (y0 + y) as f32 / ppp);
        !covered.contains(at) && !widget.contains(at)
    };
    let (mut left, mut right, mut total) = (0_u64, 0_u64, 0_u64);
    // Away from the overlay text (top and bottom) and the split line.
    for y in h / 6..h * 5 / 6 {
        // ...and its handle at mid-height.
        let (hw, hh) = lightlab::app::viewport::ab::SPLIT_HANDLE;
        let on_handle = |x: u32| {
            f64::from(x.abs_diff(split)) <= f64::from(hw * ppp) / 2.0 + 1.0
                && f64::from(y.abs_diff(h / 2)) <= f64::from(hh * ppp) / 2.0 + 1.0
        };
        for x in (0..w).filter(|x| x.abs_diff(split) > 4 && !on_handle(*x) && visible(*x, y)) {
            let win = &window.get_pixel(x0 + x, y0 + y).0[..3];
            total += 1;
            if x < split {
                left += u64::from(win == &held.get_pixel(x, y).0[..3]);
            } else {
                right += u64::from(win == &expected_b.get_pixel(x, y).0[..3]);
            }
        }
    }
    let halves = left + right;
    assert_eq!(
        halves, total,
        "{left} left and {right} right of {total} pixels equal"
    );
    assert!(left > total / 3 && right > total / 3, "{left} {right}");
    // The parameter list names the edited fields.
    harness.get_by_label_contains("container · shininess 32 -> 4");
    harness.get_by_label_contains("Background (0.1, 0.1, 0.1) -> (0.3, 0.1, 0.1)");
}

#[test]
fn the_difference_views_legend_matches_its_numbers() {
    let Some(mut harness) = editor_sharp() else {
        return;
    };
    harness.state_mut().apply(Action::ShowHelpers(false));
    harness.state_mut().apply(Action::ShowGrid(false));
    harness.state_mut().apply(Action::HoldAsA(Source::Held));
    harness.run();
    let held = frame(&harness);
    select(&mut harness, "Point light 0");
    slide(&mut harness, "Diffuse intensity", 3.0);
    harness
        .state_mut()
        .apply(Action::CompareMode(Mode::Difference));
    harness.run();
    let live = frame(&harness);
    let figures = &harness
        .state()
        .comparison()
        .figures
        .as_ref()
        .expect("figures")
        .diff;
    let expected = lightlab::ab::compare(&held, &live).expect("same size");
    assert_eq!(figures, &expected);
    assert!(expected.max > 10, "{expected:?}");
    for figure in [expected.max, expected.p99] {
        let text = format!("{figure} steps");
        assert!(
            harness.query_all_by_label(&text).next().is_some(),
            "{text} in the panel"
        );
    }
    let top = expected.legend_top();
    let window = harness.render().expect("window");
    let ppp = harness.ctx.pixels_per_point();
    let rect = harness
        .state()
        .viewport()
        .and_then(|v| v.shown_rect)
        .expect("shown");
    // The bar's top row is the top of the scale, its bottom row one step.
    let bar = lightlab::app::viewport::compare::legend::bar_rect(rect);
    let at = |p: egui::Pos2| {
        let p = window.get_pixel((p.x * ppp) as u32, (p.y * ppp) as u32);
        [p.0[0], p.0[1], p.0[2]]
    };
    assert_eq!(
        at(bar.center_top() + egui::vec2(0.0, 0.5)),
        lightlab::ab::false_colour(top, top)
    );
    assert_eq!(
        at(bar.center_bottom() - egui::vec2(0.0, 0.5)),
        lightlab::ab::false_colour(1, top)
    );
    // The picture's pixels are their differences on that scale.
    let picture = lightlab::ab::diff_image(&held, &live, top).expect("picture");
    let (x0, y0, w, h) = viewport_pixels(&harness);
    let (mut same, mut n) = (0, 0);
    for y in (h / 4..h * 3 / 4).step_by(7) {
        for x in (w / 8..w * 3 / 4).step_by(7) {
            n += 1;
            same += usize::from(
                window.get_pixel(x0 + x, y0 + y).0[..3] == picture.get_pixel(x, y).0[..3],
            );
        }
    }
    assert_eq!(same, n, "{same} of {n} sampled pixels are the picture's");
}

#[test]
fn lightlab_diff_prints_the_figures_of_the_comparison_panel() {
    let Some(mut harness) = editor() else { return };
    harness.state_mut().apply(Action::ShowHelpers(false));
    harness.state_mut().apply(Action::OpenBuiltin("horror"));
    harness.run();
    harness
        .state_mut()
        .apply(Action::HoldAsA(Source::Builtin("desert")));
    harness.run();
    let (w, h) = harness
        .state()
        .viewport()
        .and_then(lightlab::app::viewport::Viewport::size)
        .expect("size");
    let panel = harness
        .state()
        .comparison()
        .figures
        .as_ref()
        .expect("figures");
    let (rmse, p99, max, params) = (
        panel.diff.rmse,
        panel.diff.p99,
        panel.diff.max,
        panel.params.len(),
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lightlab"))
        .args(["diff", "desert", "horror", "--size", &format!("{w}x{h}")])
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = format!("difference: RMSE {rmse:.3} · p99 {p99} · max {max} steps");
    assert!(text.contains(&line), "{text}\nexpected: {line}");
    assert!(
        text.contains(&format!("parameters that differ ({params}):")),
        "{text}"
    );
}

#[test]
fn the_shader_window_shows_no_light_code_the_scene_does_not_use() {
    let Some(mut harness) = editor() else { return };
    let mut sun_only = harness.state().scene().clone();
    sun_only.point_lights.clear();
    sun_only.spot_lights[0].enabled = false;
    harness
        .state_mut()
        .apply(Action::Edit(Box::new(sun_only.clone())));
    harness.get_by_label("Shader…").click();
    harness.run();
    harness.get_by_label_contains("fn dir_light(");
    assert!(harness.query_by_label_contains("fn point_light(").is_none());
    assert!(harness.query_by_label_contains("fn spot_light(").is_none());
    assert!(
        harness
            .query_all_by_label_contains("lines left out (lighting.wgsl")
            .any(|n| n
                .accesskit_node()
                .label()
                .is_some_and(|l| l.ends_with(": no spotlights"))),
        "the spotlight blocks are folded, with their reason"
    );
    harness.get_by_label_contains("Pipeline key: specialised shader · sun · 0 point · 0 spot");
    // The flashlight on: its code is in.
    sun_only.spot_lights[0].enabled = true;
    harness.state_mut().apply(Action::Edit(Box::new(sun_only)));
    harness.run();
    harness.get_by_label_contains("fn spot_light(");
    harness.get_by_label_contains("· 1 spot");
    assert!(harness.query_by_label_contains("fn point_light(").is_none());
}

#[test]
fn the_shader_windows_long_lines_wrap_inside_it_or_scroll() {
    let Some(mut harness) = editor() else { return };
    harness.get_by_label("Shader…").click();
    harness.run();
    // The tab's right edge: its title fills the tab bar, as wide as the tab.
    let right = harness.get_by_label("Shader").rect().right();
    let long_line = "Keep in sync with src/reference/shading.rs";
    let wrapped = harness.get_by_label_contains(long_line).rect();
    assert!(
        wrapped.right() <= right,
        "the code ends at {} inside a tab ending at {right}",
        wrapped.right()
    );
    harness.get_by_label("Wrap long lines").click();
    harness.run();
    let running_on = harness.get_by_label_contains(long_line).rect();
    assert!(
        running_on.right() > right && running_on.height() < wrapped.height(),
        "unwrapped, the lines run on ({running_on:?} against {wrapped:?})"
    );
}

#[test]
fn the_other_shader_files_reload_too_and_their_errors_name_them() {
    let Some(mut harness) = editor() else { return };
    // A light cube in the middle of the view.
    let mut scene = harness.state().scene().clone();
    scene.point_lights[0].position = [0.0, 0.0, 1.5];
    harness.state_mut().apply(Action::Edit(Box::new(scene)));
    harness.state_mut().apply(Action::ShowHelpers(false));
    harness.run();
    let before = frame(&harness);
    let dir = scratch("watch-shader-files");
    std::fs::write(
        dir.join("lighting.wgsl"),
        lightlab::render::shaders::compose::LIGHTING_WGSL,
    )
    .expect("write");
    // A typo in the globals every shader shares: named with its own file and line.
    let globals = dir.join("globals.wgsl");
    let broken = lightlab::render::shaders::compose::GLOBALS_WGSL
        .replace("    lod_bias: f32,", "    lod_bias: f32");
    let line = 1 + broken
        .lines()
        .position(|l| l == "    lod_bias: f32")
        .expect("the line");
    std::fs::write(&globals, &broken).expect("write");
    harness.state_mut().apply(changed(&globals, Kind::Shader));
    harness.run();
    let message = latest(&harness);
    let at = format!("{}:", globals.display());
    assert!(message.starts_with(&at), "{message}");
    assert!(message.contains("last good shader"), "{message}");
    // naga reports the next token after the missing comma: this line or the next.
    let named = message[at.len()..]
        .split(':')
        .next()
        .and_then(|l| l.parse::<usize>().ok())
        .expect("a line number");
    assert!(
        (line..=line + 2).contains(&named),
        "{message} (the typo is on line {line})"
    );
    // The light cubes' shader is taken: magenta cubes.
    std::fs::write(&globals, lightlab::render::shaders::compose::GLOBALS_WGSL).expect("write");
    let cubes = dir.join("light_cube.wgsl");
    std::fs::write(
        &cubes,
        lightlab::render::shaders::compose::LIGHT_CUBE_WGSL.replace(
            "return vec4f(in.color, 1.0);",
            "return vec4f(1.0, 0.0, 1.0, 1.0);",
        ),
    )
    .expect("write");
    harness.state_mut().apply(changed(&cubes, Kind::Shader));
    harness.run();
    assert!(
        harness.state().live().shader_error.is_none(),
        "{}",
        latest(&harness)
    );
    let after = frame(&harness);
    let magenta = |p: &image::Rgba<u8>| p.0[..3] == [255, 0, 255];
    let (was, now) = (
        before.pixels().filter(|p| magenta(p)).count(),
        after.pixels().filter(|p| magenta(p)).count(),
    );
    assert!(
        was == 0 && now > 50,
        "magenta pixels: {was} before, {now} after"
    );
}

#[test]
fn with_watching_off_a_save_changes_nothing_until_it_is_on_again() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("watch-off");
    let (path, png) = preset_with_texture(&dir, [200, 200, 40]);
    open_watching(&mut harness, &path, true);
    harness.state_mut().apply(Action::WatchFiles(false));
    harness.run();
    let before = frame(&harness);
    write_png(&png, [40, 200, 200]);
    let mut theirs = harness.state().scene().clone();
    theirs.materials[0].shininess = 3.0;
    preset::save(&theirs, &path).expect("save");
    for _ in 0..10 {
        std::thread::sleep(Duration::from_millis(40));
        harness.run();
    }
    assert_eq!(frame(&harness), before, "not watching");
    assert_eq!(harness.state().scene().materials[0].shininess, 32.0);
    harness.state_mut().apply(Action::WatchFiles(true));
    harness.run();
    assert_eq!(
        harness.state().scene().materials[0].shininess,
        3.0,
        "{}",
        latest(&harness)
    );
    assert_ne!(frame(&harness), before);
}

#[test]
fn the_f64_reference_as_a_measures_lightlabs_error_and_follows_the_scene_and_view() {
    let Some(mut harness) = editor() else { return };
    harness.state_mut().apply(Action::ShowHelpers(false));
    harness
        .state_mut()
        .apply(Action::HoldAsA(Source::Reference));
    assert!(
        harness.state().comparison().progress().is_some(),
        "a job runs"
    );
    harness.run();
    // The Compare tab that opened with it took part of the viewport's height: the
    // reference of the first size is stale, and one of the size shown follows.
    super::wait_for_reference(&mut harness, false);
    let c = harness.state().comparison();
    let f = c.figures.as_ref().expect("figures");
    let interior = f.interior.expect("the interior figures");
    assert!(interior.pixels < f.diff.pixels, "edges are left out");
    eprintln!("the live frame against its f64 reference: {:?}", f.diff);
    // The live frame measures 2.1 against its 2×2 reference; without its specular term a
    // frame of this scene moves about 8 (`cli.rs`), so 4.5 fails it.
    assert!(f.diff.rmse > 0.0 && f.diff.rmse < 4.5, "{:?}", f.diff);
    assert!(f.params.is_empty(), "the reference is of the live scene");
    harness.get_by_label_contains("f64 reference (2×2 rays per pixel)");
    harness.get_by_label_contains("A is the f64 reference of this scene");
    // An edit: the reference is of the scene before it until it is computed again, which
    // starts by itself.
    let mut edited = harness.state().scene().clone();
    edited.background = [0.2, 0.3, 0.4];
    harness
        .state_mut()
        .apply(Action::Edit(Box::new(edited.clone())));
    harness.run();
    assert!(harness.state().comparison().a.as_ref().expect("A").stale);
    assert!(
        harness
            .query_by_label_contains("A is the f64 reference of this scene")
            .is_none()
    );
    let start = Instant::now();
    while harness.state().comparison().a.as_ref().expect("A").stale {
        assert!(start.elapsed() < Duration::from_mins(5), "not recomputed");
        std::thread::sleep(Duration::from_millis(100));
        harness.run();
    }
    let a = harness.state().comparison().a.as_ref().expect("A");
    assert_eq!(a.scene.background, edited.background, "of the edited scene");
    harness.run();
    assert!(harness.state().comparison().figures.is_some());
    // Another view: the same.
    let mut view = harness.state().view().clone();
    view.yaw_deg += 5.0;
    harness
        .state_mut()
        .apply(Action::SetView(Box::new(view.clone())));
    harness.run();
    assert!(harness.state().comparison().a.as_ref().expect("A").stale);
    harness.get_by_label_contains("recomputing it");
    while harness.state().comparison().a.as_ref().expect("A").stale {
        assert!(start.elapsed() < Duration::from_mins(5), "not recomputed");
        std::thread::sleep(Duration::from_millis(100));
        harness.run();
    }
    assert_eq!(
        harness
            .state()
            .comparison()
            .a
            .as_ref()
            .expect("A")
            .scene
            .camera,
        view
    );
}

#[test]
fn an_idle_editor_with_a_comparison_the_shader_window_and_watching_renders_nothing() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("watch-idle");
    let (path, _) = preset_with_texture(&dir, [120, 90, 60]);
    open_watching(&mut harness, &path, true);
    harness.state_mut().apply(Action::HoldAsA(Source::Held));
    harness
        .state_mut()
        .apply(Action::CompareMode(Mode::Difference));
    harness.get_by_label("Shader…").click();
    harness.run();
    // Let the frame timings and the figures settle, and the overlay turn to "idle" (one
    // window frame, no scene frame, a second after the last one).
    for _ in 0..10 {
        std::thread::sleep(Duration::from_millis(20));
        harness.run();
    }
    std::thread::sleep(lightlab::app::viewport::frame::IDLE_AFTER + Duration::from_millis(50));
    harness.run();
    let rendered = harness
        .state()
        .viewport()
        .expect("viewport")
        .frames_rendered;
    let measured = harness.state().comparison().measured_frame;
    for i in 0..20 {
        harness.step();
        let v = harness.state().viewport().expect("viewport");
        assert_eq!(v.frames_rendered, rendered, "a frame on idle step {i}");
        assert_eq!(harness.state().comparison().measured_frame, measured);
    }
    assert!(
        !harness.ctx.has_requested_repaint(),
        "nothing asks for another frame"
    );
}

#[test]
fn a_preset_changed_on_disk_shown_as_a_can_be_taken_from_the_compare_window() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("watch-take");
    let path = dir.join("scene.ron");
    preset::save(&preset::default_scene(), &path).expect("save");
    open(&mut harness, &path);
    select(&mut harness, "Point light 0");
    slide(&mut harness, "Diffuse intensity", 4.0);
    let mine = harness.state().scene().clone();
    harness.state_mut().apply(Action::SetSplit(0.95));
    let mut theirs = preset::default_scene();
    theirs.materials[0].shininess = 5.0;
    preset::save(&theirs, &path).expect("save theirs");
    harness.state_mut().apply(changed(&path, Kind::Preset));
    harness.run();
    harness.get_by_label("Compare").click();
    harness.run();
    assert_eq!(
        harness.state().comparison().split,
        0.5,
        "a new A starts in the middle"
    );
    harness.get_by_label("Take A: reload scene.ron").click();
    harness.run();
    assert_eq!(harness.state().scene(), &theirs);
    assert!(!harness.state().is_dirty());
    assert!(
        !harness.state().comparison().active(),
        "A is taken: nothing to compare"
    );
    harness.state_mut().apply(Action::Undo);
    assert_eq!(harness.state().scene(), &mine);
}
