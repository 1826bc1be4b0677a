//! Where the tools stand: the viewport and the Compare, Quality, Shader and Messages tools
//! as tabs of one dock (egui_dock's [`DockState`]). A tool opens as a tab below the
//! viewport (beside the other open tools), and the user may drag any tool tab beside the
//! viewport, into another group, or out into a floating window (or right-click it: Eject);
//! closing its tab closes the tool. Which tools are open is the editor's
//! (`action::Windows`, changed by actions); where they stand is the window's, like a
//! panel's width: the dock changes it itself while the user drags, and it is saved with the
//! window's state (eframe's storage, beside the session in the data folder).
//!
//! egui_dock rather than egui_tiles: its tabs, drop zones, floating windows and tab menus
//! are what a tool dock needs out of the box, and its state serialises as it is; egui_tiles
//! leaves the tab bar and the drag behaviour to the app.

use egui_dock::{DockState, NodeIndex};
use serde::{Deserialize, Serialize};

use crate::app::action::{Action, Window, Windows};

/// A tab of the dock.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Tab {
    /// The 3D viewport (never closed, never floating).
    Viewport,
    /// A tool: Compare, Quality, Shader or Messages.
    Tool(Window),
}

/// The tools that live in the dock.
pub const DOCKED: [Window; 4] = [
    Window::Compare,
    Window::Quality,
    Window::Shader,
    Window::Messages,
];

/// The key of the layout in eframe's storage.
const STORAGE_KEY: &str = "lightlab dock";

/// How much of the height the viewport keeps when the first tool opens below it.
pub const VIEWPORT_SHARE: f32 = 0.64;

/// The arrangement of the viewport and the open tools.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Layout(pub DockState<Tab>);

impl Default for Layout {
    fn default() -> Self {
        Self(DockState::new(vec![Tab::Viewport]))
    }
}

impl PartialEq for Layout {
    /// The same tabs in the same groups (sizes and positions aside).
    fn eq(&self, other: &Self) -> bool {
        let groups = |l: &Self| -> Vec<Vec<Tab>> {
            l.0.iter_leaves()
                .map(|(_, leaf)| leaf.tabs.clone())
                .collect()
        };
        groups(self) == groups(other)
    }
}

impl Layout {
    /// Whether `tool` is open (has a tab).
    #[must_use]
    pub fn is_open(&self, tool: Window) -> bool {
        self.0.find_tab(&Tab::Tool(tool)).is_some()
    }

    /// Opens `tool` (brings its tab to the front when it is open already): beside another
    /// open tool docked on the main surface, else in a new group below the viewport.
    pub fn open(&mut self, tool: Window) {
        let tab = Tab::Tool(tool);
        if let Some(path) = self.0.find_tab(&tab) {
            let _ = self.0.set_active_tab(path);
            return;
        }
        let tools_leaf = self
            .0
            .main_surface()
            .iter()
            .enumerate()
            .find(|(_, node)| {
                node.tabs()
                    .is_some_and(|tabs| tabs.iter().any(|t| matches!(t, Tab::Tool(_))))
            })
            .map(|(i, _)| NodeIndex(i));
        let tree = self.0.main_surface_mut();
        if let Some(leaf) = tools_leaf {
            tree[leaf].append_tab(tab);
            if let Some(path) = self.0.find_tab(&tab) {
                let _ = self.0.set_active_tab(path);
            }
        } else {
            let viewport = tree
                .find_tab(&Tab::Viewport)
                .map_or(NodeIndex::root(), |(node, _)| node);
            tree.split_below(viewport, VIEWPORT_SHARE, vec![tab]);
        }
    }

    /// Makes the tabs match the open tools: a tool opened (by the menu, a shortcut, an
    /// action) gets its tab, a closed one loses it.
    pub fn sync(&mut self, windows: &Windows) {
        for tool in DOCKED {
            match (windows.is_open(tool), self.is_open(tool)) {
                (true, false) => self.open(tool),
                (false, true) => self.close(tool),
                _ => {}
            }
        }
    }

