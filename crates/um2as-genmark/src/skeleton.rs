//! Where joint centres and markers sit, per segment: the geometry that Gen_Mark's forward
//! kinematics (eq. 4.1–4.9) moves, chosen so that the core's frame definitions recover every
//! segment frame exactly.
//!
//! Segment lengths come from the body height by Drillis & Contini's proportions as tabulated by
//! Winter (*Biomechanics and Motor Control of Human Movement*, 4th ed., 2009, Fig. 4.1), e.g.
//! thigh 0.245·H, shank 0.246·H, upper arm 0.186·H, forearm 0.146·H, hand 0.108·H; every length
//! can be overridden in [`Anthropometry`].
//!
//! The placement rules that make the round trip exact (all in the segment's own frame, whose
//! axes are those of the core's Conventions):
//! * A 3-marker unit: front and back x-markers at `(±a, 0, 0)` about the segment origin, the
//!   y-marker at `(0, b, 0)`.
//! * A 2-marker unit (thigh, calf, foot, forearm, hand): the pair at `(±a, 0, 0)` about the
//!   segment origin, which sits at the segment's distal end, `(0, −length, 0)` from its proximal
//!   joint centre; and that joint centre is the proximal unit's origin (pelvis origin = hip
//!   centre, thigh origin = knee centre, calf origin = ankle centre, upper-arm origin = elbow
//!   centre, forearm origin = wrist centre), so the y axis from the pair's midpoint to the
//!   proximal unit's midpoint runs exactly along the segment.

use nalgebra::Vector3;
use um2as_core::model::BodyModel;

/// Body dimensions in millimetres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anthropometry {
    /// Body height.
    pub height: f64,
    /// Hip joint centre to knee joint centre.
    pub thigh: f64,
    /// Knee to ankle.
    pub shank: f64,
    /// Ankle to the foot unit near the toes.
    pub foot: f64,
    /// Shoulder to elbow.
    pub upper_arm: f64,
    /// Elbow to wrist.
    pub forearm: f64,
    /// Wrist to the hand unit.
    pub hand: f64,
    /// Thorax origin (mid-trunk) to C7-T1 and to the shoulder line.
    pub upper_trunk: f64,
    /// Thorax origin to the lumbar-sacral joint.
    pub lower_trunk: f64,
    /// Lumbar-sacral joint to the hip joint centres.
    pub pelvis: f64,
    /// Half the distance between the hip joint centres.
    pub hip_half_width: f64,
    /// Half the distance between the shoulder joint centres.
    pub shoulder_half_width: f64,
    /// C7-T1 to the head's centre.
    pub neck: f64,
}

impl Anthropometry {
    /// Proportions of a body `height_m` metres tall (Winter 2009, after Drillis & Contini 1966).
    ///
    /// ```
    /// let a = um2as_genmark::skeleton::Anthropometry::from_height(1.75);
    /// assert!((a.thigh - 428.75).abs() < 1e-9);
    /// ```
    pub fn from_height(height_m: f64) -> Self {
        let h = height_m * 1000.0;
        Self {
            height: h,
            thigh: 0.245 * h,
            shank: 0.246 * h,
            foot: 0.117 * h,
            upper_arm: 0.186 * h,
            forearm: 0.146 * h,
            hand: 0.054 * h,
            upper_trunk: 0.144 * h,
            lower_trunk: 0.114 * h,
            pelvis: 0.030 * h,
            hip_half_width: 0.0955 * h * 0.9,
            shoulder_half_width: 0.1295 * h,
            neck: 0.090 * h,
        }
    }

    /// Height of the thorax origin above the floor (mid-trunk, between shoulder and hip).
    pub fn thorax_height(&self) -> f64 {
        0.674 * self.height
    }
}

/// Geometry of one joint: where its centre is in the proximal segment, and where the distal
/// segment's origin is relative to that centre (in the distal frame).
#[derive(Clone, Debug, PartialEq)]
pub struct JointGeometry {
    /// The joint id in the model.
    pub joint: String,
    /// Joint centre in the proximal segment's frame.
    pub centre_in_proximal: Vector3<f64>,
    /// Distal segment origin minus joint centre, in the distal segment's frame.
    pub distal_origin_from_centre: Vector3<f64>,
}

