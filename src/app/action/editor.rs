//! The editor's state: everything an action changes, and nothing that draws.
//!
//! [`Editor`] holds the document, the view, the recent files, the settings, the questions
//! waiting for an answer and which windows are open. Every layer reads it; its fields are
//! private, so the only way to change it is [`Editor::apply`] (in `apply.rs`), except for
//! the message log, which anyone with something to say may write to.

use std::path::{Path, PathBuf};

use super::actions::{DiskChange, Replace, Window};
use super::messages::Messages;
use super::navigation::Navigation;
use super::session::Session;
use super::settings::ScreenshotSettings;
use crate::app::document::{self, Document, Origin, Selection};
use crate::scene::Scene;

/// The questions waiting for the user's answer.
#[derive(Debug, Default)]
pub struct Prompts {
    /// What waits for "discard the unsaved changes?".
    pub confirm: Option<Replace>,
    /// What carries on once a "Save" from that prompt has written the file.
    pub after_save: Option<Replace>,
    /// A crashed session's unsaved work, offered back.
    pub recovery: Option<Box<Session>>,
    /// The preset changed on disk while the document had unsaved edits.
    pub disk: Option<DiskChange>,
    /// The file's scene the user answered "keep mine" or "compare" to: the same scene on a
    /// later event (a second event of one save, a touch) does not ask again.
    pub answered: Option<Scene>,
}

/// Which of the editor's windows are open.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[expect(clippy::struct_excessive_bools, reason = "one flag per window")]
pub struct Windows {
    /// Export screenshot.
    pub screenshot: bool,
    /// The message log.
    pub messages: bool,
    /// The quick accuracy/cost report.
    pub quality: bool,
    /// The WGSL the scene runs.
    pub shader: bool,
    /// The A/B comparison.
    pub compare: bool,
}

impl Windows {
    /// Whether `window` is open.
    #[must_use]
    pub const fn is_open(&self, window: Window) -> bool {
        match window {
            Window::Screenshot => self.screenshot,
            Window::Messages => self.messages,
            Window::Quality => self.quality,
            Window::Shader => self.shader,
            Window::Compare => self.compare,
        }
    }

    pub(super) const fn set(&mut self, window: Window, open: bool) {
        match window {
            Window::Screenshot => self.screenshot = open,
            Window::Messages => self.messages = open,
            Window::Quality => self.quality = open,
            Window::Shader => self.shader = open,
            Window::Compare => self.compare = open,
        }
    }
}

/// The editor's state.
#[derive(Debug)]
pub struct Editor {
    pub(super) doc: Document,
    pub(super) nav: Navigation,
    pub(super) recent: Vec<PathBuf>,
    pub(super) screenshot: ScreenshotSettings,
    pub(super) prompts: Prompts,
    pub(super) windows: Windows,
    /// Use rfd's native dialogs (else the path field).
    pub(super) native_dialogs: bool,
    /// Follow saved files (View menu; default on). Ctrl+R works either way.
    pub(super) watching: bool,
    /// The user agreed to close (nothing unsaved, or discarded).
    pub(super) allow_close: bool,
    /// The message log: confirmations and errors.
    pub messages: Messages,
    /// A material's surface copied to paste onto another.
    pub(super) material_clipboard: Option<crate::scene::Material>,
}

impl Editor {
    /// The editor as `session` left it (`Session::default()`: the classic scene).
    #[must_use]
    pub fn restored(session: Session) -> Self {
        let origin = document::origin_of(session.path, session.builtin.as_deref());
        let selection = session
            .selected
            .unwrap_or_else(|| Selection::first(&session.scene));
        let doc = Document::restored(session.scene, session.saved, origin, selection);
        Self {
            doc,
            nav: Navigation::new(session.view, session.camera),
            recent: session.recent,
            screenshot: session.screenshot,
            prompts: Prompts::default(),
            windows: Windows::default(),
            native_dialogs: false,
            watching: true,
            allow_close: false,
            messages: Messages::default(),
            material_clipboard: None,
        }
    }

    /// The material surface copied to paste, if any.
    #[must_use]
    pub const fn material_clipboard(&self) -> Option<&crate::scene::Material> {
        self.material_clipboard.as_ref()
    }

    /// The document.
    #[must_use]
    pub const fn document(&self) -> &Document {
        &self.doc
    }

    /// The scene being edited.
    #[must_use]
    pub const fn scene(&self) -> &Scene {
        self.doc.scene()
    }

    /// The view and what is drawn over it.
    #[must_use]
    pub const fn navigation(&self) -> &Navigation {
        &self.nav
    }

    /// The scene as drawn: the document with the view camera.
    #[must_use]
    pub fn render_scene(&self) -> Scene {
        Scene {
            camera: self.nav.view.clone(),
            ..self.doc.scene().clone()
        }
    }

    /// Recently opened or saved presets, newest first.
    #[must_use]
    pub fn recent(&self) -> &[PathBuf] {
        &self.recent
    }

    /// The screenshot settings.
    #[must_use]
    pub const fn screenshot(&self) -> &ScreenshotSettings {
        &self.screenshot
    }

    /// The questions waiting for an answer.
    #[must_use]
    pub const fn prompts(&self) -> &Prompts {
        &self.prompts
    }

    /// Which windows are open.
    #[must_use]
    pub const fn windows(&self) -> &Windows {
        &self.windows
    }

    /// Whether file dialogs are the system's (else the path field).
    #[must_use]
    pub const fn native_dialogs(&self) -> bool {
        self.native_dialogs
    }

    /// Whether saved files are followed.
    #[must_use]
    pub const fn watching(&self) -> bool {
        self.watching
    }

    /// Whether the user agreed to close (nothing is asked any more).
    #[must_use]
    pub const fn allow_close(&self) -> bool {
        self.allow_close
    }

    /// The window title: the document's name and an unsaved mark.
    #[must_use]
    pub fn title(&self) -> String {
        let mark = if self.doc.is_dirty() {
            " (unsaved)"
        } else {
            ""
        };
        format!("lightlab — {}{mark}", self.doc.name())
    }

    /// The session as it is written: the document *as last saved* (unsaved changes live
    /// only in the recovery file, `with_unsaved`), its file, the view and the settings.
    #[must_use]
    pub fn session(&self, with_unsaved: bool) -> Session {
        Session {
            scene: if with_unsaved {
                self.doc.scene().clone()
            } else {
                self.doc.saved().clone()
            },
            saved: self.doc.saved().clone(),
            path: self.doc.path().map(Path::to_owned),
            builtin: match self.doc.origin() {
                Origin::Builtin(b) => Some(b.name.to_owned()),
                Origin::New | Origin::File(_) => None,
            },
            view: self.nav.view.clone(),
            camera: self.nav.control.clone(),
            selected: Some(if with_unsaved {
                self.doc.selection().clone()
            } else {
                self.doc.selection().clone().within(self.doc.saved())
            }),
            recent: self.recent.clone(),
            screenshot: self.screenshot.clone(),
        }
    }
}
