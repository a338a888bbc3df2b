//! Text arrays split over numbered parameters (`POINT:LABELS`, `LABELS2`, `LABELS3`, …) and
//! the point labels made unique for a trial.

use std::collections::HashSet;

use super::C3dWarning;
use super::params::Parameters;

/// The name of the `k`-th parameter of a numbered series (`LABELS`, `LABELS2`, …; `k` from 1).
pub(crate) fn numbered_name(base: &str, k: usize) -> String {
    if k == 1 {
        base.to_owned()
    } else {
        format!("{base}{k}")
    }
}

/// The strings of `group:base`, `group:base2`, … concatenated, at most `limit` of them.
pub(crate) fn numbered_strings(
    params: &Parameters,
    group: &str,
    base: &str,
    limit: usize,
    warnings: &mut Vec<C3dWarning>,
) -> Vec<String> {
    let mut out = Vec::new();
    for k in 1.. {
        if out.len() >= limit {
            break;
        }
        let Some(p) = params.get(group, &numbered_name(base, k)) else {
            break;
        };
        let (strings, lossy) = p.strings_checked();
        if lossy {
            let (group, parameter) = (group.to_owned(), p.name.clone());
            warnings.push(C3dWarning::NonUtf8Text { group, parameter });
        }
        out.extend(strings);
    }
    out.truncate(limit);
    out
}

/// The numbers of `group:base`, `group:base2`, … concatenated, at most `limit` of them.
pub(crate) fn numbered_numbers(
    params: &Parameters,
    group: &str,
    base: &str,
    limit: usize,
) -> Vec<f64> {
    let mut out = Vec::new();
    for k in 1.. {
        if out.len() >= limit {
            break;
        }
        let Some(p) = params.get(group, &numbered_name(base, k)) else {
            break;
        };
        out.extend(p.to_f64s());
    }
    out.truncate(limit);
    out
}

/// `n` unique, non-empty point labels from `POINT:LABELS…`. Missing and empty labels become
/// `POINTk` (k from 1), duplicates get `_2`, `_3`, …; each replacement is a warning.
pub(crate) fn point_labels(
    params: &Parameters,
    n: usize,
    warnings: &mut Vec<C3dWarning>,
) -> Vec<String> {
    let mut labels = numbered_strings(params, "POINT", "LABELS", n, warnings);
    labels.resize(n, String::new());
    // Replacements avoid every label the file uses, also those of later points.
    let mut taken: HashSet<String> = labels.iter().filter(|l| !l.is_empty()).cloned().collect();
    let mut kept: HashSet<String> = HashSet::with_capacity(n);
    for (index, label) in labels.iter_mut().enumerate() {
        if !label.is_empty() && kept.insert(label.clone()) {
            continue;
        }
        let renamed = if label.is_empty() {
            unused(&taken, format!("POINT{}", index + 1), true)
        } else {
            unused(&taken, label.clone(), false)
        };
        taken.insert(renamed.clone());
        let original = std::mem::replace(label, renamed.clone());
        warnings.push(C3dWarning::LabelReplaced {
            index,
            original,
            renamed,
        });
    }
    labels
}

/// `base` itself (if `plain` and it is free) or the first free `base_2`, `base_3`, ….
fn unused(seen: &HashSet<String>, base: String, plain: bool) -> String {
    if plain && !seen.contains(&base) {
        return base;
    }
    (2usize..)
        .map(|k| format!("{base}_{k}"))
        .find(|c| !seen.contains(c))
        .unwrap_or(base)
}
