//! The status bar: what Calculate still needs, the last message (errors in plain words), and
//! what is open.

use super::readiness::Missing;

/// How a message reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tone {
    /// Something done.
    Info,
    /// Something to know (e.g. no model fits).
    Warning,
    /// Something failed.
    Error,
}

/// The last message.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Status {
    message: Option<(Tone, String)>,
}

impl Status {
    /// Shows `text`.
    pub fn set(&mut self, tone: Tone, text: impl Into<String>) {
        self.message = Some((tone, text.into()));
    }

    /// Shows nothing.
    pub fn clear(&mut self) {
        self.message = None;
    }

    /// The message.
    pub fn message(&self) -> Option<(Tone, &str)> {
        self.message.as_ref().map(|(t, s)| (*t, s.as_str()))
    }
}

/// What the status bar shows besides the message.
#[derive(Clone, Debug, Default)]
pub struct StatusView<'a> {
    /// What Calculate still needs.
    pub missing: &'a [Missing],
    /// A Calculate is running.
    pub busy: bool,
    /// The open trial, e.g. `demo · whole-body · 600 frames at 100 Hz`.
    pub about: String,
}

/// The text of the "needs" part, e.g. `Calculate needs: no joint selected`.
pub fn needs_text(missing: &[Missing]) -> Option<String> {
    if missing.is_empty() {
        return None;
    }
    const SHOWN: usize = 2;
    let mut parts: Vec<String> = missing
        .iter()
        .take(SHOWN)
        .map(ToString::to_string)
        .collect();
    if missing.len() > SHOWN {
        parts.push(format!("and {} more (see Joints)", missing.len() - SHOWN));
    }
    Some(format!("Calculate needs: {}", parts.join("; ")))
}

/// Draws the status bar.
pub fn status_ui(ui: &mut egui::Ui, status: &Status, view: &StatusView<'_>) {
    egui::Sides::new().shrink_left().truncate().show(
        ui,
        |ui| {
            if view.busy {
                ui.spinner();
                ui.label("Calculating…");
                ui.separator();
            }
            if let Some(text) = needs_text(view.missing) {
                ui.colored_label(ui.visuals().warn_fg_color, text);
                ui.separator();
            }
            if let Some((tone, text)) = status.message() {
                let color = match tone {
                    Tone::Info => ui.visuals().text_color(),
                    Tone::Warning => ui.visuals().warn_fg_color,
                    Tone::Error => ui.visuals().error_fg_color,
                };
                ui.colored_label(color, text);
            }
        },
        |ui| {
            ui.weak(&view.about);
        },
    );
}
