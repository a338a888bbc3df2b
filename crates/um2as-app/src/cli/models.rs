//! `--model`, `--joints` and `--sequence`: which model, which joints, which sequence.

use super::error::{CliError, short_list};
use std::path::{Path, PathBuf};
use um2as_core::analysis::Selection;
use um2as_core::euler::Sequence;
use um2as_core::model::{BodyModel, LAB, builtin};
use um2as_core::trial::Trial;

/// The model a command uses.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelChoice {
    /// A built-in model or one read from a marker-set file.
    Given(BodyModel),
    /// Per trial, the first built-in model whose markers it has.
    Auto,
}

impl ModelChoice {
    /// Resolves `--model`: a built-in name, else a marker-set TOML file; `None` for automatic.
    ///
    /// # Errors
    /// [`CliError::UnknownModel`] for a name that is neither; [`CliError::File`] for a file that
    /// cannot be read or is not a valid model (with the TOML line and column).
    pub fn from_arg(arg: Option<&str>) -> Result<Self, CliError> {
        let Some(name) = arg else {
            return Ok(Self::Auto);
        };
        if let Some(m) = builtin::by_name(name) {
            return Ok(Self::Given(m));
        }
        let path = PathBuf::from(name);
        if !path.is_file() {
            let builtins = builtin::NAMES.join(", ");
            return Err(CliError::UnknownModel {
                name: name.to_owned(),
                builtins,
            });
        }
        let bytes = crate::files::read_bytes(&path)?;
        let text = String::from_utf8_lossy(&bytes);
        BodyModel::from_toml(&text).map(Self::Given).map_err(|e| {
            let message = crate::files::one_line(&e.to_string());
            crate::files::FileError::Parse { path, message }.into()
        })
    }

    /// The model for one trial.
    ///
    /// # Errors
    /// [`CliError::NoModelFits`] when choosing automatically and no built-in model fits.
    pub fn for_trial(&self, trial: &Trial, path: &Path) -> Result<BodyModel, CliError> {
        match self {
            Self::Given(m) => Ok(m.clone()),
            Self::Auto => auto(trial, path),
        }
    }
}

fn missing_labels<'a>(trial: &Trial, labels: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for l in labels {
        if trial.index_of(l).is_none() && !out.iter().any(|o| o == l) {
            out.push(l.to_owned());
        }
    }
    out
}

/// The first built-in model (in [`builtin::NAMES`] order) whose markers the trial has.
fn auto(trial: &Trial, path: &Path) -> Result<BodyModel, CliError> {
    let mut lacks = Vec::new();
    for name in builtin::NAMES {
        let Some(model) = builtin::by_name(name) else {
            continue;
        };
        let labels = model.marker_labels();
        let missing = missing_labels(trial, labels.iter().map(String::as_str));
        if missing.is_empty() {
            return Ok(model);
        }
        lacks.push(format!("{name} lacks {}", short_list(&missing, 4)));
    }
    Err(CliError::NoModelFits {
        path: path.to_owned(),
        lacks: lacks.join("; "),
    })
}

/// The joints to compute: `--joints` in the order given (duplicates dropped), or every joint;
/// with `--sequence`, the model's selected joints get that sequence.
///
/// # Errors
/// [`CliError::UnknownJoints`] listing the model's valid ids.
pub fn select(
    mut model: BodyModel,
    joints: Option<&[String]>,
    sequence: Option<Sequence>,
) -> Result<(BodyModel, Selection), CliError> {
    let ids: Vec<String> = match joints {
        None => model.joints.iter().map(|j| j.id.clone()).collect(),
        Some(list) => {
            let mut ids: Vec<String> = Vec::new();
            for id in list.iter().map(|s| s.trim()).filter(|s| !s.is_empty()) {
                if !ids.iter().any(|i| i == id) {
                    ids.push(id.to_owned());
                }
            }
            ids
        }
    };
    let unknown: Vec<String> = ids
        .iter()
        .filter(|id| model.joint(id).is_none())
        .map(|id| format!("'{id}'"))
        .collect();
    if !unknown.is_empty() || ids.is_empty() {
        let valid: Vec<&str> = model.joints.iter().map(|j| j.id.as_str()).collect();
        let unknown = if unknown.is_empty() {
            "(none given)".to_owned()
        } else {
            unknown.join(", ")
        };
        return Err(CliError::UnknownJoints {
            model: model.name.clone(),
            unknown,
            valid: valid.join(", "),
        });
    }
    if let Some(s) = sequence {
        for j in model.joints.iter_mut().filter(|j| ids.contains(&j.id)) {
            j.sequence = s;
        }
    }
    let joints = ids
        .iter()
        .filter_map(|id| model.joint(id).map(|j| (j.id.clone(), j.dofs)))
        .collect();
    Ok((
        model,
        Selection {
            joints,
            frames: None,
        },
    ))
}

/// Checks that the trial has every marker the selected joints' segments use.
///
/// # Errors
/// [`CliError::MissingMarkers`] naming them.
pub fn check_markers(
    trial: &Trial,
    model: &BodyModel,
    selection: &Selection,
    path: &Path,
) -> Result<(), CliError> {
    let mut labels: Vec<&str> = Vec::new();
    for (id, _) in &selection.joints {
        let Some(j) = model.joint(id) else { continue };
        for seg in [&j.proximal, &j.distal]
            .into_iter()
            .filter(|s| s.as_str() != LAB)
        {
            if let Some(s) = model.segment(seg) {
                labels.extend(s.frame.labels());
            }
        }
    }
    let missing = missing_labels(trial, labels);
    if missing.is_empty() {
        return Ok(());
    }
    Err(CliError::MissingMarkers {
        path: path.to_owned(),
        model: model.name.clone(),
        missing: short_list(&missing, 8),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joints_keep_the_given_order_and_sequence_applies_to_them_only() {
        let list = ["knee".to_owned(), "hip".to_owned(), "knee".to_owned()];
        let (model, sel) = select(builtin::thesis(), Some(&list), Some(Sequence::XYZ)).unwrap();
        let ids: Vec<&str> = sel.joints.iter().map(|j| j.0.as_str()).collect();
        assert_eq!(ids, ["knee", "hip"]);
        assert_eq!(model.joint("knee").unwrap().sequence, Sequence::XYZ);
        assert_eq!(model.joint("ankle").unwrap().sequence, Sequence::ZXY);
    }

    #[test]
    fn unknown_joints_list_the_valid_ids() {
        let e = select(builtin::thesis(), Some(&["kne".to_owned()]), None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("'kne'") && e.contains("c7_t1, lumbar_sacral, hip, knee"),
            "{e}"
        );
    }
}
