//! What a drawing of a model shows, laid out as the generated `drawing` function's array g: the
//! scalars first (each body's orientation, the contacts' shape sizes, the belts' span tensions),
//! then every drawn point's position in the ground (vehicle) frame. No symbolic work: the layout
//! names the quantities, `symbolic::drawing` derives them, and the emitter writes both (the
//! metadata `INFO.drawing` and the function) from this one list, so that they cannot disagree.
//! The metadata refers to points by name, and the scalars come first, so that a new body point
//! adds its own entries and moves no other's index.

use super::expr::Expr;
use super::model::{Contact, PointRef, Shape, Space, Spec, Vector};

/// A drawn point, the i-th: its position is g[s + d i ..][..d] (x, z or x, y, z; m), after the
/// s scalars, d the model's dimensions.
#[derive(Debug, Clone)]
pub struct DrawnPoint {
    /// `body.point`, `body.com`, `joint.parent` / `joint.child` (the joint's location in the
    /// parent's and the child's frame), `contact.center` or `ground.point`.
    pub name: String,
    /// `None`: fixed to ground.
    pub body: Option<usize>,
    pub local: Vector,
}

/// One scalar of g (they come first).
#[derive(Debug, Clone)]
pub enum Scalar {
    /// cos or sin of a body's absolute angle (planar).
    Cos(usize),
    Sin(usize),
    /// Entry `3 i + j` of a body's rotation matrix, the ground component i of body axis j
    /// (spatial).
    Rotation {
        body: usize,
        entry: usize,
    },
    /// A geometric value of the spec (a contact's radius, semi-axis or angle).
    Value(Expr),
    /// The tension (N) of span `span` of belt `belt`: the force a `force` output of that span
    /// reads.
    Tension {
        belt: usize,
        span: usize,
    },
}

/// A body: its centre of mass, named points and joint locations (indices into the points), and
/// the g index of its orientation: the cosine of its angle (the sine follows), or the first of
/// its rotation matrix's nine entries, row by row.
#[derive(Debug, Clone)]
pub struct DrawnBody {
    pub name: String,
    pub com: usize,
    pub points: Vec<usize>,
    /// Its own joint's location, then those of its children's joints: the segments between them
    /// are the body's skeleton.
    pub joints: Vec<usize>,
    pub orientation: usize,
}

/// A contact's shape (g indices of its sizes, m, and angle, rad, in the body frame).
#[derive(Debug, Clone, Copy)]
pub enum DrawnShape {
    Circle { radius: usize },
    Ellipse { a: usize, b: usize, angle: usize },
    Sphere { radius: usize },
    Ellipsoid { a: usize, b: usize, c: usize },
}

#[derive(Debug, Clone)]
pub struct DrawnContact {
    pub name: String,
    pub body: usize,
    pub center: usize,
    pub shape: DrawnShape,
    /// The surface's points (ground): a segment's two, a patch's three.
    pub surface: Vec<usize>,
}

#[derive(Debug, Clone)]
pub struct DrawnBelt {
    pub name: String,
    /// Its path points, from the driven end to the anchor.
    pub path: Vec<usize>,
    /// Where each span starts along the path: a span runs from the driven end or a friction
    /// pulley to the next pulley or the anchor, with one tension.
    pub spans: Vec<usize>,
    /// The g index of span 0's tension; span k's is at `tensions + k`.
    pub tensions: usize,
}

/// The whole layout: g has `scalars.len() + dimensions points.len()` entries. Points are referred
/// to by their index in `points`, scalars by their index in g.
#[derive(Debug, Clone, Default)]
pub struct Drawing {
    /// Each point's components: 2 (planar) or 3 (spatial).
    pub dimensions: usize,
    pub points: Vec<DrawnPoint>,
    pub scalars: Vec<Scalar>,
    pub bodies: Vec<DrawnBody>,
    pub contacts: Vec<DrawnContact>,
    /// Point-to-point springs: name and end points.
    pub springs: Vec<(String, [usize; 2])>,
    pub belts: Vec<DrawnBelt>,
}

impl Drawing {
    /// The number of entries of g.
    pub fn entries(&self) -> usize {
        self.scalars.len() + self.dimensions * self.points.len()
    }

