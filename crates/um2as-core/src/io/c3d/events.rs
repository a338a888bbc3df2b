//! Events: the `EVENT` group, or the header's event area when there is none.

use super::C3dWarning;
use super::labels::numbered_strings;
use super::params::Parameters;

/// A labelled instant (foot strike, toe off, …).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Event {
    /// Label (`EVENT:LABELS`, or the header's 4-character label).
    pub label: String,
    /// Context (`EVENT:CONTEXTS`, such as `Left`, `Right`; empty if none).
    pub context: String,
    /// Description (`EVENT:DESCRIPTIONS`; empty if none).
    pub description: String,
    /// Time in seconds as the file states it: `EVENT:TIMES` (minutes, seconds) pairs as
    /// `60 × minutes + seconds`, or the header's seconds. C3D counts it from the start of the
    /// capture, so time `t` falls at frame number `t × rate + 1`, whatever the first frame.
    pub time_s: f64,
}

/// The events of the `EVENT` group, or `header` if the group holds none.
pub(crate) fn events(
    params: &Parameters,
    header: Vec<Event>,
    warnings: &mut Vec<C3dWarning>,
) -> Vec<Event> {
    let times = params
        .get("EVENT", "TIMES")
        .map(|p| p.to_f64s())
        .unwrap_or_default();
    let available = times.len() / 2;
    let used = match params.get("EVENT", "USED").and_then(|p| p.count()) {
        Some(used) => used as usize,
        None => available,
    };
    if used > available {
        warnings.push(C3dWarning::EventsIncomplete { used, available });
    }
    let n = used.min(available);
    if n == 0 {
        return header;
    }
    let texts = |name: &str, warnings: &mut Vec<C3dWarning>| {
        let mut v = numbered_strings(params, "EVENT", name, n, warnings);
        v.resize(n, String::new());
        v
    };
    let labels = texts("LABELS", warnings);
    let contexts = texts("CONTEXTS", warnings);
    let descriptions = texts("DESCRIPTIONS", warnings);
    labels
        .into_iter()
        .zip(contexts)
        .zip(descriptions)
        .zip(times.chunks_exact(2))
        .map(|(((label, context), description), t)| Event {
            label,
            context,
            description,
            time_s: 60.0 * t[0] + t[1],
        })
        .collect()
}
