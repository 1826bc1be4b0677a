//! The smoke run's script: what it measures, in order.
//!
//! 1. Once nothing waits to be built (the figure `ready_ms`), window frames drawing part of
//!    the window: nothing (the floor: egui and presenting an
//!    empty window), the panels, the panels and the viewport's last frame, everything (the
//!    idle view's refinement held, so that the viewport shows its last frame); then
//!    everything with a new scene frame each time (the steady frame).
//! 2. Three drags, one edit a frame as a gesture: a slider (the first point light's diffuse
//!    level), a gizmo handle (its position), the camera (the view turns).
//! 3. Every action that may build something new (lights added, duplicated, removed, the
//!    output, each debug view and view transform, the light range and clipping overlay,
//!    MSAA, each tool opened, each built-in preset loaded), each followed until no pipeline
//!    waits (or for at most 24 frames): the longest interval between two updates after it
//!    is its figure.

use crate::app::action::{Action, Decision, LightRange, Window};
use crate::app::document::LightId;
use crate::scene::{Camera, DebugView, OutputEncoding, Scene, ViewTransform};

/// What a window frame draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "four independent switches, one per part of the window"
)]
pub struct Parts {
    /// The side panels.
    pub panels: bool,
    /// The viewport's frame (its last one, unless `render_each`).
    pub viewport: bool,
    /// What goes over the viewport: helpers, gizmo, legend, the figures.
    pub overlays: bool,
    /// A new scene frame every window frame.
    pub render_each: bool,
}

impl Parts {
    /// The whole window, the scene rendered only when something changed.
    pub const ALL: Self = Self {
        panels: true,
        viewport: true,
        overlays: true,
        render_each: false,
    };
    /// The empty window.
    const NOTHING: Self = Self {
        panels: false,
        viewport: false,
        overlays: false,
        render_each: false,
    };
}

/// A scripted drag.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drag {
    /// The first point light's diffuse level, up and down (the editor re-shades that light).
    Slider,
    /// The first point light moved along x, as its gizmo's arrow does.
    Gizmo,
    /// The view turned left and right (every frame a full one).
    Camera,
}

impl Drag {
    /// Its name in the figures.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Slider => "slider",
            Self::Gizmo => "gizmo",
            Self::Camera => "camera",
        }
    }

    /// The edit on the drag's frame `k`, from the scene and view before the run.
    #[must_use]
    pub fn edit(self, scene: &Scene, view: &Camera, k: u64) -> Option<Action> {
        let wave = (k as f32 * 0.3).sin();
        match self {
            Self::Slider => {
                let mut s = scene.clone();
                let light = s.point_lights.first_mut()?;
                light.colors.diffuse = [0.5 + 0.05 * (k % 20) as f32; 3];
                Some(Action::Edit(Box::new(s)))
            }
            Self::Gizmo => {
                let mut s = scene.clone();
                let light = s.point_lights.first_mut()?;
                light.position[0] += 0.3 * wave;
                Some(Action::Edit(Box::new(s)))
            }
            Self::Camera => {
                let mut v = view.clone();
                v.yaw_deg += 4.0 * wave;
                Some(Action::SetView(Box::new(v)))
            }
        }
    }
}

/// One step of the script.
#[derive(Debug)]
pub enum Task {
    /// `frames` window frames drawing `parts`; the figure `name` is their median (their mean
    /// with a scene frame each).
    Frames {
        name: &'static str,
        parts: Parts,
        frames: u64,
    },
    /// A drag until the viewport showed this many of its edits.
    Drag(Drag, u64),
    /// These actions, then frames until nothing waits: the longest is the figure `name`.
    Act {
        name: &'static str,
        actions: Vec<Action>,
    },
    /// These actions, then a few frames, measured by no figure (putting the scene back
    /// between actions).
    Quietly(Vec<Action>),
    /// Frames until no pipeline waits to be built or made ready (for at most 30 s): the
    /// figure `ready_ms`, from the first frame on.
    Ready,
}

/// The edits the drags show.
const DRAG_UPDATES: u64 = 24;

