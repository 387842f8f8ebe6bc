//! The generated drawing (`INFO.drawing`, `Model::drawing`) against what the geometry must
//! satisfy whatever the state: a revolute joint's location is the same point on its parent and
//! on its child, every body moves rigidly (the vectors between its points keep their lengths and
//! turn by the angle its own cos and sin say), ground points stay, and the belt's span tensions
//! and a point's position are what the outputs of the same quantities read.

mod common;

use common::{defaults, Rng};
use occupant_generated::{design, reference, Drawing, Model};

/// g at state (q, qd) with the inputs `u`.
fn draw(model: &dyn Model, q: &[f64], qd: &[f64], u: &[f64]) -> Vec<f64> {
    let info = model.info();
    let mut g = vec![f64::NAN; info.drawing.entries];
    model.drawing(&defaults(model), q, qd, u, &mut g);
    g
}

fn point(d: &Drawing, g: &[f64], name: &str) -> [f64; 2] {
    d.position(g, name)
        .unwrap_or_else(|| panic!("no drawn point {name}"))
}

/// The spec's initial state perturbed by up to `r` (m or rad, m/s or rad/s).
fn state(model: &dyn Model, rng: &mut Rng, r: f64) -> (Vec<f64>, Vec<f64>) {
    let c = model.info().coordinates;
    let q = c
        .iter()
        .map(|c| c.initial_position + rng.uniform(-r, r))
        .collect();
    let qd = c.iter().map(|_| rng.uniform(-r, r)).collect();
    (q, qd)
}

