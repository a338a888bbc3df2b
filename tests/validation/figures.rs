//! The report's figures: per-joint relative error of TEST8 like the thesis's Appendix D, and
//! error SD against noise level for the noise study.

use crate::noise_study::Study;
use crate::plot::{Figure, PALETTE, Panel, Series};
use crate::test8_paths::Run;
use plotters::chart::SeriesLabelPosition;

/// The rotation names, in column order.
pub const ROTATIONS: [&str; 3] = ["φ", "θ", "ψ"];

/// The relative error (eq. 4.10) of one joint against frame, one panel per path.
pub fn test8_joint(runs: &[Run], joint: usize) -> Figure {
    let name = &runs[0].joints[joint];
    let panels = runs
        .iter()
        .map(|run| {
            let series = (0..3)
                .map(|r| Series {
                    label: format!("{} (about {})", ROTATIONS[r], ["z", "x'", "y''"][r]),
                    points: run.series(joint, r),
                    colour: PALETTE[r],
                })
                .collect();
            Panel {
                title: run.path.plot_title(),
                x_label: "frame".to_owned(),
                y_label: "relative error (%)".to_owned(),
                series,
                log: false,
                // Frames 1–36, with room on the right for the legend.
                x_range: Some((0.0, 42.0)),
                x_ticks: None,
                legend: Some(SeriesLabelPosition::UpperRight),
            }
        })
        .collect();
    Figure {
        title: format!("TEST8: {name} angles, relative error (eq. 4.10)"),
        panels,
        columns: 1,
        size: (1000, 380 * runs.len() as u32 + 50),
    }
}

/// Error SD against noise level, log-log, one panel per rotation and one line per joint.
pub fn noise(study: &Study) -> Figure {
    let unit = study.source.unit();
    let panels = (0..3)
        .map(|r| Panel {
            title: format!("{} error SD", ROTATIONS[r]),
            x_label: format!("noise σ ({unit})"),
            y_label: "angle error SD (°)".to_owned(),
            series: study
                .joints
                .iter()
                .enumerate()
                .map(|(j, name)| Series {
                    label: name.clone(),
                    points: study
                        .levels
                        .iter()
                        .zip(&study.sd)
                        .map(|(x, sd)| (*x, sd[j][r]))
                        .collect(),
                    colour: PALETTE[j],
                })
                .collect(),
            log: true,
            x_range: Some((
                study.levels[0] / 1.25,
                study.levels[study.levels.len() - 1] * 1.25,
            )),
            x_ticks: Some(study.levels.clone()),
            legend: (r == 0).then_some(SeriesLabelPosition::UpperLeft),
        })
        .collect();
    Figure {
        title: format!(
            "Noise study, thesis one-side model, gait cycle: {}",
            study.source.label()
        ),
        panels,
        columns: 3,
        size: (1800, 640),
    }
}