    /// The index of the point named `name`, added if new.
    fn point(&mut self, name: String, body: Option<usize>, local: &Vector) -> usize {
        if let Some(i) = self.points.iter().position(|p| p.name == name) {
            return i;
        }
        self.points.push(DrawnPoint {
            name,
            body,
            local: local.clone(),
        });
        self.points.len() - 1
    }

    fn reference(&mut self, p: &PointRef) -> usize {
        self.point(p.label.clone(), p.body, &p.local)
    }

    /// The g index of a new scalar.
    fn scalar(&mut self, s: Scalar) -> usize {
        self.scalars.push(s);
        self.scalars.len() - 1
    }
}

/// The drawing of `spec`: bodies (in spec order, each with its centre of mass, its named points
/// and its joints), contacts, springs and belts.
pub fn drawing(spec: &Spec) -> Drawing {
    let mut d = Drawing {
        dimensions: spec.space.dimension(),
        ..Drawing::default()
    };
    let mut bodies = Vec::new();
    for (b, body) in spec.bodies.iter().enumerate() {
        let com = d.point(format!("{}.com", body.name), Some(b), &body.com);
        let points = body
            .points
            .iter()
            .map(|(name, at)| d.point(format!("{}.{name}", body.name), Some(b), at))
            .collect();
        let mut joints = Vec::new();
        for joint in spec.joints.iter().filter(|j| j.child == b) {
            joints.push(d.point(format!("{}.child", joint.name), Some(b), &joint.child_at));
        }
        for joint in spec.joints.iter().filter(|j| j.parent == Some(b)) {
            joints.push(d.point(format!("{}.parent", joint.name), Some(b), &joint.parent_at));
        }
        let orientation = match spec.space {
            Space::Planar => {
                let cos = d.scalar(Scalar::Cos(b));
                d.scalar(Scalar::Sin(b));
                cos
            }
            Space::Spatial => {
                let first = d.scalars.len();
                for entry in 0..9 {
                    d.scalar(Scalar::Rotation { body: b, entry });
                }
                first
            }
        };
        bodies.push(DrawnBody {
            name: body.name.clone(),
            com,
            points,
            joints,
            orientation,
        });
    }
    let contacts = spec.contacts.iter().map(|c| contact(&mut d, c)).collect();
    let springs = spec
        .springs
        .iter()
        .map(|s| (s.name.clone(), [d.reference(&s.from), d.reference(&s.to)]))
        .collect();
    let mut belts = Vec::new();
    for (i, belt) in spec.belts.iter().enumerate() {
        let path: Vec<usize> = belt.path.iter().map(|p| d.reference(&p.point)).collect();
        let spans: Vec<usize> = std::iter::once(0).chain(belt.pulleys()).collect();
        let tensions = d.scalars.len();
        for span in 0..spans.len() {
            d.scalar(Scalar::Tension { belt: i, span });
        }
        belts.push(DrawnBelt {
            name: belt.name.clone(),
            path,
            spans,
            tensions,
        });
    }
    Drawing {
        bodies,
        contacts,
        springs,
        belts,
        ..d
    }
}

fn contact(d: &mut Drawing, c: &Contact) -> DrawnContact {
    let center = d.point(format!("{}.center", c.name), Some(c.body), &c.center);
    let shape = match &c.shape {
        Shape::Circle { radius } => DrawnShape::Circle {
            radius: d.scalar(Scalar::Value(radius.clone())),
        },
        Shape::Ellipse { a, b, angle } => DrawnShape::Ellipse {
            a: d.scalar(Scalar::Value(a.clone())),
            b: d.scalar(Scalar::Value(b.clone())),
            angle: d.scalar(Scalar::Value(angle.clone())),
        },
        Shape::Sphere { radius } => DrawnShape::Sphere {
            radius: d.scalar(Scalar::Value(radius.clone())),
        },
        Shape::Ellipsoid { semi_axes } => {
            let [a, b, c] = semi_axes.clone().map(|x| d.scalar(Scalar::Value(x)));
            DrawnShape::Ellipsoid { a, b, c }
        }
    };
    DrawnContact {
        name: c.name.clone(),
        body: c.body,
        center,
        shape,
        surface: c.surface.points().iter().map(|p| d.reference(p)).collect(),
    }
}
