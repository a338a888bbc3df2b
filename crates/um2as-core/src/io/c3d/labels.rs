//! Text arrays split over numbered parameters (`POINT:LABELS`, `LABELS2`, `LABELS3`, …) and
//! the point labels made unique for a trial.

use std::collections::BTreeMap;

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
///
/// Sorting, not hashing: `O(n log n)` whatever the labels (a hostile file cannot make it
/// quadratic), and a file whose labels are already unique costs one sort of borrowed strings.
pub(crate) fn point_labels(
    params: &Parameters,
    n: usize,
    warnings: &mut Vec<C3dWarning>,
) -> Vec<String> {
    let mut labels = numbered_strings(params, "POINT", "LABELS", n, warnings);
    labels.resize(n, String::new());
    make_unique(&mut labels, warnings);
    labels
}

/// Replaces empty labels and every copy of a label after its first, in index order.
///
/// A replacement avoids every label of the file (also those of later points). It need not
/// be checked against earlier replacements: `POINTk` has no `_`, and `base_k` splits at its
/// last `_` into its base and number, so two replacements can only meet with the same base,
/// whose counter in `next` never hands out a number twice.
fn make_unique(labels: &mut [String], warnings: &mut Vec<C3dWarning>) {
    // Indices sorted by label, then index: each run of equal labels starts at its first use.
    let mut order: Vec<usize> = (0..labels.len()).collect();
    order.sort_by(|&a, &b| labels[a].cmp(&labels[b]));
    let mut replace = vec![false; labels.len()];
    let mut any = false;
    for (k, &i) in order.iter().enumerate() {
        let repeat = k > 0 && labels[order[k - 1]] == labels[i];
        replace[i] = labels[i].is_empty() || repeat;
        any |= replace[i];
    }
    if !any {
        return;
    }
    // The file's labels, sorted and distinct, for `binary_search`.
    let mut taken: Vec<&str> = order
        .iter()
        .map(|&i| labels[i].as_str())
        .filter(|l| !l.is_empty())
        .collect();
    taken.dedup();
    // Next suffix to try for each base, so that n copies of one label take linear time.
    let mut next: BTreeMap<String, usize> = BTreeMap::new();
    let mut renames = Vec::new();
    for (index, label) in labels.iter().enumerate() {
        if replace[index] {
            let renamed = if label.is_empty() {
                unused(&taken, &mut next, format!("POINT{}", index + 1), true)
            } else {
                unused(&taken, &mut next, label.clone(), false)
            };
            renames.push((index, renamed));
        }
    }
    for (index, renamed) in renames {
        let original = std::mem::replace(&mut labels[index], renamed.clone());
        warnings.push(C3dWarning::LabelReplaced {
            index,
            original,
            renamed,
        });
    }
}

/// `base` itself (if `plain` and the file does not use it) or the first `base_2`, `base_3`,
/// … the file does not use (searching on from where the last search for `base` stopped).
fn unused(taken: &[&str], next: &mut BTreeMap<String, usize>, base: String, plain: bool) -> String {
    let free = |name: &str| taken.binary_search(&name).is_err();
    if plain && free(&base) {
        return base;
    }
    let k = next.entry(base.clone()).or_insert(2);
    loop {
        let candidate = format!("{base}_{k}");
        *k += 1;
        if free(&candidate) {
            return candidate;
        }
    }
}

#[cfg(test)]
mod tests {
    use std::collections::{HashMap, HashSet};

    use proptest::prelude::*;

    use super::*;

    /// The first implementation (hash sets, every replacement added to `taken`): the sorted
    /// one must give the same labels and warnings.
    fn reference(labels: &mut [String]) -> Vec<(usize, String, String)> {
        let mut taken: HashSet<String> = labels.iter().filter(|l| !l.is_empty()).cloned().collect();
        let mut kept = HashSet::new();
        let mut next: HashMap<String, usize> = HashMap::new();
        let mut out = Vec::new();
        for (index, label) in labels.iter_mut().enumerate() {
            if !label.is_empty() && kept.insert(label.clone()) {
                continue;
            }
            let (base, plain) = if label.is_empty() {
                (format!("POINT{}", index + 1), true)
            } else {
                (label.clone(), false)
            };
            let renamed = if plain && !taken.contains(&base) {
                base
            } else {
                let k = next.entry(base.clone()).or_insert(2);
                loop {
                    let candidate = format!("{base}_{k}");
                    *k += 1;
                    if !taken.contains(&candidate) {
                        break candidate;
                    }
                }
            };
            taken.insert(renamed.clone());
            out.push((index, std::mem::replace(label, renamed.clone()), renamed));
        }
        out
    }

    /// Labels drawn from a small alphabet, so that empties, copies, `POINTk` and `x_k` clash.
    fn label() -> impl Strategy<Value = String> {
        prop_oneof![
            Just(String::new()),
            "[AB]",
            "[AB]_[1-3]",
            "[AB]_[1-3]_[1-3]",
            "POINT[1-9]",
            "POINT[1-9]_[1-3]",
        ]
    }

    proptest! {
        #[test]
        fn sorted_renaming_matches_the_hash_set_one(
            original in proptest::collection::vec(label(), 0..40)
        ) {
            let mut want = original.clone();
            let want_warnings = reference(&mut want);
            let mut got = original.clone();
            let mut warnings = Vec::new();
            make_unique(&mut got, &mut warnings);
            prop_assert_eq!(&got, &want);
            let got_warnings: Vec<(usize, String, String)> = warnings
                .into_iter()
                .map(|w| match w {
                    C3dWarning::LabelReplaced { index, original, renamed } => {
                        (index, original, renamed)
                    }
                    other => panic!("unexpected warning {other:?}"),
                })
                .collect();
            prop_assert_eq!(got_warnings, want_warnings);
            let distinct: HashSet<&String> = got.iter().collect();
            prop_assert_eq!(distinct.len(), got.len());
            prop_assert!(got.iter().all(|l| !l.is_empty()));
        }
    }
}
