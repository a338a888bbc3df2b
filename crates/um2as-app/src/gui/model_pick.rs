//! Choosing a built-in model for a trial: the first whose markers the trial has all of.

use um2as_core::model::{BodyModel, builtin};
use um2as_core::trial::Trial;

/// How a built-in model fits a trial.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelFit {
    /// The model's name ([`builtin::NAMES`]).
    pub name: String,
    /// The model's markers the trial lacks, in the model's order.
    pub missing: Vec<String>,
}

impl ModelFit {
    /// The fit of `model` to `trial`.
    pub fn of(model: &BodyModel, trial: &Trial) -> Self {
        let missing = model
            .marker_labels()
            .into_iter()
            .filter(|l| trial.index_of(l).is_none())
            .collect();
        Self {
            name: model.name.clone(),
            missing,
        }
    }

    /// One line, e.g. `whole-body lacks 3 markers (a, b, c)`, naming at most `shown` markers.
    pub fn describe(&self, shown: usize) -> String {
        let n = self.missing.len();
        let mut names = self
            .missing
            .iter()
            .take(shown)
            .cloned()
            .collect::<Vec<_>>()
            .join(", ");
        if n > shown {
            names.push_str(", …");
        }
        let s = if n == 1 { "" } else { "s" };
        format!("{} lacks {n} marker{s} ({names})", self.name)
    }
}

/// How every built-in model fits `trial`, in [`builtin::NAMES`] order.
pub fn fits(trial: &Trial) -> Vec<ModelFit> {
    builtin::NAMES
        .iter()
        .filter_map(|n| builtin::by_name(n))
        .map(|m| ModelFit::of(&m, trial))
        .collect()
}

/// The first built-in model whose markers `trial` has, with the fits of all of them.
pub fn pick(trial: &Trial) -> (Option<BodyModel>, Vec<ModelFit>) {
    let fits = fits(trial);
    let model = fits
        .iter()
        .find(|f| f.missing.is_empty())
        .and_then(|f| builtin::by_name(&f.name));
    (model, fits)
}
