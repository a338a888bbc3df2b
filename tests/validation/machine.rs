//! Where and when the report was generated: core count, CPU model, date and git revision.

use std::process::Command;

/// What the report says about its run.
pub struct Machine {
    /// Logical CPUs available (what `nproc` prints).
    pub nproc: usize,
    /// The first `model name` of /proc/cpuinfo, or "unknown".
    pub cpu: String,
    /// Today's date (UTC), `YYYY-MM-DD`.
    pub date: String,
    /// `git rev-parse --short HEAD`, or "unknown" outside a git work tree.
    pub revision: String,
}

/// Reads the machine's description (read-only: git is only asked for its revision).
pub fn describe() -> Machine {
    let nproc = std::thread::available_parallelism().map_or(1, usize::from);
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown".to_owned());
    let revision = Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .unwrap_or_else(|| "unknown".to_owned());
    Machine {
        nproc,
        cpu,
        date: today_utc(),
        revision,
    }
}

/// The civil date (proleptic Gregorian, UTC) of the system clock, after Howard Hinnant's
/// `civil_from_days`.
fn today_utc() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let z = (secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}
