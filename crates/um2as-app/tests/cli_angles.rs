//! `um2as angles`, run as a binary on genmark trials: values against the truth, formats,
//! models, joints, sequences, and the errors.

mod cli_support;

use cli_support::*;
use um2as_core::analysis::{Selection, analyse};
use um2as_core::euler::Sequence;
use um2as_core::io::{angle_file, angles_csv, mot};
use um2as_core::model::builtin;
use um2as_genmark::demo;

/// Genmark's markers are exact to rounding (≈1e-13 mm on 400 mm segments, i.e. ≈1e-14 rad),
/// and every file on the way writes shortest round-trip decimals, so the angles must come
/// back to well below a nano-degree.
const TOL_DEG: f64 = 1e-9;

fn read_csv(path: &std::path::Path) -> um2as_core::angle_table::AngleTable {
    angles_csv::parse(
        &std::fs::read(path).unwrap(),
        &angles_csv::ReadOptions::default(),
    )
    .unwrap()
    .table
}

#[test]
fn angles_equal_the_genmark_truth_in_every_trial_format() {
    let dir = temp();
    let (model, motion, trial) = gait(1.0);
    let ids: Vec<&str> = model.joints.iter().map(|j| j.id.as_str()).collect();
    for ext in ["tdc", "trc", "csv"] {
        let input = at(&dir, &format!("walk.{ext}"));
        write_trial(&trial, &input);
        let out = at(&dir, &format!("walk_{ext}_angles.csv"));
        let r = um2as(&["angles", arg(&input), "-o", arg(&out)]);
        assert_eq!(r.code, 0, "{ext}: {}", r.stderr);
        assert_eq!(r.stderr, "");
        let table = read_csv(&out);
        assert_angles_match(&table, &motion, &ids, TOL_DEG);
        assert!(table.raw_flags().iter().all(|f| !f.is_invalid()));
    }
}

