//! Playback of a trial: a position in frames, advanced by a given `dt` (never read from a
//! clock), after rerun's `TimeControl`.

use serde::{Deserialize, Serialize};

/// How playback runs; persisted with the [`super::Settings`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlaybackSettings {
    /// Speed relative to real time (1 = the trial's own rate).
    pub speed: f64,
    /// Start again at the first frame after the last.
    pub looping: bool,
}

impl Default for PlaybackSettings {
    fn default() -> Self {
        Self {
            speed: 1.0,
            looping: true,
        }
    }
}

impl PlaybackSettings {
    /// Slowest speed offered.
    pub const MIN_SPEED: f64 = 0.05;
    /// Fastest speed offered.
    pub const MAX_SPEED: f64 = 10.0;
}

/// Where playback is in a trial of `frames` frames at `rate_hz`, and whether it runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Playback {
    frames: usize,
    rate_hz: f64,
    /// Position in frames from frame index 0; the shown frame is its integer part.
    position: f64,
    playing: bool,
}

impl Default for Playback {
    fn default() -> Self {
        Self::new(0, 1.0)
    }
}

impl Playback {
    /// Paused at the first frame of a trial of `frames` frames at `rate_hz`.
    pub fn new(frames: usize, rate_hz: f64) -> Self {
        let rate_hz = if rate_hz.is_finite() && rate_hz > 0.0 {
            rate_hz
        } else {
            1.0
        };
        Self {
            frames,
            rate_hz,
            position: 0.0,
            playing: false,
        }
    }

    /// The shown frame (0-based index into the trial).
    pub fn frame(&self) -> usize {
        (self.position.max(0.0) as usize).min(self.frames.saturating_sub(1))
    }

    /// Number of frames of the trial.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// True while running.
    pub fn is_playing(&self) -> bool {
        self.playing
    }

    /// Starts running; from the first frame when paused on the last.
    pub fn play(&mut self) {
        if self.frames < 2 {
            return;
        }
        if self.frame() + 1 >= self.frames {
            self.position = 0.0;
        }
        self.playing = true;
    }

    /// Stops running, keeping the frame.
    pub fn pause(&mut self) {
        self.playing = false;
        self.position = self.frame() as f64;
    }

    /// Play when paused, pause when playing.
    pub fn toggle(&mut self) {
        if self.playing {
            self.pause()
        } else {
            self.play()
        }
    }

    /// Pauses and moves `by` frames (negative: back), stopping at either end.
    pub fn step(&mut self, by: i64) {
        self.pause();
        let target = (self.frame() as i64).saturating_add(by);
        self.seek(target.max(0) as usize);
    }

    /// Shows `frame` (clamped to the trial), keeping the running state.
    pub fn seek(&mut self, frame: usize) {
        self.position = frame.min(self.frames.saturating_sub(1)) as f64;
    }

    /// Advances by `dt` seconds of wall time at `settings.speed`: wraps to the start when
    /// looping, else stops on the last frame. Returns true when the frame changed.
    pub fn advance(&mut self, dt: f64, settings: &PlaybackSettings) -> bool {
        if !self.playing || self.frames == 0 || !(dt.is_finite() && dt > 0.0) {
            return false;
        }
        let before = self.frame();
        let speed = settings
            .speed
            .clamp(PlaybackSettings::MIN_SPEED, PlaybackSettings::MAX_SPEED);
        self.position += dt * self.rate_hz * speed;
        let end = self.frames as f64;
        if self.position >= end {
            if settings.looping {
                self.position %= end;
            } else {
                self.position = end - 1.0;
                self.playing = false;
            }
        }
        self.frame() != before
    }
}
