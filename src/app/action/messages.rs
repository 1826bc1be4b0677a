//! What the editor tells the user: confirmations and errors, newest last.
//!
//! Every error a user can cause ends here (and nowhere else: it is handled once), shown in
//! the status bar and kept in a short history the user can open.

use std::time::{Duration, Instant};

/// How serious a message is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Something worked (a save, an export).
    Info,
    /// Something did not, but nothing was lost (a missing texture shown as a placeholder).
    Warning,
    /// Something failed (a broken preset, a failed save).
    Error,
}

/// One message.
#[derive(Clone, Debug)]
pub struct Message {
    /// How serious.
    pub level: Level,
    /// The text, naming the file where there is one.
    pub text: String,
    /// When it was said.
    pub at: Instant,
}

/// The most messages kept.
const KEEP: usize = 50;

/// The message log.
#[derive(Debug, Default)]
pub struct Messages {
    log: Vec<Message>,
}

impl Messages {
    /// Adds a message.
    pub fn push(&mut self, level: Level, text: impl Into<String>) {
        let text = text.into();
        match level {
            Level::Info => log::info!("{text}"),
            Level::Warning => log::warn!("{text}"),
            Level::Error => log::error!("{text}"),
        }
        self.log.push(Message {
            level,
            text,
            at: Instant::now(),
        });
        if self.log.len() > KEEP {
            self.log.remove(0);
        }
    }

    /// A confirmation.
    pub fn info(&mut self, text: impl Into<String>) {
        self.push(Level::Info, text);
    }

    /// A warning.
    pub fn warn(&mut self, text: impl Into<String>) {
        self.push(Level::Warning, text);
    }

    /// An error.
    pub fn error(&mut self, text: impl Into<String>) {
        self.push(Level::Error, text);
    }

    /// The newest message.
    #[must_use]
    pub fn latest(&self) -> Option<&Message> {
        self.log.last()
    }

    /// All kept messages, oldest first.
    #[must_use]
    pub fn all(&self) -> &[Message] {
        &self.log
    }

    /// Whether the newest message is younger than `age` (it is shown prominently then).
    #[must_use]
    pub fn fresh(&self, age: Duration) -> bool {
        self.latest().is_some_and(|m| m.at.elapsed() < age)
    }
}