#[test]
fn c3d_input_gives_the_truth_to_f32_precision() {
    // C3D stores f32 coordinates: ≈6e-8 relative, ≈0.1 µm on a 2 m lab, which on 60–100 mm
    // marker bases is ≈1e-6 rad ≈ 1e-4°; 1e-3° leaves a margin.
    let dir = temp();
    let (model, motion, trial) = gait(0.5);
    let input = at(&dir, "walk.c3d");
    write_trial(&trial, &input);
    let out = at(&dir, "walk.csv");
    let r = um2as(&["angles", arg(&input), "-o", arg(&out)]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let ids: Vec<&str> = model.joints.iter().map(|j| j.id.as_str()).collect();
    assert_angles_match(&read_csv(&out), &motion, &ids, 1e-3);
}

#[test]
fn without_output_csv_goes_to_standard_output() {
    let dir = temp();
    let (_, motion, trial) = gait(0.2);
    let input = at(&dir, "walk.tdc");
    write_trial(&trial, &input);
    let r = um2as(&["angles", arg(&input), "--joints", "right_knee"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.starts_with(
        "frame,time,right_knee_phi,right_knee_theta,right_knee_psi,right_knee_flags\n"
    ));
    let table = angles_csv::parse(r.stdout.as_bytes(), &angles_csv::ReadOptions::default())
        .unwrap()
        .table;
    assert_angles_match(&table, &motion, &["right_knee"], TOL_DEG);
    assert_eq!(names_in(dir.path()), ["walk.tdc"]);
}

#[test]
fn a_reader_that_stops_early_is_not_an_error() {
    // `um2as angles walk.tdc | head -2`: standard output closes; um2as stops quietly, exit 0.
    use std::io::{BufRead, BufReader};
    let dir = temp();
    let (_, _, trial) = gait(3.0);
    let input = at(&dir, "walk.tdc");
    write_trial(&trial, &input);
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_um2as"))
        .args(["angles", arg(&input)])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("frame,time,"));
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(out.stderr, b"");
}

#[test]
fn joints_come_in_the_order_given() {
    let dir = temp();
    let (_, motion, trial) = gait(0.3);
    let input = at(&dir, "walk.trc");
    write_trial(&trial, &input);
    let out = at(&dir, "two.csv");
    let r = um2as(&[
        "angles",
        arg(&input),
        "-o",
        arg(&out),
        "--joints",
        "left_hip,c7_t1",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_angles_match(&read_csv(&out), &motion, &["left_hip", "c7_t1"], TOL_DEG);
}

#[test]
fn the_thesis_angle_file_has_full_precision() {
    let dir = temp();
    let (_, motion, trial) = gait(0.3);
    let input = at(&dir, "walk.tdc");
    write_trial(&trial, &input);
    for (name, extra) in [
        ("walk.txt", None),
        ("walk.ang", None),
        ("walk.out", Some("um2as")),
    ] {
        let out = at(&dir, name);
        let mut args = vec![
            "angles",
            arg(&input),
            "-o",
            arg(&out),
            "--joints",
            "right_hip,right_knee",
        ];
        if let Some(f) = extra {
            args.extend(["--format", f]);
        }
        let r = um2as(&args);
        assert_eq!(r.code, 0, "{name}: {}", r.stderr);
        let file = angle_file::parse(&std::fs::read(&out).unwrap()).unwrap();
        assert_eq!(file.joints, ["RHip", "RKnee"]);
        for f in 0..motion.frames() {
            for (k, id) in ["right_hip", "right_knee"].iter().enumerate() {
                let want = motion
                    .get(f, motion.column(id).unwrap())
                    .map(f64::to_degrees);
                let got = file.get(f, k);
                assert!(
                    (0..3).all(|r| (got[r] - want[r]).abs() <= TOL_DEG),
                    "{name} {id} frame {f}"
                );
            }
        }
    }
}

#[test]
fn mot_output_reads_back_as_the_truth() {
    let dir = temp();
    let (model, motion, trial) = gait(0.3);
    let input = at(&dir, "walk.tdc");
    write_trial(&trial, &input);
    let ids: Vec<&str> = model.joints.iter().map(|j| j.id.as_str()).collect();
    for name in ["walk.mot", "walk.sto"] {
        let out = at(&dir, name);
        let r = um2as(&["angles", arg(&input), "-o", arg(&out)]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let storage = mot::parse(&std::fs::read(&out).unwrap()).unwrap();
        assert_eq!(storage.name, "walk");
        assert_angles_match(
            &storage.to_angle_table(None).unwrap(),
            &motion,
            &ids,
            TOL_DEG,
        );
    }
}

#[test]
fn sequence_overrides_every_selected_joint() {
    let dir = temp();
    let (model, _, trial) = gait(0.3);
    let input = at(&dir, "walk.tdc");
    write_trial(&trial, &input);
    let out = at(&dir, "xyz.csv");
    let r = um2as(&[
        "angles",
        arg(&input),
        "-o",
        arg(&out),
        "--joints",
        "right_knee,left_ankle",
        "--sequence",
        "xyz",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let got = read_csv(&out);
    let mut m = model.clone();
    m.joints.iter_mut().for_each(|j| j.sequence = Sequence::XYZ);
    let want = analyse(
        &trial,
        &m,
        &Selection::joints(&m, &["right_knee", "left_ankle"]),
    )
    .unwrap();
    let zxy = analyse(&trial, &model, &Selection::joints(&model, &["right_knee"])).unwrap();
    for f in 0..want.frames() {
        for k in 0..2 {
            let (g, w) = (
                got.angles(f, k).to_degrees(),
                want.angles(f, k).to_degrees(),
            );
            assert!(
                (0..3).all(|r| (g[r] - w[r]).abs() <= TOL_DEG),
                "frame {f} joint {k}"
            );
        }
    }
    // And XYZ is really another decomposition than the default ZXY.
    let differs = (0..want.frames()).any(|f| {
        (got.angles(f, 0).to_degrees()[1] - zxy.angles(f, 0).to_degrees()[1]).abs() > 1e-3
    });
    assert!(differs);
}

#[test]
fn the_model_is_the_first_built_in_that_fits_or_the_one_given() {
    let dir = temp();
    let (model, trial) = demo::test8_trial();
    let input = at(&dir, "test8.tdc");
    write_trial(&trial, &input);
    // Automatic: the thesis model (its 22 markers are all there).
    let r = um2as(&["angles", arg(&input), "-o", arg(&at(&dir, "auto.csv"))]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let auto = read_csv(&at(&dir, "auto.csv"));
    assert_eq!(
        auto.columns
            .iter()
            .map(|c| c.id.as_str())
            .collect::<Vec<_>>(),
        model
            .joints
            .iter()
            .map(|j| j.id.as_str())
            .collect::<Vec<_>>()
    );
    // The same model from a marker-set TOML file gives the same numbers.
    let toml = at(&dir, "mine.toml");
    std::fs::write(&toml, builtin::thesis().to_toml()).unwrap();
    let r = um2as(&[
        "angles",
        arg(&input),
        "-o",
        arg(&at(&dir, "toml.csv")),
        "--model",
        arg(&toml),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(
        read_csv(&at(&dir, "toml.csv")).raw_angles(),
        auto.raw_angles()
    );
    // TEST8's θ of C7-T1 runs from −7° to −182° through −90°, continuously.
    let theta = auto.angles(35, 0).to_degrees()[1];
    assert!((theta + 182.0).abs() < TOL_DEG, "{theta}");
}

#[test]
fn a_model_whose_markers_are_missing_names_them() {
    let dir = temp();
    let (_, _, trial) = gait(0.1);
    let input = at(&dir, "walk.tdc");
    write_trial(&trial, &input);
    let r = um2as(&["angles", arg(&input), "--model", "thesis"]);
    assert_eq!(r.code, 1);
    let line = r.one_line_error();
    assert!(
        line.contains(arg(&input))
            && line.contains("model 'thesis'")
            && line.contains("pelvis_front"),
        "{line}"
    );
    assert_eq!(r.stdout, "");
}

#[test]
fn no_built_in_model_fitting_is_an_error_naming_what_each_lacks() {
    let dir = temp();
    let (_, _, trial) = gait(0.1);
    let keep: Vec<usize> = (0..trial.markers())
        .filter(|&m| trial.labels()[m] != "head_y")
        .collect();
    let labels = keep.iter().map(|&m| trial.labels()[m].clone()).collect();
    let t = &trial;
    let xyz = (0..t.frames())
        .flat_map(|f| keep.iter().flat_map(move |&m| t.position(f, m)))
        .collect();
    let cut = um2as_core::trial::Trial::new(labels, 100.0, trial.unit(), xyz).unwrap();
    let input = at(&dir, "cut.csv");
    write_trial(&cut, &input);
    let r = um2as(&["angles", arg(&input)]);
    assert_eq!(r.code, 1);
    let line = r.one_line_error();
    assert!(
        line.contains("cut.csv")
            && line.contains("whole-body lacks head_y")
            && line.contains("--model"),
        "{line}"
    );
}

#[test]
fn an_unknown_joint_lists_the_valid_ids() {
    let dir = temp();
    let (model, _, trial) = gait(0.1);
    let input = at(&dir, "walk.tdc");
    write_trial(&trial, &input);
    for model_arg in [None, Some("whole-body")] {
        let mut args = vec!["angles", arg(&input), "--joints", "right_knee,elbow"];
        if let Some(m) = model_arg {
            args.extend(["--model", m]);
        }
        let r = um2as(&args);
        assert_eq!(r.code, 1);
        let line = r.one_line_error();
        assert!(line.contains("'elbow'"), "{line}");
        for j in &model.joints {
            assert!(line.contains(&j.id), "{line} lacks {}", j.id);
        }
    }
}

#[test]
fn a_malformed_trial_is_one_line_naming_file_line_and_field() {
    let dir = temp();
    let (_, _, trial) = gait(0.1);
    let input = at(&dir, "walk.tdc");
    write_trial(&trial, &input);
    break_field(&input, 9, 4, "1.2.3");
    let r = um2as(&["angles", arg(&input), "-o", arg(&at(&dir, "a.csv"))]);
    assert_eq!(r.code, 1);
    let line = r.one_line_error();
    assert!(
        line.starts_with("um2as: ") && line.contains(arg(&input)),
        "{line}"
    );
    assert!(
        line.contains("line 9") && line.contains("field 4") && line.contains("1.2.3"),
        "{line}"
    );
    assert_eq!(names_in(dir.path()), ["walk.tdc"]);

    let csv = at(&dir, "walk.csv");
    write_trial(&trial, &csv);
    break_field(&csv, 3, 7, "x");
    let r = um2as(&["angles", arg(&csv)]);
    let line = r.one_line_error();
    assert!(
        line.contains("walk.csv") && line.contains("line 3") && line.contains("field 7"),
        "{line}"
    );
}

#[test]
fn an_output_equal_to_the_input_is_refused_and_nothing_changes() {
    let dir = temp();
    let (_, _, trial) = gait(0.1);
    let input = at(&dir, "walk.csv");
    write_trial(&trial, &input);
    let before = std::fs::read(&input).unwrap();
    let same = dir.path().join(".").join("walk.csv");
    for out in [arg(&input), arg(&same)] {
        let r = um2as(&["angles", arg(&input), "-o", out]);
        assert_eq!(r.code, 1);
        let line = r.one_line_error();
        assert!(line.contains("refusing to overwrite an input"), "{line}");
    }
    assert_eq!(std::fs::read(&input).unwrap(), before);
    assert_eq!(names_in(dir.path()), ["walk.csv"]);
}

#[test]
fn a_write_that_fails_midway_leaves_no_file() {
    // A joint id with a comma cannot be written to CSV: the writer fails after the analysis,
    // inside the atomic write.
    let dir = temp();
    let (_, trial) = demo::test8_trial();
    let input = at(&dir, "test8.tdc");
    write_trial(&trial, &input);
    let mut model = builtin::thesis();
    model.joints[0].id = "c7,t1".into();
    let toml = at(&dir, "comma.toml");
    std::fs::write(&toml, model.to_toml()).unwrap();
    let out = at(&dir, "angles.csv");
    let r = um2as(&[
        "angles",
        arg(&input),
        "-o",
        arg(&out),
        "--model",
        arg(&toml),
    ]);
    assert_eq!(r.code, 1);
    assert!(r.one_line_error().contains("angles.csv"), "{}", r.stderr);
    assert_eq!(names_in(dir.path()), ["comma.toml", "test8.tdc"]);
}

#[test]
fn bad_models_and_formats_are_errors_naming_the_argument() {
    let dir = temp();
    let (_, trial) = demo::test8_trial();
    let input = at(&dir, "test8.tdc");
    write_trial(&trial, &input);
    let r = um2as(&["angles", arg(&input), "--model", "no-such-model"]);
    assert_eq!(r.code, 1);
    let line = r.one_line_error();
    assert!(
        line.contains("no-such-model") && line.contains("thesis, upper-limb, whole-body"),
        "{line}"
    );

    let toml = at(&dir, "broken.toml");
    std::fs::write(&toml, "name = \"x\"\nsegments = [\n  { id = 3 },\n]\n").unwrap();
    let r = um2as(&["angles", arg(&input), "--model", arg(&toml)]);
    assert_eq!(r.code, 1);
    let line = r.one_line_error();
    assert!(
        line.contains("broken.toml") && line.contains("line 3"),
        "{line}"
    );

    let r = um2as(&["angles", arg(&input), "-o", arg(&at(&dir, "angles.xlsx"))]);
    assert_eq!(r.code, 1);
    assert!(
        r.one_line_error()
            .contains("angles.xlsx: unknown file type"),
        "{}",
        r.stderr
    );

    let r = um2as(&["angles", arg(&input), "--format", "xlsx"]);
    assert_eq!(r.code, 2, "clap's usage error");
    let r = um2as(&["angles", arg(&input), "--sequence", "ZZZ"]);
    assert_eq!(r.code, 2, "clap's usage error");
    assert!(r.stderr.contains("ZXY, XYZ"), "{}", r.stderr);
}
