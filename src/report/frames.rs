//! The animation's frames: the model's drawing g ([`Model::drawing`], laid out as
//! [`ModelInfo::drawing`] says) at every [`FRAME_STEP`] of a recorded crash, with the vehicle's
//! deceleration, and the drawing's layout itself, as the page's JSON. Nothing here knows a
//! model's names: what is drawn is what the generated drawing lists.
//!
//! [`Model::drawing`]: occupant_generated::Model::drawing
//! [`ModelInfo::drawing`]: occupant_generated::ModelInfo::drawing

use occupant_analysis::crash::CrashResult;
use occupant_generated::{Drawing, DrawnShape, ModelInfo};
use occupant_runtime::System;
use serde::Serialize;

use super::compact;

/// Time between the animation's frames, s (the crash is recorded every 0.1 ms; every fifth
/// sample keeps the page at a few MB with the motion still smooth).
pub const FRAME_STEP: f64 = 5e-4;

/// One case's animation: the drawing's layout and g at each frame.
#[derive(Serialize)]
pub struct Animation {
    pub label: String,
    pub layout: Layout,
    /// Frame times, ms.
    pub t: Vec<f64>,
    /// g at each frame (m, cos and sin or rotation matrices, shape sizes in m and rad, span
    /// tensions in N).
    pub frames: Vec<Vec<f64>>,
    /// The vehicle's deceleration (the crash pulse w) at each frame, m/s^2.
    pub deceleration: Vec<f64>,
}

/// [`Drawing`] as JSON: points by their index i in `points` (at g[scalars + d i] to
/// g[scalars + d i + d - 1], d = `dimensions`), scalars by their index in g.
#[derive(Serialize)]
pub struct Layout {
    /// 2 (a planar model: x, z) or 3 (spatial: x, y, z): the page draws a planar model's plane,
    /// and a spatial model from the side (x-z) and from the front (y-z).
    pub dimensions: usize,
    /// The number of scalars before the points in g.
    pub scalars: usize,
    /// Each point's body (into `bodies`), or `None` for a ground point.
    pub points: Vec<Option<usize>>,
    pub bodies: Vec<Body>,
    pub contacts: Vec<Contact>,
    pub springs: Vec<[usize; 2]>,
    pub belts: Vec<Belt>,
}

#[derive(Serialize)]
pub struct Body {
    pub name: &'static str,
    /// Whether the body is the occupant's (role `occupant`; every body when the spec declares
    /// none), drawn stronger than the restraint's own bodies.
    pub occupant: bool,
    pub com: usize,
    pub points: Vec<usize>,
    pub joints: Vec<usize>,
    /// g index of its orientation: cos and sin of its angle (planar), its rotation matrix row
    /// by row (spatial).
    pub orientation: usize,
}

#[derive(Serialize)]
pub struct Contact {
    pub body: usize,
    pub center: usize,
    /// g indices: `[radius]` of a circle or sphere, `[a, b, angle]` of an ellipse, `[a, b, c]`
    /// of an ellipsoid (semi-axes along its body's axes).
    pub shape: Vec<usize>,
    /// The surface's points: a segment's two (planar), a patch's corner and its two edges' ends
    /// (spatial).
    pub surface: Vec<usize>,
}

#[derive(Serialize)]
pub struct Belt {
    pub name: &'static str,
    pub path: Vec<usize>,
    pub spans: &'static [usize],
    pub tensions: usize,
}

impl Layout {
    pub fn of(info: &'static ModelInfo) -> Self {
        let drawing: &Drawing = &info.drawing;
        let occupant = info.roles.occupant.map(|o| o.bodies);
        // The generated metadata names only points it lists.
        let point = |name: &str| {
            drawing
                .point(name)
                .expect("the drawing's metadata names its own points")
        };
        let points = |names: &[&str]| names.iter().map(|n| point(n)).collect();
        Layout {
            dimensions: drawing.dimensions,
            scalars: drawing.scalars,
            points: drawing.points.iter().map(|p| p.body).collect(),
            bodies: drawing
                .bodies
                .iter()
                .map(|b| Body {
                    name: b.name,
                    occupant: occupant.is_none_or(|bodies| bodies.contains(&b.name)),
                    com: point(b.com),
                    points: points(b.points),
                    joints: points(b.joints),
                    orientation: b.orientation,
                })
                .collect(),
            contacts: drawing
                .contacts
                .iter()
                .map(|c| Contact {
                    body: c.body,
                    center: point(c.center),
                    shape: match c.shape {
                        DrawnShape::Circle { radius } | DrawnShape::Sphere { radius } => {
                            vec![radius]
                        }
                        DrawnShape::Ellipse { a, b, angle } => vec![a, b, angle],
                        DrawnShape::Ellipsoid { a, b, c } => vec![a, b, c],
                    },
                    surface: points(c.surface),
                })
                .collect(),
            springs: drawing.springs.iter().map(|s| s.ends.map(point)).collect(),
            belts: drawing
                .belts
                .iter()
                .map(|b| Belt {
                    name: b.name,
                    path: points(b.path),
                    spans: b.spans,
                    tensions: b.tensions,
                })
                .collect(),
        }
    }
}

/// The frames of `run`, a crash of `system`, every [`FRAME_STEP`] (and the last sample).
pub fn animation(label: &str, system: &System, run: &CrashResult) -> Animation {
    let times = run.times();
    let step = match times {
        [t0, t1, ..] => ((FRAME_STEP / (t1 - t0)).round() as usize).max(1),
        _ => 1,
    };
    let mut samples: Vec<usize> = (0..run.len()).step_by(step).collect();
    if run.len() > 1 && samples.last() != Some(&(run.len() - 1)) {
        samples.push(run.len() - 1);
    }
    let info = system.info();
    let mut g = vec![0.0; info.drawing.entries];
    let pulse = run.pulse();
    let frames = samples
        .iter()
        .map(|&k| {
            system
                .model()
                .drawing(system.params(), run.q(k), run.qd(k), run.inputs(k), &mut g);
            g.iter().map(|&v| compact(v)).collect()
        })
        .collect();
    Animation {
        label: label.to_owned(),
        layout: Layout::of(info),
        t: samples.iter().map(|&k| compact(1e3 * times[k])).collect(),
        frames,
        deceleration: samples.iter().map(|&k| compact(pulse[k])).collect(),
    }
}
