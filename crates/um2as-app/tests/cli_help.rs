//! The binary's help, usage errors and the app entry, run as a binary.

mod cli_support;

use cli_support::*;

#[test]
fn every_command_has_help_with_an_example() {
    for cmd in [
        "info",
        "angles",
        "convert",
        "calibrate",
        "reconstruct",
        "batch",
    ] {
        for flag in ["--help", "-h"] {
            let r = um2as(&[cmd, flag]);
            assert_eq!(r.code, 0, "{cmd} {flag}: {}", r.stderr);
            let example = r
                .stdout
                .split_once("Example")
                .map(|(_, rest)| rest)
                .unwrap_or_else(|| panic!("{cmd} {flag}: no example:\n{}", r.stdout));
            assert!(
                example.contains(&format!("um2as {cmd} ")),
                "{cmd} {flag}: {}",
                r.stdout
            );
        }
        let r = um2as(&["help", cmd]);
        assert_eq!(r.code, 0);
        assert!(r.stdout.contains("Example"), "help {cmd}");
    }
    let r = um2as(&["--help"]);
    assert_eq!(r.code, 0);
    for cmd in [
        "info",
        "angles",
        "convert",
        "calibrate",
        "reconstruct",
        "batch",
    ] {
        assert!(r.stdout.contains(cmd), "{cmd} is listed");
    }
    assert!(r.stdout.contains("Examples:\n  um2as "), "{}", r.stdout);
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        &["frobnicate", "x"][..],
        &["angles"],
        &["convert", "a.tdc"],
        &["angles", "a.tdc", "--bogus"],
        &["calibrate", "--points3d", "a.csv"],
        &["batch", "dir"],
    ] {
        let r = um2as(args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains("Usage"), "{args:?}: {}", r.stderr);
        assert_eq!(r.stdout, "");
    }
}

#[test]
fn opening_the_app_on_a_missing_file_is_refused_before_any_window() {
    let dir = temp();
    let r = um2as_in(dir.path(), &["walk.c3d"]);
    assert_eq!(r.code, 1);
    assert_eq!(r.one_line_error(), "um2as: walk.c3d: no such file");
    std::fs::write(dir.path().join("notes.docx"), "x").unwrap();
    let r = um2as_in(dir.path(), &["notes.docx"]);
    assert_eq!(r.code, 1);
    assert!(
        r.one_line_error()
            .starts_with("um2as: notes.docx: unknown file type"),
        "{}",
        r.stderr
    );
}

#[test]
fn version_is_printed() {
    let r = um2as(&["--version"]);
    assert_eq!(
        (r.code, r.stdout.trim()),
        (0, concat!("um2as ", env!("CARGO_PKG_VERSION")))
    );
}
