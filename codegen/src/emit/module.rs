//! One generated Rust module per model: metadata constants, one function per quantity over
//! fixed-size arrays, and the `Model` trait implementation over slices.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use symbolica::prelude::*;

use super::instructions::{emit, ident, number, Arg, Ops, Target};
use crate::spec::{CoordinateKind, InputKind, Spec};
use crate::symbolic::{symbols::symbols, Equations};
use crate::Error;

/// Size and cost of an emitted model, for the scaling table.
#[derive(Debug, Clone, Default)]
pub struct Stats {
    /// Operations of `dynamics` (M and k + Q_nc), the forward-dynamics hot path.
    pub dynamics_ops: usize,
    /// Operations of all groups together.
    pub total_ops: usize,
}

/// The module's Rust source, formatted.
pub fn module(spec: &Spec, eq: &mut Equations, header: &str) -> Result<(String, Stats), Error> {
    let s = symbols();
    let (nq, np, nu, ny) = (
        spec.coordinates.len(),
        spec.parameters.len(),
        spec.inputs.len(),
        spec.outputs.len(),
    );
    let (q, v, a, p, u) = (&s.q[..nq], &s.v[..nq], &s.a[..nq], &s.p[..np], &s.u[..nu]);
    let arg = |name, symbols| Arg { name, symbols };
    let mut stats = Stats::default();
    let mut count = |ops: Ops| -> usize {
        let n = ops.additions + ops.multiplications + ops.functions;
        stats.total_ops += n;
        n
    };

    // M is symmetric: its upper triangle is evaluated, then mirrored.
    let upper: Vec<(usize, usize)> = (0..nq).flat_map(|i| (i..nq).map(move |j| (i, j))).collect();
    let mass_exprs: Vec<Atom> = upper.iter().map(|&(i, j)| eq.mass[i][j].clone()).collect();
    let mass_targets: Vec<Target> = upper
        .iter()
        .map(|&(i, j)| Target {
            array: "m",
            index: i * nq + j,
        })
        .collect();
    let mirror: Vec<TokenStream> = upper
        .iter()
        .filter(|(i, j)| i != j)
        .map(|&(i, j)| {
            let (lower, up) = (
                Literal::usize_unsuffixed(j * nq + i),
                Literal::usize_unsuffixed(i * nq + j),
            );
            quote!(m[#lower] = m[#up];)
        })
        .collect();
    let mirror = quote!(#(#mirror)*);
    let range = |array: &'static str, n: usize| -> Vec<Target> {
        (0..n).map(|index| Target { array, index }).collect()
    };
    let concat = |groups: &[Vec<Target>]| -> Vec<Target> { groups.concat() };

    // Jacobians first: differentiating adds intermediates to the graph.
    let outputs = eq.outputs.clone();
    let forces: Vec<Atom> = eq
        .bias
        .iter()
        .zip(&eq.nonconservative)
        .map(|(k, qnc)| k + qnc)
        .collect();
    let jac: Vec<Atom> = [
        eq.graph.jacobian(&forces, q),
        eq.graph.jacobian(&forces, v),
        eq.graph.jacobian(&forces, u),
    ]
    .concat();
    let dma_exprs = eq.graph.jacobian(&eq.inertial.clone(), q);
    let out_jac: Vec<Atom> = [
        eq.graph.jacobian(&outputs, q),
        eq.graph.jacobian(&outputs, v),
        eq.graph.jacobian(&outputs, a),
        eq.graph.jacobian(&outputs, u),
    ]
    .concat();
    let graph = &eq.graph;
    let (mass_body, _) = emit(
        &mass_exprs,
        &[arg("p", p), arg("q", q)],
        &mass_targets,
        graph,
    )?;
    let (bias_body, ops) = emit(
        &eq.bias,
        &[arg("p", p), arg("q", q), arg("qd", v)],
        &range("k", nq),
        graph,
    )?;
    count(ops);
    let (qnc_body, ops) = emit(
        &eq.nonconservative,
        &[arg("p", p), arg("q", q), arg("qd", v), arg("u", u)],
        &range("qnc", nq),
        graph,
    )?;
    count(ops);

    let dyn_exprs: Vec<Atom> = mass_exprs.iter().chain(&forces).cloned().collect();
    let (dyn_body, ops) = emit(
        &dyn_exprs,
        &[arg("p", p), arg("q", q), arg("qd", v), arg("u", u)],
        &concat(&[mass_targets.clone(), range("f", nq)]),
        graph,
    )?;
    stats.dynamics_ops = count(ops);

    let (jac_body, ops) = emit(
        &jac,
        &[arg("p", p), arg("q", q), arg("qd", v), arg("u", u)],
        &concat(&[
            range("df_dq", nq * nq),
            range("df_dqd", nq * nq),
            range("df_du", nq * nu),
        ]),
        graph,
    )?;
    count(ops);

    let (dma_body, ops) = emit(
        &dma_exprs,
        &[arg("p", p), arg("q", q), arg("qdd", a)],
        &range("dma_dq", nq * nq),
        graph,
    )?;
    count(ops);

    let out_args = [
        arg("p", p),
        arg("q", q),
        arg("qd", v),
        arg("qdd", a),
        arg("u", u),
    ];
    let (out_body, ops) = emit(&eq.outputs, &out_args, &range("y", ny), graph)?;
    count(ops);
    let (out_jac_body, ops) = emit(
        &out_jac,
        &out_args,
        &concat(&[
            range("dy_dq", ny * nq),
            range("dy_dqd", ny * nq),
            range("dy_dqdd", ny * nq),
            range("dy_du", ny * nu),
        ]),
        graph,
    )?;
    count(ops);
    let (energy_body, ops) = emit(
        &[eq.kinetic.clone(), eq.potential.clone()],
        &[arg("p", p), arg("q", q), arg("qd", v)],
        &range("e", 2),
        graph,
    )?;
    count(ops);

    let info = info(spec);
    let [nq, np, nu, ny] = [nq, np, nu, ny].map(Literal::usize_unsuffixed);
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
    let tokens = quote! {
        use crate::math::*;
        use crate::{Coordinate, CoordinateKind, Element, ElementKind, Input, InputKind, ModelInfo, Output, Parameter};

        /// Number of generalized coordinates.
        pub const NQ: usize = #nq;
        /// Number of run-time parameters.
        pub const NP: usize = #np;
        /// Number of inputs.
        pub const NU: usize = #nu;
        /// Number of outputs.
        pub const NY: usize = #ny;

        #info

        /// Parameter values from the spec, in the order of [`INFO`].
        pub const DEFAULT_PARAMETERS: [f64; NP] = [#(#defaults),*];

        #[doc = #doc]
        #[derive(Debug, Clone, Copy, Default)]
        pub struct #type_name;

        /// M(q), row-major.
        pub fn mass_matrix(p: &[f64; NP], q: &[f64; NQ], m: &mut [f64; NQ * NQ]) {
            #mass_body
            #mirror
        }

        /// k(q, qd): Coriolis, centrifugal and conservative forces.
        pub fn bias_forces(p: &[f64; NP], q: &[f64; NQ], qd: &[f64; NQ], k: &mut [f64; NQ]) {
            #bias_body
        }

        /// Q_nc(q, qd, u): dampers, contacts, belts, loads and the acceleration field.
        pub fn nonconservative_forces(p: &[f64; NP], q: &[f64; NQ], qd: &[f64; NQ], u: &[f64; NU], qnc: &mut [f64; NQ]) {
            #qnc_body
        }

        /// M(q) and f = k + Q_nc together, sharing subexpressions.
        pub fn dynamics(p: &[f64; NP], q: &[f64; NQ], qd: &[f64; NQ], u: &[f64; NU], m: &mut [f64; NQ * NQ], f: &mut [f64; NQ]) {
            #dyn_body
            #mirror
        }

        /// df/dq, df/dqd and df/du of f = k + Q_nc, row-major.
        pub fn force_jacobians(
            p: &[f64; NP],
            q: &[f64; NQ],
            qd: &[f64; NQ],
            u: &[f64; NU],
            df_dq: &mut [f64; NQ * NQ],
            df_dqd: &mut [f64; NQ * NQ],
            df_du: &mut [f64; NQ * NU],
        ) {
            #jac_body
        }

        /// d(M(q) qdd)/dq, row-major.
        pub fn mass_matrix_derivative(p: &[f64; NP], q: &[f64; NQ], qdd: &[f64; NQ], dma_dq: &mut [f64; NQ * NQ]) {
            #dma_body
        }

        /// Outputs y(q, qd, qdd, u).
        pub fn outputs(p: &[f64; NP], q: &[f64; NQ], qd: &[f64; NQ], qdd: &[f64; NQ], u: &[f64; NU], y: &mut [f64; NY]) {
            #out_body
        }

        /// dy/dq, dy/dqd, dy/dqdd and dy/du, row-major.
        #[allow(clippy::too_many_arguments)]
        pub fn output_jacobians(
            p: &[f64; NP],
            q: &[f64; NQ],
            qd: &[f64; NQ],
            qdd: &[f64; NQ],
            u: &[f64; NU],
            dy_dq: &mut [f64; NY * NQ],
            dy_dqd: &mut [f64; NY * NQ],
            dy_dqdd: &mut [f64; NY * NQ],
            dy_du: &mut [f64; NY * NU],
        ) {
            #out_jac_body
        }

        /// Kinetic and potential energy [T, V], J.
        pub fn energy(p: &[f64; NP], q: &[f64; NQ], qd: &[f64; NQ]) -> [f64; 2] {
            let mut e = [0.0; 2];
            #energy_body
            e
        }

        impl_model!(#type_name);
    };
    let file = syn::parse2::<syn::File>(tokens)
        .map_err(|e| Error::Symbolic(format!("emitted code does not parse: {e}")))?;
    Ok((format!("{header}{}", prettyplease::unparse(&file)), stats))
}

/// The `INFO` constant: names, kinds, units and defaults in array order.
fn info(spec: &Spec) -> TokenStream {
    let coordinates = spec.coordinates.iter().map(|c| {
        let name = &c.name;
        let kind = ident(if c.kind == CoordinateKind::Rotation { "Rotation" } else { "Translation" });
        let (q0, v0) = (number(c.initial_position), number(c.initial_velocity));
        quote!(Coordinate { name: #name, kind: CoordinateKind::#kind, initial_position: #q0, initial_velocity: #v0 })
    });
    let bound = |x: f64| {
        if x.is_finite() {
            number(x)
        } else if x > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!(f64::NEG_INFINITY)
        }
    };
    let parameters = spec.parameters.iter().map(|p| {
        let (name, unit, default, min, max, uncertain) = (&p.name, &p.unit, number(p.default), bound(p.min), bound(p.max), p.uncertain);
        quote!(Parameter { name: #name, unit: #unit, default: #default, min: #min, max: #max, uncertain: #uncertain })
    });
    let inputs = spec.inputs.iter().map(|i| {
        let (name, unit) = (&i.name, &i.unit);
        let kind = ident(if i.kind == InputKind::Force {
            "Force"
        } else {
            "Field"
        });
        quote!(Input { name: #name, unit: #unit, kind: InputKind::#kind })
    });
    let outputs = spec.outputs.iter().map(|o| {
        let (name, unit) = (&o.name, &o.unit);
        quote!(Output { name: #name, unit: #unit })
    });
    let elements = spec.elements().into_iter().map(|e| {
        let (name, kind) = (&e.name, ident(e.kind));
        let parameters = e.parameters.iter().map(|&i| Literal::usize_unsuffixed(i));
        quote!(Element { name: #name, kind: ElementKind::#kind, parameters: &[#(#parameters),*] })
    });
    let (name, hash, generator) = (&spec.name, &spec.hash, crate::GENERATOR);
    quote! {
        /// Dimensions, names and defaults, in the order of every array.
        pub static INFO: ModelInfo = ModelInfo {
            name: #name,
            spec_hash: #hash,
            generator: #generator,
            coordinates: &[#(#coordinates),*],
            parameters: &[#(#parameters),*],
            inputs: &[#(#inputs),*],
            outputs: &[#(#outputs),*],
            elements: &[#(#elements),*],
        };
    }
}

/// `double_pendulum` -> `DoublePendulum`.
pub fn camel(name: &str) -> String {
    name.split('_')
        .map(|w| w[..1].to_uppercase() + &w[1..])
        .collect()
}