    /// The actions that open the tools a restored layout shows.
    #[must_use]
    pub fn opening(&self) -> Vec<Action> {
        DOCKED
            .into_iter()
            .filter(|t| self.is_open(*t))
            .map(|t| Action::Show(t, true))
            .collect()
    }

    /// The layout eframe's storage kept (the last session's), made whole; the viewport
    /// alone without one.
    #[must_use]
    pub fn load(storage: Option<&dyn eframe::Storage>) -> Self {
        storage
            .and_then(|s| eframe::get_value::<Self>(s, STORAGE_KEY))
            .map(Self::repaired)
            .unwrap_or_default()
    }

    /// Keeps the layout in eframe's storage.
    pub fn save(&self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, STORAGE_KEY, self);
    }

    /// Closes `tool`'s tab, if it has one.
    pub fn close(&mut self, tool: Window) {
        if let Some(path) = self.0.find_tab(&Tab::Tool(tool)) {
            self.0.remove_tab(path);
        }
    }

    /// A layout read from a session, made whole: the viewport on the main surface exactly
    /// once, each tool at most once, only tools that dock (an older or edited session may
    /// lack or repeat a tab).
    #[must_use]
    pub fn repaired(self) -> Self {
        let mut seen = Vec::new();
        let mut state = self.0.filter_tabs(|t| {
            let keep = !seen.contains(t)
                && match t {
                    Tab::Viewport => true,
                    Tab::Tool(w) => DOCKED.contains(w),
                };
            seen.push(*t);
            keep
        });
        if state.main_surface().find_tab(&Tab::Viewport).is_none() {
            if let Some(path) = state.find_tab(&Tab::Viewport) {
                state.remove_tab(path);
            }
            let tree = state.main_surface_mut();
            if tree.is_empty() {
                *tree = egui_dock::Tree::new(vec![Tab::Viewport]);
            } else {
                tree.split_above(NodeIndex::root(), VIEWPORT_SHARE, vec![Tab::Viewport]);
            }
        }
        Self(state)
    }
}

/// The dock of the viewport and the tools, around `layout` (see `action::layout`); each
/// tab's body is `viewer`'s. A viewport alone has no tab bar (nothing to switch to).
pub fn show(
    ui: &mut egui::Ui,
    layout: &mut Layout,
    viewer: &mut impl egui_dock::TabViewer<Tab = Tab>,
) {
    for (_, node) in layout.0.iter_all_nodes_mut() {
        if let Some(leaf) = node.get_leaf_mut() {
            leaf.tab_bar_hidden = leaf.tabs == [Tab::Viewport];
        }
    }
    let mut style = egui_dock::Style::from_egui(ui.style());
    style.tab_bar.fill_tab_bar = true;
    egui_dock::DockArea::new(&mut layout.0)
        .id(egui::Id::unique("dock"))
        .style(style)
        .hidable_tab_bars(true)
        .show_leaf_close_all_buttons(false)
        .show_leaf_collapse_buttons(false)
        .show_inside(ui, viewer);
    name_dividers(ui.ctx(), &layout.0);
}

/// Gives each divider between two groups an accessible name (egui_dock 0.22 leaves its
/// splitters unnamed, and a screen reader would announce a bare "splitter"): the widget
/// lying along the divider of each split is found among the pass's widgets by its place.
fn name_dividers(ctx: &egui::Context, state: &DockState<Tab>) {
    let lines: Vec<(egui::Rect, bool)> = state
        .iter_all_nodes()
        .filter_map(|(_, node)| match node {
            egui_dock::Node::Vertical(s) => {
                let y = s.rect.top() + s.rect.height() * s.fraction;
                Some((egui::Rect::from_x_y_ranges(s.rect.x_range(), y..=y), true))
            }
            egui_dock::Node::Horizontal(s) => {
                let x = s.rect.left() + s.rect.width() * s.fraction;
                Some((egui::Rect::from_x_y_ranges(x..=x, s.rect.y_range()), false))
            }
            _ => None,
        })
        .collect();
    if lines.is_empty() {
        return;
    }
    let dividers: Vec<(egui::Id, bool)> = ctx.viewport(|vp| {
        vp.this_pass
            .widgets
            .layers()
            .flat_map(|(_, widgets)| widgets.iter())
            .filter_map(|w| {
                let r = w.interact_rect;
                lines
                    .iter()
                    .find(|(line, across)| {
                        let c = r.center();
                        if *across {
                            (c.y - line.top()).abs() <= 1.0
                                && r.height() < 24.0
                                && r.width() >= line.width() * 0.9
                        } else {
                            (c.x - line.left()).abs() <= 1.0
                                && r.width() < 24.0
                                && r.height() >= line.height() * 0.9
                        }
                    })
                    .map(|(_, across)| (w.id, *across))
            })
            .collect()
    });
    for (id, across) in dividers {
        ctx.accesskit_node_builder(id, |node| {
            node.set_label(if across {
                "Resize the groups above and below"
            } else {
                "Resize the groups left and right"
            });
        });
    }
}

