//! PNG export of part of the window: ask the integration for a screenshot
//! ([`egui::ViewportCommand::Screenshot`]), crop it to the panel and write it atomically.

use crate::files;
use egui::{ColorImage, Rect};
use image::ImageEncoder as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};

#[derive(Debug)]
struct Pending {
    path: PathBuf,
    rect: Rect,
    pixels_per_point: f32,
    inputs: Vec<PathBuf>,
    requested: bool,
}

/// Screenshots asked for and not yet written.
#[derive(Debug)]
pub struct Exports {
    tx: Sender<Arc<ColorImage>>,
    rx: Receiver<Arc<ColorImage>>,
    pending: Option<Pending>,
}

impl Default for Exports {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self {
            tx,
            rx,
            pending: None,
        }
    }
}

impl Exports {
    /// Will write `rect` (points) of the window to `path`, never over one of `inputs`.
    pub fn request(
        &mut self,
        path: PathBuf,
        rect: Rect,
        pixels_per_point: f32,
        inputs: Vec<PathBuf>,
    ) {
        self.pending = Some(Pending {
            path,
            rect,
            pixels_per_point,
            inputs,
            requested: false,
        });
    }

    /// True while an export waits for its screenshot.
    pub fn is_pending(&self) -> bool {
        self.pending.is_some()
    }

    /// Call once per frame: asks for the screenshot a frame after [`Self::request`] (so that
    /// the dialog that asked is gone), and writes it once it came. Returns the outcome.
    pub fn poll(&mut self, ctx: &egui::Context) -> Option<Result<PathBuf, String>> {
        let pending = self.pending.as_mut()?;
        if !pending.requested {
            pending.requested = true;
            let (tx, repaint) = (self.tx.clone(), ctx.clone());
            ctx.send_viewport_cmd(egui::ViewportCommand::Screenshot(
                egui::ScreenshotCallback::new(move |image| {
                    let _ = tx.send(image);
                    repaint.request_repaint();
                }),
            ));
            return None;
        }
        let image = self.rx.try_recv().ok()?;
        let p = self.pending.take()?;
        let inputs: Vec<&Path> = p.inputs.iter().map(PathBuf::as_path).collect();
        Some(write_png(&image, p.rect, p.pixels_per_point, &p.path, &inputs).map(|()| p.path))
    }
}

/// Crops `image` to `rect` (points, at `pixels_per_point`) and writes it as PNG.
///
/// # Errors
/// A message naming the file when the region is empty or writing fails.
pub fn write_png(
    image: &ColorImage,
    rect: Rect,
    pixels_per_point: f32,
    path: &Path,
    inputs: &[&Path],
) -> Result<(), String> {
    let ppp = pixels_per_point.max(f32::EPSILON);
    let whole = Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(image.width() as f32, image.height() as f32) / ppp,
    );
    let rect = rect.intersect(whole);
    if !(rect.width() >= 1.0 && rect.height() >= 1.0) {
        return Err(format!(
            "{}: nothing to export (the panel is not on screen)",
            path.display()
        ));
    }
    let crop = image.region(&rect, Some(ppp));
    let (w, h) = (crop.width() as u32, crop.height() as u32);
    files::write_atomically(path, inputs, |out| {
        image::codecs::png::PngEncoder::new(out)
            .write_image(crop.as_raw(), w, h, image::ExtendedColorType::Rgba8)
            .map_err(std::io::Error::other)
    })
    .map_err(|e| e.to_string())
}
