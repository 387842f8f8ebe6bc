//! One generated function: its arguments bound by name, the calls and intermediates its entries
//! need, each a `let` under its own name, and the entries written into the output arrays.
//!
//! A function contains only what its entries need (the closure of their intermediates), so an
//! edit that adds an output or moves a point changes the functions whose entries change, and in
//! them the lines whose expressions change.

use std::collections::{HashMap, HashSet};

use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;
use symbolica::prelude::*;

use super::expression::{ident, Ops, Printer, Scope};
use crate::symbolic::graph::Graph;
use crate::Error;

/// Above this many intermediates a function keeps them (and its hoisted calls) as fields of a
/// local struct and runs its statements in parts of [`PART_STATEMENTS`], each a function of its
/// own: rustc's memory grows with locals times statements and LLVM's with the length of
/// straight-line code, and a 30-link chain's force Jacobians (13 000 intermediates in one
/// function) did not compile in 24 GB as locals. Of the bundled models only chain10's force
/// Jacobians are above it, so the oracle tests check this form too.
const LOCALS_LIMIT: usize = 1024;

/// Statements per part of a function above [`LOCALS_LIMIT`].
const PART_STATEMENTS: usize = 1000;

/// An argument array of a generated function, bound to the model's struct of named fields.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Arg {
    /// `p: &[f64; NP]` as `Parameters`.
    Parameters,
    /// `q: &[f64; NQ]` as `Coordinates`.
    Positions,
    /// `qd: &[f64; NQ]` as `Coordinates`.
    Velocities,
    /// `qdd: &[f64; NQ]` as `Coordinates`.
    Accelerations,
    /// `u: &[f64; NU]` as `Inputs`.
    Inputs,
}

impl Arg {
    pub fn name(self) -> &'static str {
        match self {
            Arg::Parameters => "p",
            Arg::Positions => "q",
            Arg::Velocities => "qd",
            Arg::Accelerations => "qdd",
            Arg::Inputs => "u",
        }
    }
    fn array_type(self) -> TokenStream {
        match self {
            Arg::Parameters => quote!(&[f64; NP]),
            Arg::Inputs => quote!(&[f64; NU]),
            _ => quote!(&[f64; NQ]),
        }
    }
    fn struct_type(self) -> TokenStream {
        match self {
            Arg::Parameters => quote!(Parameters),
            Arg::Inputs => quote!(Inputs),
            _ => quote!(Coordinates),
        }
    }
}

/// One value written by a function: `array[at] = value`.
pub struct Entry {
    /// The entry's place in its flat array, which `at` names.
    pub index: usize,
    /// The place as the code writes it, from the module's named indices
    /// (`coordinate::x_pelvis * NQ + coordinate::lumbar`): an inserted coordinate or output
    /// renumbers no entry.
    pub at: TokenStream,
    pub value: Atom,
}

/// An output array of a function and the entries written into it.
pub struct Output {
    pub array: &'static str,
    /// Its length, as an expression of the module's constants (`NQ * NQ`).
    pub len: TokenStream,
    pub entries: Vec<Entry>,
    /// (to, from): entries copied after the others (M's lower triangle): the place written
    /// and the index of the entry copied.
    pub mirror: Vec<(TokenStream, usize)>,
}

/// A generated function.
pub struct Function<'a> {
    pub name: &'static str,
    pub doc: &'static str,
    pub args: &'a [Arg],
    pub outputs: Vec<Output>,
    /// Returned as an array instead of written (the energies).
    pub returns: Option<Vec<Atom>>,
}

/// What the module needs to print symbols.
pub struct Symbols<'a> {
    /// Base symbol -> (argument it is a field of, field name).
    pub base: &'a HashMap<Symbol, (Arg, String)>,
    /// Printed names of base symbols and intermediates, for ordering.
    pub sort_names: &'a HashMap<Symbol, String>,
}

