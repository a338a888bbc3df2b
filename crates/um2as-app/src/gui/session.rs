//! The runtime data: the open trial, its model, the joint choice and the last analysis. None
//! of it is persisted.

use super::analysed::Analysed;
use super::choice::JointChoice;
use super::figure::Figure;
use super::model_pick::{self, ModelFit};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use um2as_core::model::BodyModel;
use um2as_core::trial::Trial;

/// Where the open trial came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    /// The built-in demo (`um2as_genmark::demo::gait_trial`).
    Demo,
    /// A file.
    File(PathBuf),
    /// Made by the program itself (tests, benchmarks).
    Memory(String),
}

/// An open trial and what was done with it.
#[derive(Clone, Debug)]
pub struct Session {
    /// Where it came from.
    pub source: Source,
    /// The markers.
    pub trial: Arc<Trial>,
    /// The body model, `None` when no built-in model fits and none was chosen.
    pub model: Option<Arc<BodyModel>>,
    /// How each built-in model fits the trial.
    pub fits: Vec<ModelFit>,
    /// What to draw.
    pub figure: Figure,
    /// The choice for the next Calculate.
    pub choice: JointChoice,
    /// The last Calculate's result.
    pub analysed: Option<Arc<Analysed>>,
}

impl Session {
    /// A session on `trial` with `model`, or the first built-in model that fits when `None`.
    pub fn new(source: Source, trial: Trial, model: Option<BodyModel>) -> Self {
        let fits = model_pick::fits(&trial);
        let model = model.or_else(|| model_pick::pick(&trial).0);
        let mut s = Self {
            source,
            figure: Figure::new(None, &trial),
            trial: Arc::new(trial),
            model: None,
            fits,
            choice: JointChoice::default(),
            analysed: None,
        };
        if let Some(m) = model {
            s.set_model(m);
        }
        s
    }

    /// Uses `model` from now on: every joint chosen again, the last analysis dropped.
    pub fn set_model(&mut self, model: BodyModel) {
        self.figure = Figure::new(Some(&model), &self.trial);
        self.choice = JointChoice::all(&model);
        self.model = Some(Arc::new(model));
        self.analysed = None;
    }

    /// The file it came from.
    pub fn path(&self) -> Option<&Path> {
        match &self.source {
            Source::File(p) => Some(p),
            Source::Demo | Source::Memory(_) => None,
        }
    }

    /// A short name for the status bar and the window title.
    pub fn name(&self) -> String {
        match &self.source {
            Source::Demo => "demo".into(),
            Source::File(p) => p.file_name().map_or_else(
                || p.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            ),
            Source::Memory(name) => name.clone(),
        }
    }

    /// The trial's frame number of frame index `frame` (files number from their first frame).
    pub fn frame_number(&self, frame: usize) -> u64 {
        u64::from(self.trial.first_frame()) + frame as u64
    }
}