/// Markers carried by one segment, in its frame.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentMarkers {
    /// Segment id.
    pub segment: String,
    /// Labels and positions in the segment frame.
    pub markers: Vec<(String, Vector3<f64>)>,
}

/// Everything forward kinematics needs besides the model and the angles.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    /// The root segment (fixed, or moved along [`crate::motion::Motion::root_path`]).
    pub root: String,
    /// Root origin in the lab when the motion has no root path.
    pub root_origin: Vector3<f64>,
    /// One entry per joint of the model.
    pub joints: Vec<JointGeometry>,
    /// One entry per segment of the model.
    pub segments: Vec<SegmentMarkers>,
}

/// Half-spacing of a limb unit's x-pair, mm.
pub const LIMB_HALF: f64 = 50.0;
/// Half-spacing of a trunk, head or pelvis unit's x-pair, mm.
pub const TRUNK_HALF: f64 = 80.0;
/// Distance of a 3-marker unit's y-marker from its origin, mm.
pub const Y_MARKER: f64 = 100.0;

fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

fn unit(segment: &str, prefix: &str, half: f64, three: bool) -> SegmentMarkers {
    let mut markers = vec![
        (format!("{prefix}{segment}_front"), v(half, 0.0, 0.0)),
        (format!("{prefix}{segment}_back"), v(-half, 0.0, 0.0)),
    ];
    if three {
        markers.push((format!("{prefix}{segment}_y"), v(0.0, Y_MARKER, 0.0)));
    }
    SegmentMarkers {
        segment: format!("{prefix}{segment}"),
        markers,
    }
}

fn jg(joint: &str, centre: Vector3<f64>, origin: Vector3<f64>) -> JointGeometry {
    JointGeometry {
        joint: joint.to_owned(),
        centre_in_proximal: centre,
        distal_origin_from_centre: origin,
    }
}

/// The limb joints below the pelvis and shoulder, for one side (`side` = +1 right, −1 left).
fn limbs(
    a: &Anthropometry,
    prefix: &str,
    side: f64,
    hip_centre: Vector3<f64>,
) -> Vec<JointGeometry> {
    let down = |l: f64| v(0.0, -l, 0.0);
    let zero = Vector3::zeros();
    vec![
        jg(&format!("{prefix}hip"), hip_centre, down(a.thigh)),
        jg(&format!("{prefix}knee"), zero, down(a.shank)),
        jg(&format!("{prefix}ankle"), zero, down(a.foot)),
        jg(
            &format!("{prefix}shoulder"),
            v(0.0, a.upper_trunk, side * a.shoulder_half_width),
            down(a.upper_arm),
        ),
        jg(&format!("{prefix}elbow"), zero, down(a.forearm)),
        jg(&format!("{prefix}wrist"), zero, down(a.hand)),
    ]
}

fn limb_markers(prefix: &str) -> Vec<SegmentMarkers> {
    vec![
        unit("thigh", prefix, LIMB_HALF, false),
        unit("calf", prefix, LIMB_HALF, false),
        unit("foot", prefix, LIMB_HALF, false),
        unit("upper_arm", prefix, LIMB_HALF, true),
        unit("forearm", prefix, LIMB_HALF, false),
        unit("hand", prefix, LIMB_HALF, false),
    ]
}

/// Geometry for [`um2as_core::model::builtin::thesis`] (right side).
pub fn thesis(a: &Anthropometry) -> Skeleton {
    let mut joints = vec![
        jg("c7_t1", v(0.0, a.upper_trunk, 0.0), v(0.0, a.neck, 0.0)),
        jg(
            "lumbar_sacral",
            v(0.0, -a.lower_trunk, 0.0),
            v(0.0, -a.pelvis, a.hip_half_width),
        ),
    ];
    joints.extend(limbs(a, "", 1.0, Vector3::zeros()));
    let mut segments = vec![
        unit("head", "", TRUNK_HALF, true),
        unit("thorax", "", TRUNK_HALF, true),
        unit("pelvis", "", TRUNK_HALF, true),
    ];
    segments.extend(limb_markers(""));
    Skeleton {
        root: "thorax".into(),
        root_origin: v(0.0, a.thorax_height(), 0.0),
        joints,
        segments,
    }
}