/// The function's tokens, its operation count, and the math helpers it calls.
pub fn emit(
    f: &Function,
    symbols: &Symbols,
    graph: &Graph,
) -> Result<(TokenStream, Ops, HashSet<&'static str>), Error> {
    let values: Vec<&Atom> = f
        .outputs
        .iter()
        .flat_map(|o| o.entries.iter().map(|e| &e.value))
        .chain(f.returns.iter().flatten())
        .collect();
    let needed = graph.closure(values.iter().copied());
    let definitions = graph.definitions();
    let in_struct = needed.len() > LOCALS_LIMIT;

    // Which arguments are read, directly or through the intermediates.
    let mut read: HashSet<Symbol> = HashSet::new();
    for v in &values {
        read.extend(v.get_all_symbols(false));
    }
    for &k in &needed {
        read.extend(definitions[k].value.get_all_symbols(false));
    }
    let used: Vec<Arg> = f
        .args
        .iter()
        .copied()
        .filter(|a| {
            symbols
                .base
                .iter()
                .any(|(s, (arg, _))| arg == a && read.contains(s))
        })
        .collect();

    let mut names: HashMap<Symbol, TokenStream> = HashMap::new();
    for (s, (arg, field)) in symbols.base {
        let (a, field) = (ident(arg.name()), ident(field));
        names.insert(*s, quote!(#a.#field));
    }
    let local = |name: &str| -> TokenStream {
        let name = ident(name);
        if in_struct {
            quote!(z.#name)
        } else {
            quote!(#name)
        }
    };
    let intermediates: HashSet<Symbol> = definitions.iter().map(|d| d.symbol).collect();
    for &k in &needed {
        names.insert(definitions[k].symbol, local(&definitions[k].name));
    }
    let hoisted_ref = |name: &Ident| -> TokenStream {
        if in_struct {
            quote!(z.#name)
        } else {
            quote!(#name)
        }
    };
    let mut printer = Printer::new(
        Scope {
            symbols: &names,
            intermediates: &intermediates,
            hoisted_ref: Some(&hoisted_ref),
        },
        symbols.sort_names.clone(),
    );

    // Statements after the hoisted calls: intermediates, then entries.
    let mut statements: Vec<TokenStream> = Vec::new();
    for &k in &needed {
        let value = printer.print(&definitions[k].value)?;
        let target = local(&definitions[k].name);
        statements.push(if in_struct {
            quote!(#target = #value;)
        } else {
            quote!(let #target = #value;)
        });
    }
    let mut zero_fill = Vec::new();
    for o in &f.outputs {
        let array = ident(o.array);
        let nonzero: Vec<&Entry> = o.entries.iter().filter(|e| !e.value.is_zero()).collect();
        if nonzero.len() < o.entries.len() {
            zero_fill.push(quote!(#array.fill(0.0);));
        }
        for e in nonzero {
            let (at, value) = (&e.at, printer.print(&e.value)?);
            statements.push(quote!(#array[#at] = #value;));
        }
        for (to, from) in &o.mirror {
            if let Some(e) = o
                .entries
                .iter()
                .find(|e| e.index == *from && !e.value.is_zero())
            {
                let from = &e.at;
                statements.push(quote!(#array[#to] = #array[#from];));
            }
        }
    }
    let tail = match &f.returns {
        Some(values) => {
            let printed = values
                .iter()
                .map(|v| printer.print(v))
                .collect::<Result<Vec<_>, _>>()?;
            quote!([#(#printed),*])
        }
        None => TokenStream::new(),
    };
    let hoisted = printer.hoisted();

    // The signature: unused arguments prefixed with `_`.
    let mut params = Vec::new();
    for &a in f.args {
        let ty = a.array_type();
        let name = if used.contains(&a) {
            ident(a.name())
        } else {
            ident(&format!("_{}", a.name()))
        };
        params.push(quote!(#name: #ty));
    }
    for o in &f.outputs {
        // An empty array (df/du without inputs) is not written.
        let array = if o.entries.is_empty() {
            ident(&format!("_{}", o.array))
        } else {
            ident(o.array)
        };
        let len = &o.len;
        params.push(quote!(#array: &mut [f64; #len]));
    }
    let bindings: Vec<TokenStream> = used
        .iter()
        .map(|a| {
            let (name, ty) = (ident(a.name()), a.struct_type());
            quote!(let #name = #ty::new(#name);)
        })
        .collect();

    let body = if in_struct {
        parts(f, &used, &hoisted, &needed, graph, &statements, &zero_fill)
    } else {
        let hoisted = hoisted.iter().map(|(n, e)| quote!(let #n = #e;));
        quote!(#(#bindings)* #(#hoisted)* #(#zero_fill)* #(#statements)*)
    };
    let bindings = if in_struct {
        quote!(#(#bindings)*)
    } else {
        TokenStream::new()
    };
    let (name, doc) = (ident(f.name), f.doc);
    let returns = if f.returns.is_some() {
        let n = Literal::usize_unsuffixed(f.returns.as_ref().map_or(0, Vec::len));
        quote!(-> [f64; #n])
    } else {
        TokenStream::new()
    };
    let lint = if params.len() > 7 {
        quote!(#[allow(clippy::too_many_arguments)])
    } else {
        TokenStream::new()
    };
    let tokens = quote! {
        #[doc = #doc]
        #lint
        pub fn #name(#(#params),*) #returns {
            #bindings
            #body
            #tail
        }
    };
    Ok((tokens, printer.ops, printer.helpers.clone()))
}

/// The body of a function above [`LOCALS_LIMIT`]: its intermediates and hoisted calls as fields
/// of a local struct, its statements in parts.
fn parts(
    f: &Function,
    used: &[Arg],
    hoisted: &[(Ident, TokenStream)],
    needed: &[usize],
    graph: &Graph,
    statements: &[TokenStream],
    zero_fill: &[TokenStream],
) -> TokenStream {
    let definitions = graph.definitions();
    let fields: Vec<Ident> = hoisted
        .iter()
        .map(|(n, _)| n.clone())
        .chain(needed.iter().map(|&k| ident(&definitions[k].name)))
        .collect();
    let mut all: Vec<TokenStream> = hoisted.iter().map(|(n, e)| quote!(z.#n = #e;)).collect();
    all.extend(statements.iter().cloned());
    let inputs: Vec<TokenStream> = used
        .iter()
        .map(|a| {
            let (name, ty) = (ident(a.name()), a.struct_type());
            quote!(#name: &#ty)
        })
        .collect();
    let input_names: Vec<Ident> = used.iter().map(|a| ident(a.name())).collect();
    let written: Vec<&Output> = f.outputs.iter().filter(|o| !o.entries.is_empty()).collect();
    let outputs: Vec<TokenStream> = written
        .iter()
        .map(|o| {
            let (array, len) = (ident(o.array), &o.len);
            quote!(#array: &mut [f64; #len])
        })
        .collect();
    let output_names: Vec<Ident> = written.iter().map(|o| ident(o.array)).collect();
    let mut body = quote! {
        /// The function's intermediates and hoisted calls, by name.
        #[derive(Default)]
        struct Intermediates { #(#fields: f64),* }
        let mut z = Intermediates::default();
        #(#zero_fill)*
    };
    for (i, part) in all.chunks(PART_STATEMENTS).enumerate() {
        let name = ident(&format!("part{i}"));
        body.extend(quote! {
            #[inline(never)]
            #[allow(unused_variables, clippy::too_many_arguments)]
            fn #name(#(#inputs,)* z: &mut Intermediates, #(#outputs),*) {
                #(#part)*
            }
            #name(#(&#input_names,)* &mut z, #(#output_names),*);
        });
    }
    body
}