fn check_geometry(model: &dyn Model, revolute: &[&str]) {
    let info = model.info();
    let d = &info.drawing;
    let u = vec![0.0; info.nu()];
    let (q0, qd0) = state(model, &mut Rng::new(0), 0.0);
    let g0 = draw(model, &q0, &qd0, &u);
    assert!(
        g0.iter().all(|v| v.is_finite()),
        "{}: every entry written",
        info.name
    );
    let mut rng = Rng::new(7);
    for _ in 0..50 {
        let (q, qd) = state(model, &mut rng, 0.3);
        let g = draw(model, &q, &qd, &u);
        for joint in revolute {
            let pa = point(d, &g, &format!("{joint}.parent"));
            let pb = point(d, &g, &format!("{joint}.child"));
            assert!(
                (pa[0] - pb[0]).hypot(pa[1] - pb[1]) < 1e-12,
                "{}: joint {joint} apart: {pa:?} {pb:?}",
                info.name
            );
        }
        for p in d.points.iter().filter(|p| p.body.is_none()) {
            assert_eq!(
                point(d, &g, p.name),
                point(d, &g0, p.name),
                "{} stays",
                p.name
            );
        }
        for body in d.bodies {
            let (c, s) = (g[body.orientation], g[body.orientation + 1]);
            let (c0, s0) = (g0[body.orientation], g0[body.orientation + 1]);
            assert!((c * c + s * s - 1.0).abs() < 1e-12);
            // The rotation from the initial to this state: R(theta - theta0).
            let (cr, sr) = (c * c0 + s * s0, s * c0 - c * s0);
            let b = d.bodies.iter().position(|b| b == body);
            let members: Vec<&str> = d
                .points
                .iter()
                .filter(|p| p.body == b)
                .map(|p| p.name)
                .collect();
            let listed = || body.points.iter().chain(body.joints);
            assert!(members.contains(&body.com) && listed().all(|p| members.contains(p)));
            for &member in &members {
                let (v, v0) = (
                    sub(point(d, &g, member), point(d, &g, body.com)),
                    sub(point(d, &g0, member), point(d, &g0, body.com)),
                );
                let turned = [cr * v0[0] - sr * v0[1], sr * v0[0] + cr * v0[1]];
                assert!(
                    (v[0] - turned[0]).abs() < 1e-12 && (v[1] - turned[1]).abs() < 1e-12,
                    "{}: {member} does not move with {}: {v:?} vs {turned:?}",
                    info.name,
                    body.name
                );
            }
        }
    }
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

#[test]
fn the_design_models_drawing_is_rigid_and_jointed() {
    check_geometry(
        &design::Design,
        &[
            "lumbar",
            "thoracic",
            "neck_base",
            "head_nod",
            "shoulder",
            "hip",
            "knee",
        ],
    );
}

#[test]
fn the_reference_models_drawing_is_rigid_and_jointed() {
    let model = &reference::Reference;
    let info = model.info();
    // Every joint of the reference model with a parent body is a hinge but the sternum's slide.
    let revolute: Vec<String> = info
        .drawing
        .points
        .iter()
        .filter_map(|p| p.name.strip_suffix(".parent").map(str::to_owned))
        .filter(|j| j != "chest")
        .collect();
    assert!(revolute.len() >= 10, "{revolute:?}");
    let revolute: Vec<&str> = revolute.iter().map(String::as_str).collect();
    check_geometry(model, &revolute);
}

/// The span tensions and a point's position in g are what the outputs `F_retractor`,
/// `F_shoulder`, `F_lap` and `chest_x` read, at states with the belt taut and slipping.
#[test]
fn the_drawings_tensions_and_positions_are_the_outputs() {
    let model = &design::Design;
    let info = model.info();
    let d = &info.drawing;
    let out = |name: &str| info.outputs.iter().position(|o| o.name == name).unwrap();
    let belt = &d.belts[0];
    assert_eq!(
        belt.spans,
        &[0, 1, 4],
        "spans start at the driven end, the D-ring, the buckle"
    );
    let chest = d.scalars + 2 * d.point("thorax.accelerometer").unwrap();
    let mut rng = Rng::new(3);
    let mut taut = 0;
    for _ in 0..200 {
        let (q, qd) = state(model, &mut rng, 0.2);
        let u = [rng.uniform(0.0, 5e3), rng.uniform(0.0, 300.0)];
        let g = draw(model, &q, &qd, &u);
        let mut y = vec![0.0; info.ny()];
        model.outputs(&defaults(model), &q, &qd, &vec![0.0; info.nq()], &u, &mut y);
        for (span, name) in ["F_retractor", "F_shoulder", "F_lap"].iter().enumerate() {
            let (t, f) = (g[belt.tensions + span], y[out(name)]);
            assert!(
                (t - f).abs() <= 1e-9 * f.abs().max(1.0),
                "{name}: {t} vs {f}"
            );
        }
        taut += usize::from(y[out("F_retractor")] > 0.0);
        assert_eq!(g[chest], y[out("chest_x")]);
    }
    assert!(taut > 20, "only {taut} states with the belt taut");
}

/// The spatial models' drawings (three components per point, each body's rotation matrix): at
/// random states every body's nine entries form a rotation (orthonormal, determinant 1), its
/// points move rigidly with it (p - com = R R0^T (p0 - com0)), ground points stay, and every
/// joint drawn on both its bodies (all rotational, but spatial_slider_arm's `slide`) is one
/// point on both; belt_3d's bob is where its outputs put it, and the contacts' shapes are the
/// spec's sizes.
#[test]
fn the_spatial_models_drawings_are_rigid_and_jointed() {
    let spatial: Vec<&(dyn Model + Sync)> = occupant_generated::MODELS
        .iter()
        .copied()
        .filter(|m| m.info().drawing.dimensions == 3)
        .collect();
    assert!(
        spatial.len() >= 10,
        "{} spatial models drawn",
        spatial.len()
    );
    let mut rng = Rng::new(11);
    for model in spatial {
        let info = model.info();
        let d = &info.drawing;
        let u = vec![0.0; info.nu()];
        let (q0, qd0) = state(model, &mut Rng::new(0), 0.0);
        let g0 = draw(model, &q0, &qd0, &u);
        assert!(g0.iter().all(|v| v.is_finite()), "{}", info.name);
        let at = |g: &[f64], name: &str| -> [f64; 3] {
            let p = d.components(g, name).expect("a drawn point");
            [p[0], p[1], p[2]]
        };
        let rotation = |g: &[f64], b: usize| -> [[f64; 3]; 3] {
            let o = d.bodies[b].orientation;
            [0, 1, 2].map(|i| [0, 1, 2].map(|j| g[o + 3 * i + j]))
        };
        for _ in 0..20 {
            let (q, qd) = state(model, &mut rng, 0.3);
            let g = draw(model, &q, &qd, &u);
            for (b, body) in d.bodies.iter().enumerate() {
                let (r, r0) = (rotation(&g, b), rotation(&g0, b));
                for i in 0..3 {
                    for j in 0..3 {
                        let dot: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                        let unit = f64::from(u8::from(i == j));
                        assert!(
                            (dot - unit).abs() < 1e-12,
                            "{}: R of {}",
                            info.name,
                            body.name
                        );
                    }
                }
                let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                    - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                    + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
                assert!(
                    (det - 1.0).abs() < 1e-12,
                    "{}: det R of {}",
                    info.name,
                    body.name
                );
                let members = d.points.iter().filter(|p| p.body == Some(b));
                for member in members {
                    let (p, c, p0, c0) = (
                        at(&g, member.name),
                        at(&g, body.com),
                        at(&g0, member.name),
                        at(&g0, body.com),
                    );
                    let v0 = [0, 1, 2].map(|k| p0[k] - c0[k]);
                    // R R0^T v0.
                    let local = [0, 1, 2].map(|j| (0..3).map(|k| r0[k][j] * v0[k]).sum::<f64>());
                    for k in 0..3 {
                        let turned: f64 = (0..3).map(|j| r[k][j] * local[j]).sum();
                        assert!(
                            (p[k] - c[k] - turned).abs() < 1e-12,
                            "{}: {} does not move with {}",
                            info.name,
                            member.name,
                            body.name
                        );
                    }
                }
            }
            for p in d.points {
                if p.body.is_none() {
                    assert_eq!(at(&g, p.name), at(&g0, p.name), "{} stays", p.name);
                }
                if let Some(joint) = p.name.strip_suffix(".parent") {
                    // A prismatic joint between bodies moves its child's point along the
                    // axis: the slides are apart by their coordinate.
                    let slides = [
                        ("spatial_slider_arm", "slide"),
                        ("reference_3d", "chest"),
                        ("reference_3d", "shoulder_slide"),
                    ];
                    if !slides.contains(&(info.name, joint)) {
                        let (a, b) = (at(&g, p.name), at(&g, &format!("{joint}.child")));
                        let apart = (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max);
                        assert!(
                            apart < 1e-12,
                            "{}: joint {joint} apart by {apart}",
                            info.name
                        );
                    }
                }
            }
            if info.name == "belt_3d" {
                let mut y = vec![0.0; info.ny()];
                model.outputs(&defaults(model), &q, &qd, &vec![0.0; info.nq()], &u, &mut y);
                let out = |n: &str| y[info.outputs.iter().position(|o| o.name == n).unwrap()];
                assert_eq!(
                    at(&g, "arm.bob"),
                    [out("bob_x"), out("bob_y"), out("bob_z")]
                );
            }
        }
        for c in d.contacts {
            let p = |n: &str| {
                info.parameters
                    .iter()
                    .find(|p| p.name == n)
                    .unwrap()
                    .default
            };
            match (info.name, c.shape) {
                ("rolling_ball", occupant_generated::DrawnShape::Sphere { radius }) => {
                    assert_eq!(g0[radius], p("r_ball"))
                }
                (
                    "tumbling_ellipsoid",
                    occupant_generated::DrawnShape::Ellipsoid { a, b, c: cc },
                ) => {
                    assert_eq!(
                        [g0[a], g0[b], g0[cc]],
                        [p("a_body"), p("b_body"), p("c_body")]
                    )
                }
                // design.yaml's and reference.yaml's circles of radius r seen from the side, b wide.
                (
                    "design_3d" | "design_3d_harness" | "reference_3d",
                    occupant_generated::DrawnShape::Ellipsoid { a, b, c: cc },
                ) => {
                    assert!(
                        g0[a] == g0[cc] && g0[b] > g0[a] && g0[a] > 0.0,
                        "{:?}",
                        [g0[a], g0[b], g0[cc]]
                    )
                }
                (name, shape) => panic!("{name}: unexpected contact shape {shape:?}"),
            }
            assert_eq!(c.surface.len(), 3, "a patch's three points");
        }
    }
}
