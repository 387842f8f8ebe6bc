//! One generated Rust module per model: metadata constants, the model's arguments as structs of
//! named fields, one function per quantity over fixed-size arrays, and the `Model`
//! implementation over slices.

use std::collections::{BTreeSet, HashMap};

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use symbolica::prelude::*;

use super::expression::{ident, number};
use super::function::{emit, Arg, Entry, Function, Output, Symbols};
use crate::spec::drawing::{Drawing, DrawnShape};
use crate::spec::{CoordinateKind, InputKind, JointKind, Spec};
use crate::symbolic::{symbols::symbols, Equations};
use crate::Error;

/// Size and cost of an emitted model, for the scaling table.
#[derive(Debug, Clone, Default)]
pub struct Stats {
    /// Operations of `dynamics` (M and k + Q_nc), the forward-dynamics hot path.
    pub dynamics_ops: usize,
    /// Operations of all functions together.
    pub total_ops: usize,
}

/// The module's Rust source, formatted.
pub fn module(
    spec: &Spec,
    eq: &Equations,
    header: &str,
    file_name: &str,
) -> Result<(String, Stats), Error> {
    let s = symbols();
    let (nq, nu, ny) = (
        spec.coordinates.len(),
        spec.inputs.len(),
        spec.outputs.len(),
    );
    let coordinate = |i: usize| spec.coordinates[i].name.as_str();
    let input = |i: usize| spec.inputs[i].name.as_str();
    let output = |i: usize| spec.outputs[i].name.as_str();

    // Base symbols as fields of the argument structs; every symbol's printed name.
    let mut base: HashMap<Symbol, (Arg, String)> = HashMap::new();
    for (i, c) in spec.coordinates.iter().enumerate() {
        base.insert(s.q[i], (Arg::Positions, c.name.clone()));
        base.insert(s.v[i], (Arg::Velocities, c.name.clone()));
        base.insert(s.a[i], (Arg::Accelerations, c.name.clone()));
    }
    for (i, p) in spec.parameters.iter().enumerate() {
        base.insert(s.p[i], (Arg::Parameters, p.name.clone()));
    }
    for (i, u) in spec.inputs.iter().enumerate() {
        base.insert(s.u[i], (Arg::Inputs, u.name.clone()));
    }
    let sort_names = eq.graph.names();
    let symbols_in_code = Symbols {
        base: &base,
        sort_names: &sort_names,
    };

    // Each entry's place through the named indices (`coordinate::lumbar`, `output::a_chest`).
    let at_coordinate = |i: usize| index("coordinate", coordinate(i));
    let at_output = |i: usize| index("output", output(i));
    let at_input = |i: usize| index("input", input(i));
    // Row r, column c of a row-major matrix with `columns` columns (a constant's name).
    let at_matrix = |r: TokenStream, c: TokenStream, columns: &str| {
        let columns = ident(columns);
        quote!(#r * #columns + #c)
    };
    let upper: Vec<(usize, usize)> = (0..nq).flat_map(|i| (i..nq).map(move |j| (i, j))).collect();

    let layout = crate::spec::drawing::drawing(spec);

    let m_at = |i: usize, j: usize| at_matrix(at_coordinate(i), at_coordinate(j), "NQ");
    // M is symmetric: its upper triangle is evaluated, then mirrored.
    let mass = || Output {
        array: "m",
        len: quote!(NQ * NQ),
        entries: upper
            .iter()
            .map(|&(i, j)| Entry {
                index: i * nq + j,
                at: m_at(i, j),
                value: eq.mass[i][j].clone(),
            })
            .collect(),
        mirror: upper
            .iter()
            .filter(|(i, j)| i != j)
            .map(|&(i, j)| (m_at(j, i), i * nq + j))
            .collect(),
    };
    let by_coordinate = Axis {
        place: &at_coordinate,
        count: "NQ",
        len: nq,
    };
    let by_output = Axis {
        place: &at_output,
        count: "NY",
        len: ny,
    };
    let by_input = Axis {
        place: &at_input,
        count: "NU",
        len: nu,
    };
    // An array of `values`: a vector along `rows`, or row-major over `rows` x `columns`.
    let array = |array: &'static str, values: &[Atom], rows: Axis, columns: Option<Axis>| Output {
        array,
        len: match columns {
            None => {
                let r = ident(rows.count);
                quote!(#r)
            }
            Some(c) => {
                let (r, c) = (ident(rows.count), ident(c.count));
                quote!(#r * #c)
            }
        },
        entries: values
            .iter()
            .enumerate()
            .map(|(index, v)| Entry {
                index,
                at: match columns {
                    None => (rows.place)(index),
                    Some(c) => at_matrix(
                        (rows.place)(index / c.len),
                        (c.place)(index % c.len),
                        c.count,
                    ),
                },
                value: v.clone(),
            })
            .collect(),
        mirror: Vec::new(),
    };
    let vector = |name, values: &[Atom]| array(name, values, by_coordinate, None);
    let square = |name, values: &[Atom]| array(name, values, by_coordinate, Some(by_coordinate));
    use Arg::{
        Accelerations as Qdd, Inputs as U, Parameters as P, Positions as Q, Velocities as Qd,
    };
    let functions = [
        Function {
            name: "mass_matrix",
            doc: " M(q), row-major.",
            args: &[P, Q],
            outputs: vec![mass()],
            returns: None,
        },
        Function {
            name: "bias_forces",
            doc: " k(q, qd): Coriolis, centrifugal and conservative forces.",
            args: &[P, Q, Qd],
            outputs: vec![vector("k", &eq.bias)],
            returns: None,
        },
        Function {
            name: "nonconservative_forces",
            doc: " Q_nc(q, qd, u): dampers, contacts, belts, loads and the acceleration field.",
            args: &[P, Q, Qd, U],
            outputs: vec![vector("qnc", &eq.nonconservative)],
            returns: None,
        },
        Function {
            name: "dynamics",
            doc: " M(q) and f = k + Q_nc together, sharing intermediates.",
            args: &[P, Q, Qd, U],
            outputs: vec![mass(), vector("f", &eq.forces)],
            returns: None,
        },
        Function {
            name: "force_jacobians",
            doc: " df/dq, df/dqd and df/du of f = k + Q_nc, row-major.",
            args: &[P, Q, Qd, U],
            outputs: vec![
                square("df_dq", &eq.force_jacobians[0]),
                square("df_dqd", &eq.force_jacobians[1]),
                array("df_du", &eq.force_jacobians[2], by_coordinate, Some(by_input)),
            ],
            returns: None,
        },
        Function {
            name: "mass_matrix_derivative",
            doc: " d(M(q) qdd)/dq, row-major.",
            args: &[P, Q, Qdd],
            outputs: vec![square("dma_dq", &eq.inertial_jacobian)],
            returns: None,
        },
        Function {
            name: "outputs",
            doc: " Outputs y(q, qd, qdd, u).",
            args: &[P, Q, Qd, Qdd, U],
            outputs: vec![array("y", &eq.outputs, by_output, None)],
            returns: None,
        },
        Function {
            name: "output_jacobians",
            doc: " dy/dq, dy/dqd, dy/dqdd and dy/du, row-major.",
            args: &[P, Q, Qd, Qdd, U],
            outputs: vec![
                array("dy_dq", &eq.output_jacobians[0], by_output, Some(by_coordinate)),
                array("dy_dqd", &eq.output_jacobians[1], by_output, Some(by_coordinate)),
                array("dy_dqdd", &eq.output_jacobians[2], by_output, Some(by_coordinate)),
                array("dy_du", &eq.output_jacobians[3], by_output, Some(by_input)),
            ],
            returns: None,
        },
        Function {
            name: "drawing",
            doc: " The drawing g(q, qd, u) as `INFO.drawing` lays it out: cos and sin, shape sizes (m, rad), span tensions (N), then positions (m).",
            args: &[P, Q, Qd, U],
            outputs: Vec::new(),
            returns: Some(eq.drawing.clone()),
        },
        Function {
            name: "energy",
            doc: " Kinetic and potential energy [T, V], J.",
            args: &[P, Q, Qd],
            outputs: Vec::new(),
            returns: Some(vec![eq.kinetic.clone(), eq.potential.clone()]),
        },
    ];
    let mut stats = Stats::default();
    let mut helpers = BTreeSet::new();
    let mut bodies = Vec::new();
    for f in &functions {
        let (tokens, ops, used) =
            crate::timing::stage(f.name, || emit(f, &symbols_in_code, &eq.graph))?;
        stats.total_ops += ops.total();
        if f.name == "dynamics" {
            stats.dynamics_ops = ops.total();
        }
        helpers.extend(used);
        if let Err(e) = syn::parse2::<syn::ItemFn>(tokens.clone()) {
            return Err(Error::Symbolic(format!("{} does not parse: {e}", f.name)));
        }
        bodies.push(tokens);
    }

    let info = info(spec, file_name, &layout, &eq.mass_paths);
    let factor = super::mass_factor::functions(&eq.mass_paths, &at_coordinate, &m_at);
    // (module, what its indices index, the names in array order)
    let named: [(&str, &str, Vec<&str>); 4] = [
        (
            "coordinate",
            "Each coordinate's index in `q`, `qd`, `qdd`, and its row and column in M and the Jacobians.",
            spec.coordinates.iter().map(|c| c.name.as_str()).collect(),
        ),
        (
            "parameter",
            "Each run-time parameter's index in `p` and `DEFAULT_PARAMETERS`.",
            spec.parameters.iter().map(|p| p.name.as_str()).collect(),
        ),
        (
            "input",
            "Each input's index in `u`, and its column in the input Jacobians.",
            spec.inputs.iter().map(|i| i.name.as_str()).collect(),
        ),
        (
            "output",
            "Each output's index in `y`, and its row in the output Jacobians.",
            spec.outputs.iter().map(|o| o.name.as_str()).collect(),
        ),
    ];
    let indices = named.map(|(module, doc, names)| indices(module, doc, &names));
    let indices = quote!(#(#indices)*);
    let structs = argument_structs(spec);
    let [nq, np, nu, ny, ng] =
        [nq, spec.parameters.len(), nu, ny, layout.entries()].map(Literal::usize_unsuffixed);
    let type_name = format_ident!("{}", camel(&spec.name));
    let doc = format!(
        " {}",
        if spec.description.is_empty() {
            &spec.name
        } else {
            &spec.description
        }
    );
    let defaults = spec.parameters.iter().map(|p| number(p.default));
    let helpers = helpers.iter().map(|h| ident(h));
    let math = if helpers.len() > 0 {
        quote!(use crate::math::{#(#helpers),*};)
    } else {
        TokenStream::new()
    };
    let tokens = quote! {
        #math

        /// Number of generalized coordinates.
        pub const NQ: usize = #nq;
        /// Number of run-time parameters.
        pub const NP: usize = #np;
        /// Number of inputs.
        pub const NU: usize = #nu;
        /// Number of outputs.
        pub const NY: usize = #ny;
        /// Number of entries of the drawing (`drawing`, `INFO.drawing`).
        pub const NG: usize = #ng;

        #indices

        #info

        /// Parameter values from the spec, in the order of [`INFO`].
        pub const DEFAULT_PARAMETERS: [f64; NP] = [#(#defaults),*];

        #[doc = #doc]
        #[derive(Debug, Clone, Copy, Default)]
        pub struct #type_name;

        #structs

        #(#bodies)*

        #factor

        impl_model!(#type_name);
    };
    let file = syn::parse2::<syn::File>(tokens.clone()).map_err(|e| {
        Error::Symbolic(format!(
            "emitted code does not parse: {e} in {}",
            tokens.to_string().chars().take(3000).collect::<String>()
        ))
    })?;
    let text = prettyplease::unparse(&file);
    Ok((format!("{header}{}", separate_items(&text)), stats))
}

/// The formatted code with blank lines between items.
fn separate_items(text: &str) -> String {
    let mut out = String::with_capacity(text.len() * 11 / 10);
    let mut previous_closed_item = false;
    for line in text.lines() {
        let top_level = !line.starts_with(' ');
        if previous_closed_item && !line.is_empty() && top_level {
            out.push('\n');
        }
        previous_closed_item = top_level && (line.ends_with('}') || line.ends_with(';'));
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The module `name` of named indices into the arrays of `names`, each defined from the one
/// before it (`pub const lumbar: usize = pitch_pelvis + 1;`), so that a name inserted into the
/// spec adds its line and changes the definition after it, and renumbers nothing.
fn indices(name: &str, doc: &str, names: &[&str]) -> TokenStream {
    let constants = names.iter().enumerate().map(|(i, n)| {
        let n = ident(n);
        let value = match i {
            0 => quote!(0),
            _ => {
                let previous = ident(names[i - 1]);
                quote!(#previous + 1)
            }
        };
        quote!(pub const #n: usize = #value;)
    });
    let (name, doc) = (ident(name), format!(" {doc}"));
    let rule =
        " Each is defined from the one before it: a name inserted in the spec renumbers none.";
    quote! {
        #[doc = #doc]
        #[doc = ""]
        #[doc = #rule]
        pub mod #name {
            #(#constants)*
        }
    }
}

/// `Parameters`, `Coordinates` and `Inputs`: the argument arrays as named fields.
fn argument_structs(spec: &Spec) -> TokenStream {
    // The fields and their values `name: a[module::name]`, by the named indices of `module`.
    let fields =
        |module: &str, names: Vec<(&str, String)>| -> (Vec<TokenStream>, Vec<TokenStream>) {
            names
                .iter()
                .map(|(name, doc)| {
                    let (at, name) = (index(module, name), ident(name));
                    let doc = format!(" {doc}");
                    (quote!(#[doc = #doc] pub #name: f64), quote!(#name: a[#at]))
                })
                .unzip()
        };
    let unit = |u: &str| {
        if u.is_empty() {
            "1".to_string()
        } else {
            u.to_string()
        }
    };
    let (p_fields, p_init) = fields(
        "parameter",
        spec.parameters
            .iter()
            .map(|p| {
                let doc = if p.description.is_empty() {
                    unit(&p.unit)
                } else {
                    format!("{}: {}", unit(&p.unit), p.description)
                };
                (p.name.as_str(), doc)
            })
            .collect(),
    );
    let (q_fields, q_init) = fields(
        "coordinate",
        spec.coordinates
            .iter()
            .map(|c| {
                let unit = c.unit();
                (
                    c.name.as_str(),
                    format!("{unit} (and per s, per s^2 for qd, qdd)"),
                )
            })
            .collect(),
    );
    let (u_fields, u_init) = fields(
        "input",
        spec.inputs
            .iter()
            .map(|i| (i.name.as_str(), unit(&i.unit)))
            .collect(),
    );
    quote! {
        /// The run-time parameters by name, from an array in the order of [`INFO`].
        #[derive(Debug, Clone, Copy)]
        pub struct Parameters { #(#p_fields),* }

        impl Parameters {
            #[inline(always)]
            pub fn new(a: &[f64; NP]) -> Self {
                Parameters { #(#p_init),* }
            }
        }

        /// Coordinates (or their velocities or accelerations) by name, from an array in the
        /// order of [`INFO`].
        #[derive(Debug, Clone, Copy)]
        pub struct Coordinates { #(#q_fields),* }

        impl Coordinates {
            #[inline(always)]
            pub fn new(a: &[f64; NQ]) -> Self {
                Coordinates { #(#q_init),* }
            }
        }

        /// The inputs by name, from an array in the order of [`INFO`].
        #[derive(Debug, Clone, Copy)]
        pub struct Inputs { #(#u_fields),* }

        impl Inputs {
            #[inline(always)]
            pub fn new(a: &[f64; NU]) -> Self {
                let _ = a;
                Inputs { #(#u_init),* }
            }
        }
    }
}

/// The `INFO` constant: names, kinds, units and defaults in array order.
fn info(spec: &Spec, file: &str, layout: &Drawing, mass_paths: &[Vec<usize>]) -> TokenStream {
    let bound = |x: f64| {
        if x.is_finite() {
            number(x)
        } else if x > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!(f64::NEG_INFINITY)
        }
    };
    let coordinates = spec.coordinates.iter().map(|c| {
        let name = &c.name;
        let kind = ident(if c.kind == CoordinateKind::Rotation { "Rotation" } else { "Translation" });
        let (q0, v0) = (number(c.initial_position), number(c.initial_velocity));
        let (min, max) = (bound(c.range[0]), bound(c.range[1]));
        quote!(crate::Coordinate { name: #name, kind: crate::CoordinateKind::#kind, initial_position: #q0, initial_velocity: #v0, range: [#min, #max] })
    });
    let parameters = spec.parameters.iter().map(|p| {
        let (name, unit, default, min, max, uncertain) = (&p.name, &p.unit, number(p.default), bound(p.min), bound(p.max), p.uncertain);
        quote!(crate::Parameter { name: #name, unit: #unit, default: #default, min: #min, max: #max, uncertain: #uncertain })
    });
    let inputs = spec.inputs.iter().map(|i| {
        let (name, unit, description) = (&i.name, &i.unit, &i.description);
        let kind = ident(if i.kind == InputKind::Force {
            "Force"
        } else {
            "Field"
        });
        quote!(crate::Input { name: #name, unit: #unit, kind: crate::InputKind::#kind, description: #description })
    });
    let outputs = spec.outputs.iter().map(|o| {
        let (name, unit, description) = (&o.name, &o.unit, &o.description);
        quote!(crate::Output { name: #name, unit: #unit, description: #description })
    });
    let elements = spec.elements().into_iter().map(|e| {
        let (name, kind) = (&e.name, ident(e.kind));
        let parameters = e.parameters.iter().map(|&i| parameter(spec, i));
        quote!(crate::Element { name: #name, kind: crate::ElementKind::#kind, parameters: &[#(#parameters),*] })
    });
    let roles = roles(spec);
    let drawing = drawing(layout);
    let singularities = spec.joints.iter().filter_map(|j| {
        let (sequence, middle) = match &j.kind {
            JointKind::Spherical { sequence } => (sequence, j.coordinates[1]),
            JointKind::Free { sequence } => (sequence, j.coordinates[4]),
            _ => return None,
        };
        let letters: String = sequence.iter().map(|&a| ["x", "y", "z"][a]).collect();
        let (joint, coordinate) = (&j.name, Literal::usize_unsuffixed(middle));
        Some(quote!(crate::Singularity { joint: #joint, sequence: #letters, coordinate: #coordinate }))
    });
    let mass_paths = mass_paths.iter().map(|path| {
        let path = path.iter().map(|&i| Literal::usize_unsuffixed(i));
        quote!(&[#(#path),*])
    });
    let (name, generator) = (&spec.name, crate::GENERATOR);
    quote! {
        /// Dimensions, names and defaults, in the order of every array.
        pub static INFO: crate::ModelInfo = crate::ModelInfo {
            name: #name,
            spec_hash: SPEC_HASH,
            generator: #generator,
            coordinates: &[#(#coordinates),*],
            parameters: &[#(#parameters),*],
            inputs: &[#(#inputs),*],
            outputs: &[#(#outputs),*],
            elements: &[#(#elements),*],
            spec_file: #file,
            roles: #roles,
            drawing: #drawing,
            singularities: &[#(#singularities),*],
            mass_paths: &[#(#mass_paths),*],
        };
    }
}

/// The `drawing` field of `INFO`: the layout of g, points by name, scalars by index.
fn drawing(d: &Drawing) -> TokenStream {
    let n = |i: usize| Literal::usize_unsuffixed(i);
    let name = |i: usize| d.points[i].name.as_str();
    let points = d.points.iter().map(|p| {
        let body = match p.body {
            Some(b) => {
                let b = n(b);
                quote!(Some(#b))
            }
            None => quote!(None),
        };
        let point = &p.name;
        quote!(crate::DrawnPoint { name: #point, body: #body })
    });
    let bodies = d.bodies.iter().map(|b| {
        let (body, com, orientation) = (&b.name, name(b.com), n(b.orientation));
        let points = b.points.iter().map(|&i| name(i));
        let joints = b.joints.iter().map(|&i| name(i));
        quote!(crate::DrawnBody { name: #body, com: #com, points: &[#(#points),*], joints: &[#(#joints),*], orientation: #orientation })
    });
    let contacts = d.contacts.iter().map(|c| {
        let (contact, body, center) = (&c.name, n(c.body), name(c.center));
        let surface = c.surface.iter().map(|&i| name(i));
        let shape = match c.shape {
            DrawnShape::Circle { radius } => {
                let radius = n(radius);
                quote!(crate::DrawnShape::Circle { radius: #radius })
            }
            DrawnShape::Ellipse { a, b, angle } => {
                let [a, b, angle] = [a, b, angle].map(n);
                quote!(crate::DrawnShape::Ellipse { a: #a, b: #b, angle: #angle })
            }
            DrawnShape::Sphere { radius } => {
                let radius = n(radius);
                quote!(crate::DrawnShape::Sphere { radius: #radius })
            }
            DrawnShape::Ellipsoid { a, b, c } => {
                let [a, b, c] = [a, b, c].map(n);
                quote!(crate::DrawnShape::Ellipsoid { a: #a, b: #b, c: #c })
            }
        };
        quote!(crate::DrawnContact { name: #contact, body: #body, center: #center, shape: #shape, surface: &[#(#surface),*] })
    });
    let springs = d.springs.iter().map(|(spring, [from, to])| {
        let [from, to] = [*from, *to].map(name);
        quote!(crate::DrawnSpring { name: #spring, ends: [#from, #to] })
    });
    let belts = d.belts.iter().map(|b| {
        let (belt, tensions) = (&b.name, n(b.tensions));
        let path = b.path.iter().map(|&i| name(i));
        let spans = b.spans.iter().map(|&i| n(i));
        quote!(crate::DrawnBelt { name: #belt, path: &[#(#path),*], spans: &[#(#spans),*], tensions: #tensions })
    });
    let (scalars, dimensions) = (n(d.scalars.len()), n(d.dimensions));
    quote! {
        crate::Drawing {
            entries: NG,
            scalars: #scalars,
            dimensions: #dimensions,
            points: &[#(#points),*],
            bodies: &[#(#bodies),*],
            contacts: &[#(#contacts),*],
            springs: &[#(#springs),*],
            belts: &[#(#belts),*],
        }
    }
}

/// The `roles` field of `INFO`.
fn roles(spec: &Spec) -> TokenStream {
    let r = &spec.roles;
    let some = |i: &Option<usize>, name: &dyn Fn(usize) -> TokenStream| match i {
        Some(i) => {
            let i = name(*i);
            quote!(Some(#i))
        }
        None => quote!(None),
    };
    let input = |i: usize| index("input", &spec.inputs[i].name);
    let output = |i: usize| index("output", &spec.outputs[i].name);
    let coordinate = |i: usize| index("coordinate", &spec.coordinates[i].name);
    let [belt_force, crash_pulse] = [&r.belt_force, &r.crash_pulse].map(|i| some(i, &input));
    let belt_payout = some(&r.belt_payout, &coordinate);
    let shoulder_belt = some(&r.shoulder_belt, &coordinate);
    let pulse_angle = some(&r.pulse_angle, &|i| {
        index("parameter", &spec.parameters[i].name)
    });
    let [belt_displacement, chest_acceleration, chest_vertical_acceleration, chest_lateral_acceleration, chest_resultant, chest_position, pelvis_height, head_acceleration, head_vertical_acceleration, pelvis_acceleration, pelvis_vertical_acceleration, head_lateral_position] =
        [
            &r.belt_displacement,
            &r.chest_acceleration,
            &r.chest_vertical_acceleration,
            &r.chest_lateral_acceleration,
            &r.chest_resultant,
            &r.chest_position,
            &r.pelvis_height,
            &r.head_acceleration,
            &r.head_vertical_acceleration,
            &r.pelvis_acceleration,
            &r.pelvis_vertical_acceleration,
            &r.head_lateral_position,
        ]
        .map(|i| some(i, &output));
    let list = |v: &[usize], name: &dyn Fn(usize) -> TokenStream| {
        let v = v.iter().map(|&i| name(i));
        quote!(&[#(#v),*])
    };
    let seat_forces = match &r.seat_forces {
        Some(v) => {
            let v = list(v, &output);
            quote!(Some(#v))
        }
        None => quote!(None),
    };
    let occupant = match &r.occupant {
        Some(bodies) => {
            let (mut masses, mut inertias) = (Vec::new(), Vec::new());
            for &b in bodies {
                spec.bodies[b].mass.parameters(&mut masses);
            }
            masses.sort_unstable();
            masses.dedup();
            for &b in bodies {
                for entry in &spec.bodies[b].inertia {
                    entry.parameters(&mut inertias);
                }
            }
            inertias.sort_unstable();
            inertias.dedup();
            inertias.retain(|i| !masses.contains(i));
            let names = bodies.iter().map(|&b| &spec.bodies[b].name);
            let by_name = |i: usize| parameter(spec, i);
            let (masses, inertias) = (list(&masses, &by_name), list(&inertias, &by_name));
            quote!(Some(crate::Occupant { bodies: &[#(#names),*], masses: #masses, inertias: #inertias }))
        }
        None => quote!(None),
    };
    quote!(crate::Roles {
        belt_force: #belt_force,
        crash_pulse: #crash_pulse,
        belt_payout: #belt_payout,
        belt_displacement: #belt_displacement,
        chest_acceleration: #chest_acceleration,
        chest_vertical_acceleration: #chest_vertical_acceleration,
        chest_lateral_acceleration: #chest_lateral_acceleration,
        chest_resultant: #chest_resultant,
        chest_position: #chest_position,
        pelvis_height: #pelvis_height,
        head_acceleration: #head_acceleration,
        head_vertical_acceleration: #head_vertical_acceleration,
        pelvis_acceleration: #pelvis_acceleration,
        pelvis_vertical_acceleration: #pelvis_vertical_acceleration,
        head_lateral_position: #head_lateral_position,
        pulse_angle: #pulse_angle,
        shoulder_belt: #shoulder_belt,
        seat_forces: #seat_forces,
        occupant: #occupant,
    })
}

/// One dimension of a generated array: the place of each index (`coordinate::lumbar`), the
/// constant of their number (`NQ`) and that number.
#[derive(Clone, Copy)]
struct Axis<'a> {
    place: &'a dyn Fn(usize) -> TokenStream,
    count: &'static str,
    len: usize,
}

/// The named index `module::name` (`parameter::k_seat`, `output::a_chest`) of [`indices`].
fn index(module: &str, name: &str) -> TokenStream {
    let (module, name) = (ident(module), ident(name));
    quote!(#module::#name)
}

/// The named index of run-time parameter `i`.
fn parameter(spec: &Spec, i: usize) -> TokenStream {
    index("parameter", &spec.parameters[i].name)
}

/// `double_pendulum` -> `DoublePendulum`.
pub fn camel(name: &str) -> String {
    name.split('_')
        .map(|w| w[..1].to_uppercase() + &w[1..])
        .collect()
}
