//! `um2as batch`, run as a binary: every trial of a folder, in parallel, past failures.

mod cli_support;

use cli_support::*;
use um2as_core::io::angles_csv;

/// The angles go through text files written as shortest round-trip decimals (see
/// `cli_angles.rs`), so they come back to well below a nano-degree.
const TOL_DEG: f64 = 1e-9;

#[test]
fn one_broken_file_is_reported_and_every_other_file_is_done() {
    let dir = temp();
    let out = temp();
    let (model, motion, trial) = gait(0.4);
    for name in ["a.tdc", "b.trc", "c.csv", "d.tdc", "e.trc"] {
        write_trial(&trial, &at(&dir, name));
    }
    let broken = at(&dir, "broken.tdc");
    write_trial(&trial, &broken);
    break_field(&broken, 12, 6, "12..5");
    std::fs::write(at(&dir, "notes.txt"), "not a trial").unwrap();
    let r = um2as(&["batch", arg(dir.path()), "-o", arg(out.path()), "-j", "2"]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert_eq!(
        names_in(out.path()),
        ["a.csv", "b.csv", "c.csv", "d.csv", "e.csv"]
    );
    let ids: Vec<&str> = model.joints.iter().map(|j| j.id.as_str()).collect();
    for name in names_in(out.path()) {
        let bytes = std::fs::read(out.path().join(&name)).unwrap();
        let table = angles_csv::parse(&bytes, &angles_csv::ReadOptions::default())
            .unwrap()
            .table;
        assert_angles_match(&table, &motion, &ids, TOL_DEG);
    }
    let err: Vec<&str> = r.stderr.lines().collect();
    assert_eq!(err.len(), 2, "{}", r.stderr);
    assert!(
        err[0].starts_with("um2as: failed: ")
            && err[0].contains("broken.tdc")
            && err[0].contains("line 12, field 6"),
        "{}",
        err[0]
    );
    assert_eq!(err[1], "um2as: 1 of 6 trials failed");
    let ok = r.stdout.lines().filter(|l| l.starts_with("ok ")).count();
    assert_eq!(ok, 5, "{}", r.stdout);
    assert!(r.stdout.contains("(40 frames, 14 joints)"), "{}", r.stdout);
    assert_eq!(
        r.stdout.lines().last(),
        Some("6 trials: 5 done, 1 failed; 1 other files skipped")
    );
}

#[test]
fn a_clean_folder_exits_0_and_shared_stems_keep_apart() {
    let dir = temp();
    let (_, _, trial) = gait(0.2);
    for name in ["walk.tdc", "walk.c3d", "run.trc"] {
        write_trial(&trial, &at(&dir, name));
    }
    let out = at(&dir, "angles");
    let r = um2as(&[
        "batch",
        arg(dir.path()),
        "-o",
        arg(&out),
        "-j",
        "1",
        "--model",
        "whole-body",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr, "");
    assert_eq!(names_in(&out), ["run.csv", "walk.c3d.csv", "walk.tdc.csv"]);
    assert_eq!(r.stdout.lines().last(), Some("3 trials: 3 done, 0 failed"));
}

#[test]
fn a_model_that_does_not_fit_fails_every_trial_but_the_batch_still_ends_in_a_summary() {
    let dir = temp();
    let out = temp();
    let (_, _, trial) = gait(0.1);
    write_trial(&trial, &at(&dir, "a.tdc"));
    write_trial(&trial, &at(&dir, "b.tdc"));
    let r = um2as(&[
        "batch",
        arg(dir.path()),
        "-o",
        arg(out.path()),
        "--model",
        "thesis",
    ]);
    assert_eq!(r.code, 1);
    let err: Vec<&str> = r.stderr.lines().collect();
    assert_eq!(err.len(), 3, "{}", r.stderr);
    assert!(
        err[0].contains("a.tdc: model 'thesis' needs markers"),
        "{}",
        err[0]
    );
    assert_eq!(r.stdout.lines().last(), Some("2 trials: 0 done, 2 failed"));
    assert!(names_in(out.path()).is_empty());
}

#[test]
fn bad_folders_are_refused_before_any_work() {
    let dir = temp();
    let r = um2as(&["batch", arg(dir.path()), "-o", arg(&at(&dir, "out"))]);
    assert_eq!(r.code, 1);
    assert!(
        r.one_line_error().contains("no trial files"),
        "{}",
        r.stderr
    );
    let (_, _, trial) = gait(0.1);
    write_trial(&trial, &at(&dir, "a.csv"));
    let r = um2as(&["batch", arg(dir.path()), "-o", arg(dir.path())]);
    assert_eq!(r.code, 1);
    assert!(
        r.one_line_error()
            .contains("the output folder is the input folder"),
        "{}",
        r.stderr
    );
    let r = um2as(&[
        "batch",
        arg(&at(&dir, "nowhere")),
        "-o",
        arg(&at(&dir, "out")),
    ]);
    assert_eq!(r.code, 1);
    assert!(r.one_line_error().contains("nowhere"), "{}", r.stderr);
    let r = um2as(&[
        "batch",
        arg(dir.path()),
        "-o",
        arg(&at(&dir, "out")),
        "-j",
        "0",
    ]);
    assert_eq!(r.code, 2, "clap's usage error");
    assert_eq!(names_in(dir.path()), ["a.csv"]);
}
