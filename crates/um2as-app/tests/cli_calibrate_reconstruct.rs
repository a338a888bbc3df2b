//! `um2as calibrate` and `um2as reconstruct`, run as a binary on genmark's virtual cameras:
//! control points → cameras → 2-D views → 3-D trial → joint angles, against the truth.

mod cli_support;

use cli_support::*;
use std::path::{Path, PathBuf};
use um2as_core::dlt::Camera;
use um2as_core::io::calibration_files as cf;
use um2as_genmark::cameras::{self, Imaging, Rig};
use um2as_genmark::rng::Rng;

fn write_with(path: &Path, write: impl FnOnce(&mut Vec<u8>) -> std::io::Result<()>) {
    let mut bytes = Vec::new();
    write(&mut bytes).unwrap();
    std::fs::write(path, bytes).unwrap();
}

/// Control points of genmark's calibration object and camera `k`'s images of them.
fn control_files(dir: &tempfile::TempDir, rig: &Rig, k: usize) -> (PathBuf, PathBuf, Camera) {
    let cams = cameras::place(rig);
    let object = cameras::calibration_object(rig.target);
    let image = cameras::image_points(
        &cams[k].camera,
        &object,
        &Imaging::default(),
        &mut Rng::new(1),
    );
    let (p3, p2) = (
        at(dir, "object.csv"),
        at(dir, &format!("cam{k}_points.csv")),
    );
    write_with(&p3, |b| cf::write_points3d(&object, b));
    write_with(&p2, |b| cf::write_points2d(&image, b));
    (p3, p2, cams[k].camera)
}