/// The title of a tab.
#[must_use]
pub const fn tab_title(tab: Tab) -> &'static str {
    match tab {
        Tab::Viewport => "Viewport",
        Tab::Tool(Window::Compare) => "Compare",
        Tab::Tool(Window::Quality) => "Quality",
        Tab::Tool(Window::Shader) => "Shader",
        Tab::Tool(Window::Messages) => "Messages",
        Tab::Tool(Window::Screenshot) => "Screenshot",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use eframe::Storage as _;

    #[test]
    fn tools_open_below_the_viewport_in_one_group_and_close() {
        let mut l = Layout::default();
        l.open(Window::Quality);
        l.open(Window::Compare);
        assert!(l.is_open(Window::Quality) && l.is_open(Window::Compare));
        let groups: Vec<Vec<Tab>> = l.0.iter_leaves().map(|(_, g)| g.tabs.clone()).collect();
        assert_eq!(
            groups,
            vec![
                vec![Tab::Viewport],
                vec![Tab::Tool(Window::Quality), Tab::Tool(Window::Compare)]
            ]
        );
        l.close(Window::Quality);
        l.close(Window::Compare);
        assert!(!l.is_open(Window::Quality));
        assert_eq!(l, Layout::default());
    }

    /// eframe's storage, in memory.
    #[derive(Default)]
    struct Memory(std::collections::HashMap<String, String>);

    impl eframe::Storage for Memory {
        fn get_string(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }

        fn set_string(&mut self, key: &str, value: String) {
            self.0.insert(key.to_owned(), value);
        }

        fn remove_string(&mut self, key: &str) {
            self.0.remove(key);
        }

        fn flush(&mut self) {}
    }

    #[test]
    fn the_layout_is_kept_in_the_windows_storage_and_reopens_its_tools() {
        let mut l = Layout::default();
        l.open(Window::Compare);
        l.open(Window::Messages);
        let mut storage = Memory::default();
        l.save(&mut storage);
        let back = Layout::load(Some(&storage));
        assert_eq!(back, l);
        assert_eq!(
            back.opening(),
            vec![
                Action::Show(Window::Compare, true),
                Action::Show(Window::Messages, true)
            ]
        );
        // Nothing kept, or something unreadable: the viewport alone.
        assert_eq!(Layout::load(None), Layout::default());
        storage.set_string(STORAGE_KEY, "(not a layout".to_owned());
        assert_eq!(Layout::load(Some(&storage)), Layout::default());
    }

    #[test]
    fn a_session_layout_round_trips_and_a_broken_one_is_repaired() {
        let mut l = Layout::default();
        l.open(Window::Shader);
        let text = ron::to_string(&l).expect("serialises");
        let back: Layout = ron::from_str(&text).expect("reads back");
        assert_eq!(back.repaired(), l);
        // No viewport, a tool twice, the screenshot dialog: made whole.
        let broken = Layout(DockState::new(vec![
            Tab::Tool(Window::Shader),
            Tab::Tool(Window::Shader),
            Tab::Tool(Window::Screenshot),
        ]));
        let fixed = broken.repaired();
        let tabs: Vec<Tab> = fixed.0.iter_all_tabs().map(|(_, t)| *t).collect();
        assert_eq!(tabs.len(), 2, "{tabs:?}");
        assert!(tabs.contains(&Tab::Viewport));
        assert!(fixed.is_open(Window::Shader));
    }
}