/// Geometry for [`um2as_core::model::builtin::whole_body`].
pub fn whole_body(a: &Anthropometry) -> Skeleton {
    let w = a.hip_half_width;
    let mut joints = vec![
        jg("c7_t1", v(0.0, a.upper_trunk, 0.0), v(0.0, a.neck, 0.0)),
        jg(
            "lumbar_sacral",
            v(0.0, -a.lower_trunk, 0.0),
            v(0.0, -a.pelvis, 0.0),
        ),
    ];
    joints.extend(limbs(a, "right_", 1.0, v(0.0, 0.0, w)));
    joints.extend(limbs(a, "left_", -1.0, v(0.0, 0.0, -w)));
    let pelvis = SegmentMarkers {
        segment: "pelvis".into(),
        markers: vec![
            ("pelvis_right_front".into(), v(TRUNK_HALF, 0.0, w)),
            ("pelvis_right_back".into(), v(-TRUNK_HALF, 0.0, w)),
            ("pelvis_left_front".into(), v(TRUNK_HALF, 0.0, -w)),
            ("pelvis_left_back".into(), v(-TRUNK_HALF, 0.0, -w)),
        ],
    };
    let mut segments = vec![
        unit("head", "", TRUNK_HALF, true),
        unit("thorax", "", TRUNK_HALF, true),
        pelvis,
    ];
    segments.extend(limb_markers("right_"));
    segments.extend(limb_markers("left_"));
    Skeleton {
        root: "thorax".into(),
        root_origin: v(0.0, a.thorax_height(), 0.0),
        joints,
        segments,
    }
}

/// Geometry for [`um2as_core::model::builtin::upper_limb`]: `m2` at the trunk origin, `m1`
/// above it, `m3` at the shoulder centre, `m4` at the elbow centre, `m5`/`m6` either side of
/// the wrist centre, `m7` on the hand.
pub fn upper_limb(a: &Anthropometry) -> Skeleton {
    let down = |l: f64| v(0.0, -l, 0.0);
    let zero = Vector3::zeros();
    let shoulder = v(0.0, a.upper_trunk, a.shoulder_half_width);
    let joints = vec![
        jg("shoulder", shoulder, down(a.upper_arm)),
        jg("elbow", zero, down(a.forearm)),
        jg("wrist", zero, down(a.hand)),
    ];
    let segments = vec![
        SegmentMarkers {
            segment: "trunk".into(),
            markers: vec![
                ("m1".into(), v(0.0, 200.0, 0.0)),
                ("m2".into(), zero),
                ("m3".into(), shoulder),
            ],
        },
        SegmentMarkers {
            segment: "upper_arm".into(),
            markers: vec![("m4".into(), zero)],
        },
        SegmentMarkers {
            segment: "forearm".into(),
            markers: vec![
                ("m5".into(), v(0.0, 0.0, -25.0)),
                ("m6".into(), v(0.0, 0.0, 25.0)),
            ],
        },
        SegmentMarkers {
            segment: "hand".into(),
            markers: vec![("m7".into(), zero)],
        },
    ];
    Skeleton {
        root: "trunk".into(),
        root_origin: v(0.0, a.thorax_height(), 0.0),
        joints,
        segments,
    }
}

/// The geometry for a built-in model by its name, if there is one.
pub fn for_model(model: &BodyModel, a: &Anthropometry) -> Option<Skeleton> {
    match model.name.as_str() {
        "thesis" => Some(thesis(a)),
        "whole-body" => Some(whole_body(a)),
        "upper-limb" => Some(upper_limb(a)),
        _ => None,
    }
}
