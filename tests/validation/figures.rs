//! The report's figures: per-joint relative error of TEST8 like the thesis's Appendix D, and
//! error SD against noise level for the noise study.

use crate::noise_study::Study;
use crate::plot::{Figure, PALETTE, Panel, Series};
use crate::test8_paths::{Path, Run};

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
                    label: format!("{} ({})", ROTATIONS[r], ["z", "x′", "y″"][r]),
                    points: run.series(joint, r),
                    colour: PALETTE[r],
                })
                .collect();
            let note = if run.path == Path::NoisyCameras { "; frames near gimbal lock left out" } else { "" };
            Panel {
                title: format!("{}{note}", run.path.label()),
                x_label: "frame".to_owned(),
                y_label: "relative error (%)".to_owned(),
                series,
                log: false,
                legend: true,
            }
        })
        .collect();
    Figure {
        title: format!("TEST8: {name} angles, relative error (eq. 4.10)"),
        panels,
        columns: 1,
        size: (1100, 420 * runs.len() as u32 + 50),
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
                    points: study.levels.iter().zip(&study.sd).map(|(x, sd)| (*x, sd[j][r])).collect(),
                    colour: PALETTE[j],
                })
                .collect(),
            log: true,
            legend: r == 0,
        })
        .collect();
    Figure {
        title: format!("Noise study, thesis one-side model, gait cycle: {}", study.source.label()),
        panels,
        columns: 3,
        size: (1800, 640),
    }
}