/// The script for `scene` seen from `view`, with `steady` full frames; `actions`: with the
/// actions of step 3.
#[must_use]
pub fn script(scene: &Scene, view: &Camera, steady: u64, actions: Actions) -> Vec<Task> {
    // The parts' frames (each a median) are half the steady ones.
    let part = (steady / 2).clamp(6, 20);
    let frames = |name, parts| Task::Frames {
        name,
        parts,
        frames: part,
    };
    let mut tasks = vec![
        Task::Ready,
        Task::Frames {
            name: "steady",
            parts: Parts {
                render_each: true,
                ..Parts::ALL
            },
            frames: steady,
        },
        frames("floor", Parts::NOTHING),
        frames(
            "panels",
            Parts {
                panels: true,
                ..Parts::NOTHING
            },
        ),
        frames(
            "viewport",
            Parts {
                overlays: false,
                ..Parts::ALL
            },
        ),
        frames("still", Parts::ALL),
    ];
    let back = || Task::Quietly(vec![Action::Edit(Box::new(scene.clone()))]);
    for drag in [Drag::Slider, Drag::Gizmo, Drag::Camera] {
        tasks.push(Task::Drag(drag, DRAG_UPDATES));
        tasks.push(back());
    }
    tasks.push(Task::Quietly(vec![Action::SetView(Box::new(view.clone()))]));
    match actions {
        Actions::None => {}
        Actions::Every => tasks.extend(each_action(scene, &back)),
        Actions::OneOfEachKind => {
            // The chosen actions, the frames measuring each, and the undoing of any chosen
            // since the last (one undoing may follow several actions).
            let mut kept = false;
            let mut undo = false;
            tasks.extend(each_action(scene, &back).into_iter().filter(|t| match t {
                Task::Act { name, .. } => {
                    kept = ONE_OF_EACH_KIND.contains(name);
                    undo |= kept;
                    kept
                }
                Task::Quietly(_) => std::mem::take(&mut undo),
                _ => kept,
            }));
        }
    }
    tasks
}

/// Which actions a smoke run takes (`LIGHTLAB_SMOKE_ACTIONS`: `0`, `kinds`, or every one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Actions {
    /// None: frames and drags only (`0`).
    None,
    /// One of each kind (`kinds`): a light added, a spotlight, the output, a debug view, a
    /// view transform, the light range, a tool, the heaviest built-in preset.
    OneOfEachKind,
    /// Every one.
    Every,
}

impl Actions {
    /// What the environment asks for.
    #[must_use]
    pub fn from_env() -> Self {
        match std::env::var("LIGHTLAB_SMOKE_ACTIONS").as_deref() {
            Ok("0") => Self::None,
            Ok("kinds") => Self::OneOfEachKind,
            _ => Self::Every,
        }
    }
}

/// The actions of [`Actions::OneOfEachKind`].
const ONE_OF_EACH_KIND: [&str; 8] = [
    "add point",
    "add spot",
    "gamma-correct",
    "debug attenuation",
    "transform aces",
    "light range",
    "open shader",
    "preset many lights",
];

/// Every action a user takes that may need something new built, each undone after.
fn each_action(scene: &Scene, back: &dyn Fn() -> Task) -> Vec<Task> {
    let act = |name, actions| Task::Act { name, actions };
    let with = |change: &dyn Fn(&mut Scene)| {
        let mut s = scene.clone();
        change(&mut s);
        Action::Edit(Box::new(s))
    };
    let first_point = || Action::Select(LightId::Point(0).into());
    let mut tasks = vec![
        act("add point", vec![Action::AddPointLight]),
        back(),
        act("add spot", vec![Action::AddSpotLight]),
        back(),
    ];
    if !scene.point_lights.is_empty() {
        tasks.extend([
            act("duplicate", vec![first_point(), Action::DuplicateLight]),
            back(),
            act("remove", vec![first_point(), Action::RemoveLight]),
            back(),
        ]);
    }
    tasks.push(act(
        "gamma-correct",
        vec![with(&|s| {
            s.render.output.encoding = OutputEncoding::GammaCorrect;
        })],
    ));
    tasks.push(back());
    for view in DebugView::ALL.into_iter().filter(|v| *v != DebugView::Full) {
        let name = match view {
            DebugView::Ambient => "debug ambient",
            DebugView::Diffuse => "debug diffuse",
            DebugView::Specular => "debug specular",
            DebugView::Attenuation => "debug attenuation",
            DebugView::SpotIntensity => "debug spot intensity",
            DebugView::Full | DebugView::Normals => "debug normals",
        };
        tasks.push(act(name, vec![with(&|s| s.render.debug_view = view)]));
    }
    tasks.push(back());
    for transform in ViewTransform::ALL
        .into_iter()
        .filter(|t| *t != ViewTransform::Clamp)
    {
        let name = match transform {
            ViewTransform::LearnOpenGl => "transform learnopengl",
            ViewTransform::Reinhard => "transform reinhard",
            ViewTransform::Aces => "transform aces",
            ViewTransform::Agx => "transform agx",
            ViewTransform::KhronosNeutral => "transform neutral",
            ViewTransform::FalseColour | ViewTransform::Clamp => "transform false colour",
        };
        tasks.push(act(
            name,
            vec![with(&|s| s.render.output.view_transform = transform)],
        ));
    }
    tasks.push(back());
    // A first object of another material, whose flat maps need a shader of their own.
    if !scene.objects.is_empty() {
        tasks.push(act(
            "material of its own",
            vec![with(&|s| {
                s.materials.push(crate::scene::Material {
                    name: "smoke flat".into(),
                    diffuse_map: crate::scene::Map::Flat([0.6, 0.3, 0.2]),
                    specular_map: crate::scene::Map::Flat([0.5; 3]),
                    ..crate::scene::Material::default()
                });
                s.objects[0].material = "smoke flat".into();
            })],
        ));
        tasks.push(back());
        // The brick normal map on the first material: tangent frames and a fourth map, a
        // shader of its own.
        tasks.push(act(
            "normal map",
            vec![with(&|s| {
                s.materials[0].normal_map =
                    crate::scene::Map::Builtin(crate::scene::BuiltinTexture::BrickNormal);
            })],
        ));
        tasks.push(back());
    }
    tasks.extend(light_range_actions());
    // From the preset's count (4 by default) to 1 and back.
    for (name, samples) in [("msaa 1", 1), ("msaa 4", 4)] {
        tasks.push(act(name, vec![with(&|s| s.render.msaa = samples)]));
    }
    tasks.push(back());
    tasks.extend(tool_and_preset_actions(back));
    tasks
}

