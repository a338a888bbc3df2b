//! Text arrays split over numbered parameters (`POINT:LABELS`, `LABELS2`, `LABELS3`, …) and
//! the point labels made unique for a trial.

use std::collections::{HashMap, HashSet};

use super::C3dWarning;
use super::params::{Parameter, Parameters};

/// The name of the `k`-th parameter of a numbered series (`LABELS`, `LABELS2`, …; `k` from 1).
pub(crate) fn numbered_name(base: &str, k: usize) -> String {
    if k == 1 {
        base.to_owned()
    } else {
        format!("{base}{k}")
    }
}

/// `group:base`, `group:base2`, `group:base3`, … in order, as far as the numbering runs
/// without a gap. One pass over the group (a file may hold thousands of parameters).
fn numbered<'a>(params: &'a Parameters, group: &str, base: &str) -> Vec<&'a Parameter> {
    let Some(group) = params.group(group) else {
        return Vec::new();
    };
    let mut found: Vec<(usize, &Parameter)> = group
        .parameters
        .iter()
        .filter_map(|p| {
            let name = p.name.as_bytes();
            let (head, rest) = name.split_at_checked(base.len())?;
            if !head.eq_ignore_ascii_case(base.as_bytes()) {
                return None;
            }
            if rest.is_empty() {
                return Some((1, p));
            }
            let digits = rest.iter().all(u8::is_ascii_digit) && rest[0] != b'0';
            let k: usize = std::str::from_utf8(rest)
                .ok()
                .filter(|_| digits)?
                .parse()
                .ok()?;
            (k >= 2).then_some((k, p))
        })
        .collect();
    found.sort_by_key(|&(k, _)| k);
    found
        .into_iter()
        .enumerate()
        .take_while(|&(i, (k, _))| k == i + 1)
        .map(|(_, (_, p))| p)
        .collect()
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
    for p in numbered(params, group, base) {
        if out.len() >= limit {
            break;
        }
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
    for p in numbered(params, group, base) {
        if out.len() >= limit {
            break;
        }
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
    // Next suffix to try for each base, so that n copies of one label take linear time.
    let mut next: HashMap<String, usize> = HashMap::new();
    for (index, label) in labels.iter_mut().enumerate() {
        if !label.is_empty() && kept.insert(label.clone()) {
            continue;
        }
        let renamed = if label.is_empty() {
            unused(&taken, &mut next, format!("POINT{}", index + 1), true)
        } else {
            unused(&taken, &mut next, label.clone(), false)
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

/// `base` itself (if `plain` and it is free) or the first free `base_2`, `base_3`, …
/// (searching on from where the last search for `base` stopped).
fn unused(
    taken: &HashSet<String>,
    next: &mut HashMap<String, usize>,
    base: String,
    plain: bool,
) -> String {
    if plain && !taken.contains(&base) {
        return base;
    }
    let k = next.entry(base.clone()).or_insert(2);
    loop {
        let candidate = format!("{base}_{k}");
        *k += 1;
        if !taken.contains(&candidate) {
            return candidate;
        }
    }
}