#[test]
fn calibrate_recovers_the_camera_and_prints_the_residuals() {
    let dir = temp();
    let rig = Rig {
        cameras: 8,
        ..Rig::default()
    };
    let (p3, p2, truth) = control_files(&dir, &rig, 3);
    let out = at(&dir, "cam3.camera.csv");
    let r = um2as(&[
        "calibrate",
        "--points3d",
        arg(&p3),
        "--points2d",
        arg(&p2),
        "-o",
        arg(&out),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let cam = cf::parse_camera(&std::fs::read(&out).unwrap()).unwrap();
    // Exact images: the fit reprojects the object to within 1e-6 px (the DLT of exact data
    // is exact up to the conditioning of a 27-point SVD, ≈1e-9 px).
    for (_, p) in cameras::calibration_object(rig.target) {
        let (a, b) = (cam.project(p).unwrap(), truth.project(p).unwrap());
        assert!((a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6);
    }
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines.len(), 1 + 27 + 1, "{}", r.stdout);
    assert!(lines[0].starts_with("point") && lines[0].contains("residual (px)"));
    for (k, l) in lines[1..28].iter().enumerate() {
        let f: Vec<&str> = l.split_whitespace().collect();
        assert_eq!(f[0], format!("c{:02}", k + 1));
        assert!(f[1].parse::<f64>().unwrap() < 1e-6, "{l}");
    }
    let rms: Vec<&str> = lines[28].split_whitespace().collect();
    assert_eq!(
        (rms[0], rms[2], rms[3], rms[4]),
        ("RMS", "over", "27", "points")
    );
    assert!(rms[1].parse::<f64>().unwrap() < 1e-6);
}

#[test]
fn calibrate_skips_unseen_points_and_names_a_stray_label_by_line() {
    let dir = temp();
    let rig = Rig::default();
    let (p3, p2, _) = control_files(&dir, &rig, 0);
    let mut text = std::fs::read_to_string(&p2).unwrap();
    text = text.replacen("c05,", "c05_unseen_in_3d_but_empty,", 1);
    let line5 = text.lines().nth(5).unwrap().to_owned();
    let unseen = format!("{},,", line5.split(',').next().unwrap());
    text = text.replace(&line5, &unseen);
    std::fs::write(&p2, &text).unwrap();
    let out = at(&dir, "cam.csv");
    let r = um2as(&[
        "calibrate",
        "--points3d",
        arg(&p3),
        "--points2d",
        arg(&p2),
        "-o",
        arg(&out),
    ]);
    assert_eq!(
        r.code, 0,
        "an unseen point (empty u, v) is skipped: {}",
        r.stderr
    );
    assert_eq!(r.stdout.lines().count(), 1 + 26 + 1);

    std::fs::write(&p2, text.replacen("c07,", "c99,", 1)).unwrap();
    std::fs::remove_file(&out).unwrap();
    let r = um2as(&[
        "calibrate",
        "--points3d",
        arg(&p3),
        "--points2d",
        arg(&p2),
        "-o",
        arg(&out),
    ]);
    assert_eq!(r.code, 1);
    let line = r.one_line_error();
    assert!(
        line.contains("cam0_points.csv: line 8")
            && line.contains("'c99'")
            && line.contains("object.csv"),
        "{line}"
    );
    assert!(!out.exists());

    let few: String = text.lines().take(5).map(|l| format!("{l}\n")).collect();
    std::fs::write(&p2, few).unwrap();
    let r = um2as(&[
        "calibrate",
        "--points3d",
        arg(&p3),
        "--points2d",
        arg(&p2),
        "-o",
        arg(&out),
    ]);
    assert_eq!(r.code, 1);
    assert!(
        r.one_line_error()
            .contains("at least 6 control points, got 4"),
        "{}",
        r.stderr
    );

    std::fs::write(&p3, "label,x,y,z\nc01,1,2,oops\n").unwrap();
    let r = um2as(&[
        "calibrate",
        "--points3d",
        arg(&p3),
        "--points2d",
        arg(&p2),
        "-o",
        arg(&out),
    ]);
    assert!(
        r.one_line_error().contains("object.csv: line 2, field 4"),
        "{}",
        r.stderr
    );
    let r = um2as(&[
        "calibrate",
        "--points3d",
        arg(&p3),
        "--points2d",
        arg(&p2),
        "-o",
        arg(&p2),
    ]);
    assert_eq!(r.code, 1);
    assert!(
        r.one_line_error()
            .contains("refusing to overwrite an input file"),
        "{}",
        r.stderr
    );
    assert!(!out.exists());
}

/// Writes the cameras of a rig and each camera's views of the trial; returns the arguments.
fn rig_files(dir: &tempfile::TempDir, trial: &um2as_core::trial::Trial, n: usize) -> Vec<String> {
    let cams = cameras::place(&Rig {
        cameras: n,
        ..Rig::default()
    });
    let mut args = Vec::new();
    for (k, c) in cams.iter().enumerate() {
        let (cam, views) = (
            at(dir, &format!("cam{k}.camera.csv")),
            at(dir, &format!("cam{k}_views.csv")),
        );
        write_with(&cam, |b| cf::write_camera(&c.camera, b));
        let v = cameras::views(&c.camera, trial, &Imaging::default(), k as u64);
        write_with(&views, |b| cf::write_views(&v, b));
        args.extend([
            "--camera".to_owned(),
            arg(&cam).to_owned(),
            "--points2d".to_owned(),
            arg(&views).to_owned(),
        ]);
    }
    args
}

#[test]
fn reconstruct_then_angles_give_back_the_truth() {
    let dir = temp();
    let (model, motion, trial) = gait(0.3);
    let mut args = vec!["reconstruct".to_owned()];
    args.extend(rig_files(&dir, &trial, 2));
    let out = at(&dir, "walk.trc");
    args.extend(["-o".to_owned(), arg(&out).to_owned()]);
    let r = um2as(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains(&format!(
            "reconstructed 30 frames × {} markers from 2 cameras",
            trial.markers()
        )),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout
            .contains("left missing: 0 seen by fewer than 2 cameras, 0 with parallel rays"),
        "{}",
        r.stdout
    );
    let back = um2as_app::files::load_trial(&out).unwrap();
    assert_eq!(back.labels(), trial.labels());
    // Exact views of exact cameras: triangulation is exact to ≈1e-9 mm at 2.4 m.
    for (a, b) in back.positions().iter().zip(trial.positions()) {
        assert!((a - b).abs() < 1e-6, "{a} vs {b}");
    }
    let angles = at(&dir, "walk_angles.csv");
    let r = um2as(&["angles", arg(&out), "-o", arg(&angles)]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let table =
        um2as_core::io::angles_csv::parse(&std::fs::read(&angles).unwrap(), &Default::default())
            .unwrap()
            .table;
    // 1e-6 mm on 60 mm marker bases is ≈1e-8 rad ≈ 1e-6°.
    let ids: Vec<&str> = model.joints.iter().map(|j| j.id.as_str()).collect();
    assert_angles_match(&table, &motion, &ids, 1e-5);
}

#[test]
fn reconstruct_checks_its_cameras_and_views() {
    let dir = temp();
    let (_, _, trial) = gait(0.1);
    let files = rig_files(&dir, &trial, 3);
    let out = at(&dir, "walk.tdc");
    let run = |extra: &[&str]| {
        let mut a = vec!["reconstruct"];
        a.extend(extra);
        a.extend(["-o", arg(&out)]);
        um2as(&a)
    };
    let f: Vec<&str> = files.iter().map(String::as_str).collect();
    let r = run(&[f[0], f[1], f[2], f[3], f[4], f[5]]);
    assert_eq!(r.code, 1);
    assert!(
        r.one_line_error().contains("2 --camera for 1 --points2d"),
        "{}",
        r.stderr
    );
    let r = run(&f[..4]);
    assert_eq!(r.code, 1);
    assert!(
        r.one_line_error().contains("at least 2 cameras"),
        "{}",
        r.stderr
    );
    // The third camera's views lose a marker: named by file.
    let mut short = trial.labels().to_vec();
    short.pop();
    let cam = cameras::place(&Rig {
        cameras: 3,
        ..Rig::default()
    })[2]
        .camera;
    let mut v = cameras::views(&cam, &trial, &Imaging::default(), 2);
    v.labels = short;
    v.uv.truncate(v.uv.len() - 2 * trial.frames());
    write_with(Path::new(f[11]), |b| cf::write_views(&v, b));
    let r = run(&f);
    assert_eq!(r.code, 1);
    let line = r.one_line_error();
    assert!(
        line.contains("cam2_views.csv") && line.contains("cam0_views.csv"),
        "{line}"
    );
    // A malformed camera file: file, line and field.
    std::fs::write(f[1], "parameter,value\nL1,abc\n").unwrap();
    let r = run(&f);
    assert!(
        r.one_line_error()
            .contains("cam0.camera.csv: line 2, field 2"),
        "{}",
        r.stderr
    );
    let r = run(&[f[0], f[1], f[2], f[3], "-o", f[3]]);
    assert_eq!(r.code, 2, "-o given twice is clap's usage error");
    let before = std::fs::read(f[3]).unwrap();
    let mut a = vec!["reconstruct"];
    a.extend(&f[..8]);
    a.extend(["-o", f[3]]);
    let r = um2as(&a);
    assert_eq!(r.code, 1);
    assert!(
        r.one_line_error()
            .contains("cam0_views.csv: refusing to overwrite an input file"),
        "{}",
        r.stderr
    );
    assert_eq!(std::fs::read(f[3]).unwrap(), before);
    assert!(!out.exists());
}