/// Light range and clipping overlay on, each measured in its own frames, then off.
fn light_range_actions() -> Vec<Task> {
    let mut tasks = Vec::new();
    for (name, measure, clipping) in [
        ("light range", true, false),
        ("clipping overlay", false, true),
    ] {
        tasks.push(Task::Act {
            name,
            actions: vec![Action::ShowLightRange(LightRange {
                measure,
                clipping,
                ..LightRange::default()
            })],
        });
        // Its frames read the light back: their own steady cost.
        tasks.push(steady_of(name));
        tasks.push(Task::Quietly(vec![Action::ShowLightRange(
            LightRange::default(),
        )]));
    }
    tasks
}

/// Each tool opened (and closed), each other built-in preset loaded (its own frames
/// measured, the scene put back after).
fn tool_and_preset_actions(back: &dyn Fn() -> Task) -> Vec<Task> {
    let act = |name, actions| Task::Act { name, actions };
    let mut tasks = Vec::new();
    for (name, window) in [
        ("open compare", Window::Compare),
        ("open quality", Window::Quality),
        ("open shader", Window::Shader),
        ("open messages", Window::Messages),
    ] {
        tasks.push(act(name, vec![Action::Show(window, true)]));
        tasks.push(Task::Quietly(vec![Action::Show(window, false)]));
    }
    for preset in crate::scene::preset::BUILTIN_PRESETS.iter().skip(1) {
        let name = preset_task_name(preset.name);
        tasks.push(act(
            name,
            vec![
                Action::OpenBuiltin(preset.name),
                Action::Confirm(Decision::Discard),
            ],
        ));
        tasks.push(steady_of(name));
        tasks.push(back());
    }
    tasks
}

/// Full frames of the scene action `name` left, back to back: its own steady cost (a
/// heavier scene's frames are its own, not a freeze).
fn steady_of(name: &'static str) -> Task {
    Task::Frames {
        name,
        parts: Parts {
            render_each: true,
            ..Parts::ALL
        },
        frames: 6,
    }
}

/// The figure of loading a built-in preset: "preset desert".
fn preset_task_name(name: &str) -> &'static str {
    match name {
        "desert" => "preset desert",
        "factory" => "preset factory",
        "horror" => "preset horror",
        "biochemical_lab" => "preset biochemical lab",
        "many_lights" => "preset many lights",
        "floor" => "preset floor",
        "material_ball" => "preset material ball",
        "brick_wall" => "preset brick wall",
        _ => "preset load",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One of each kind: the eight actions, each followed by its undoing before the next.
    #[test]
    fn one_of_each_kind_undoes_each_action_before_the_next() {
        let scene = crate::scene::preset::default_scene();
        let tasks = script(&scene, &scene.camera, 8, Actions::OneOfEachKind);
        let mut acts = Vec::new();
        let mut undone = true;
        for t in &tasks[tasks
            .iter()
            .position(|t| matches!(t, Task::Act { .. }))
            .expect("actions")..]
        {
            match t {
                Task::Act { name, .. } => {
                    assert!(undone, "{name} follows an action not undone");
                    acts.push(*name);
                    undone = false;
                }
                Task::Quietly(_) => undone = true,
                _ => {}
            }
        }
        assert!(undone, "the last action is undone");
        assert_eq!(acts, ONE_OF_EACH_KIND);
    }

    /// Each built-in preset's load is a figure of its own in the window's table.
    #[test]
    fn every_preset_load_has_its_own_name() {
        let names: Vec<&str> = crate::scene::preset::BUILTIN_PRESETS
            .iter()
            .skip(1)
            .map(|p| preset_task_name(p.name))
            .collect();
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "{names:?}");
        assert!(!names.contains(&"preset load"), "{names:?}");
    }
}
