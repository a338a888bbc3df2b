//! Cameras for drawing: the orbiting 3-D view and the three orthographic anatomical views.
//! This maps lab points to the screen for painting; it computes nothing about the body.
//!
//! Lab frame (see `um2as_core`'s Conventions): x anterior, y up, z to the subject's right.

use egui::{Pos2, Rect, Vec2, pos2};
use glam::camera::rh::{proj::opengl, view::look_at_mat4};
use glam::{Mat4, Vec3, Vec4Swizzles as _};
use serde::{Deserialize, Serialize};

/// The 3-D view's camera: it orbits a target (the subject), zooms and pans.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OrbitCamera {
    /// Angle about the vertical, radians; 0 looks from the front (+x), π/2 from the right (+z).
    pub yaw: f32,
    /// Elevation above the horizontal, radians.
    pub pitch: f32,
    /// Magnification; 1 fits the subject.
    pub zoom: f32,
    /// Shift of the target in the view plane, in subject sizes (right, up).
    pub pan: [f32; 2],
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            yaw: 0.9,
            pitch: 0.25,
            zoom: 1.0,
            pan: [0.0, 0.0],
        }
    }
}

/// Vertical field of view of the 3-D view, radians.
const FOV_Y: f32 = 0.6;

impl OrbitCamera {
    /// Orbits by a drag of `delta` points.
    pub fn orbit(&mut self, delta: Vec2) {
        self.yaw -= delta.x * 0.01;
        self.pitch = (self.pitch + delta.y * 0.01).clamp(-1.5, 1.5);
    }

    /// Zooms by a scroll of `delta` points (positive: closer).
    pub fn zoom_by(&mut self, delta: f32) {
        self.zoom = (self.zoom * (delta * 0.002).exp()).clamp(0.1, 20.0);
    }

    /// Pans by a drag of `delta` points in a view `height` points tall.
    pub fn pan_by(&mut self, delta: Vec2, height: f32) {
        let k = 1.0 / (self.zoom * height.max(1.0));
        self.pan[0] -= delta.x * k;
        self.pan[1] += delta.y * k;
    }

    /// The projection onto `rect` of a subject of `size` (lab units) around `target`.
    pub fn projection(&self, rect: Rect, target: Vec3, size: f32) -> Projection {
        let size = size.max(f32::EPSILON);
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let back = Vec3::new(cp * cy, sp, cp * sy);
        let right = Vec3::Y.cross(back).normalize_or_zero();
        let up = back.cross(right);
        let target = target + (right * self.pan[0] + up * self.pan[1]) * size;
        let distance = 0.75 * size / (FOV_Y / 2.0).tan() / self.zoom;
        let eye = target + back * distance;
        let aspect = rect.width().max(1.0) / rect.height().max(1.0);
        let near = distance * 0.05;
        let view = look_at_mat4(eye, target, Vec3::Y);
        let proj = opengl::perspective(FOV_Y, aspect, near, distance * 10.0 + size);
        Projection {
            clip_from_lab: proj * view,
            rect,
        }
    }
}

/// The three anatomical planes, each seen orthographically.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anatomical {
    /// Seen from the front: the subject's right on the viewer's left.
    Frontal,
    /// Seen from the subject's right: walking to the viewer's right.
    Sagittal,
    /// Seen from above: anterior up, the subject's right to the viewer's right.
    Horizontal,
}

impl Anatomical {
    /// All three, in the order shown.
    pub const ALL: [Self; 3] = [Self::Frontal, Self::Sagittal, Self::Horizontal];

    /// The panel's title.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Frontal => "Frontal",
            Self::Sagittal => "Sagittal",
            Self::Horizontal => "Horizontal",
        }
    }

    /// Where the panel is seen from.
    pub const fn seen_from(self) -> &'static str {
        match self {
            Self::Frontal => "from the front",
            Self::Sagittal => "from the right",
            Self::Horizontal => "from above",
        }
    }

    /// The orthographic projection onto `rect` of a subject of `size` around `target`.
    pub fn projection(self, rect: Rect, target: Vec3, size: f32) -> Projection {
        let size = size.max(f32::EPSILON);
        let (back, up) = match self {
            Self::Frontal => (Vec3::X, Vec3::Y),
            Self::Sagittal => (Vec3::Z, Vec3::Y),
            Self::Horizontal => (Vec3::Y, Vec3::X),
        };
        let eye = target + back * (2.0 * size);
        let half_h = 0.6 * size;
        let half_w = half_h * rect.width().max(1.0) / rect.height().max(1.0);
        let view = look_at_mat4(eye, target, up);
        let proj = opengl::orthographic(-half_w, half_w, -half_h, half_h, 0.0, 4.0 * size);
        Projection {
            clip_from_lab: proj * view,
            rect,
        }
    }
}

/// Lab points to screen points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    clip_from_lab: Mat4,
    rect: Rect,
}

impl Projection {
    /// The screen point of a lab point; `None` behind the camera or not finite.
    pub fn project(&self, point_in_lab: Vec3) -> Option<Pos2> {
        let clip = self.clip_from_lab * point_in_lab.extend(1.0);
        if clip.w <= f32::EPSILON || !clip.is_finite() {
            return None;
        }
        let ndc = clip.xy() / clip.w;
        let c = self.rect.center();
        Some(pos2(
            c.x + ndc.x * self.rect.width() / 2.0,
            c.y - ndc.y * self.rect.height() / 2.0,
        ))
    }
}
