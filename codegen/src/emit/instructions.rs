//! One group of expressions -> one optimized Symbolica evaluator (Horner schemes and common
//! subexpressions across the group) -> flat Rust statements over fixed-size arrays.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use symbolica::evaluate::{Instruction, Slot};
use symbolica::prelude::*;

use crate::symbolic::graph::Graph;
use crate::symbolic::symbols::symbols;
use crate::Error;

/// An input array of the emitted function: its name and the symbols of its entries.
pub struct Arg<'a> {
    pub name: &'a str,
    pub symbols: &'a [Symbol],
}

/// Where one expression's value is written: `array[index]`.
#[derive(Clone)]
pub struct Target {
    pub array: &'static str,
    pub index: usize,
}

/// Operation counts of an emitted group, for reports and benchmarks.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ops {
    pub additions: usize,
    pub multiplications: usize,
    pub functions: usize,
}

/// Horner-scheme search iterations per group: more is slower to generate, rarely faster to run.
const HORNER_ITERATIONS: usize = 10;

/// Groups larger than this (characters of their expressions' text) try one Horner scheme: the
/// search costs minutes there (a 20-link chain's bias forces: 98 s for ten schemes, 11 s for
/// one) and the bundled models stay below it (the largest, chain10's force Jacobians: 2.0 M).
const HORNER_SEARCH_LIMIT: usize = 2_500_000;

/// Above this many intermediates a function keeps them in one array (`z[i]`) and its
/// temporaries in another (`t[i]`) instead of a local each, and runs its statements in parts
/// of [`PART_STATEMENTS`], each a function of its own: rustc's borrow checker grows with locals
/// times statements and LLVM with the length of straight-line code, and a 30-link chain's
/// force Jacobians (13 000 intermediates, 15 000 temporaries, 174 000 statements in one
/// function) did not compile in 24 GB; in parts it compiles in 4 minutes and 3.5 GB. Of the
/// bundled models only chain10's force Jacobians (1 535 intermediates) are above it, so the
/// oracle tests check this form too.
const LOCALS_LIMIT: usize = 1024;

/// Statements per part of a function above [`LOCALS_LIMIT`].
const PART_STATEMENTS: usize = 2000;

/// Statements computing `exprs` into `targets` from the arrays `args`: first the intermediates
/// of `graph` they need, level by level (each level one evaluator over the inputs and the lower
/// levels), then the expressions themselves.
pub fn emit(
    exprs: &[Atom],
    args: &[Arg],
    targets: &[Target],
    graph: &Graph,
) -> Result<(TokenStream, Ops), Error> {
    assert_eq!(exprs.len(), targets.len());
    if exprs.is_empty() {
        return Ok((TokenStream::new(), Ops::default()));
    }
    let mut symbols: Vec<Symbol> = Vec::new();
    let mut sources: Vec<TokenStream> = Vec::new();
    for a in args {
        let array = ident(a.name);
        for (i, s) in a.symbols.iter().enumerate() {
            let i = Literal::usize_unsuffixed(i);
            symbols.push(*s);
            sources.push(quote!(#array[#i]));
        }
    }
    let needed = graph.closure(exprs);
    let levels = graph.levels(&needed);
    let top = levels.values().copied().max().map_or(0, |l| l + 1);
    let in_arrays = needed.len() > LOCALS_LIMIT;
    let local = |slot: usize, k: usize| -> TokenStream {
        if in_arrays {
            let slot = Literal::usize_unsuffixed(slot);
            quote!(z[#slot])
        } else {
            let z = ident(&format!("z{k}"));
            quote!(#z)
        }
    };
    let slots: std::collections::HashMap<usize, usize> = needed
        .iter()
        .enumerate()
        .map(|(slot, &k)| (k, slot))
        .collect();
    let mut statements = Vec::new();
    let mut ops = Ops::default();
    let mut temporaries = 0;
    let definitions = graph.definitions();
    for level in 0..=top {
        let (block_exprs, block_targets): (Vec<Atom>, Vec<TokenStream>) = if level < top {
            needed
                .iter()
                .filter(|k| levels[k] == level)
                .map(|&k| (definitions[k].1.clone(), local(slots[&k], k)))
                .unzip()
        } else {
            let outputs = targets.iter().map(|t| {
                let (array, index) = (ident(t.array), Literal::usize_unsuffixed(t.index));
                quote!(#array[#index])
            });
            (exprs.to_vec(), outputs.collect())
        };
        let (block_statements, block_ops, block_temporaries) =
            block(&block_exprs, &symbols, &sources, &block_targets, in_arrays)?;
        ops.additions += block_ops.additions;
        ops.multiplications += block_ops.multiplications;
        ops.functions += block_ops.functions;
        if in_arrays {
            statements.extend(block_statements);
        } else if !block_statements.is_empty() {
            let temps = (0..block_temporaries).map(|i| ident(&format!("t{i}")));
            statements.push(quote!({ #(let mut #temps: f64;)* #(#block_statements)* }));
        }
        temporaries = temporaries.max(block_temporaries);
        if level < top {
            for &k in needed.iter().filter(|k| levels[k] == level) {
                symbols.push(definitions[k].0);
                sources.push(local(slots[&k], k));
            }
        }
    }
    if !in_arrays {
        let locals = needed.iter().map(|k| ident(&format!("z{k}")));
        return Ok((quote!(#(let mut #locals: f64;)* #(#statements)*), ops));
    }
    // The parts take every input and output array as a slice, and the intermediates and
    // temporaries by reference.
    let mut outputs: Vec<&str> = Vec::new();
    for t in targets {
        if !outputs.contains(&t.array) {
            outputs.push(t.array);
        }
    }
    let inputs: Vec<Ident> = args.iter().map(|a| ident(a.name)).collect();
    let outputs: Vec<Ident> = outputs.into_iter().map(ident).collect();
    let (nz, nt) = (
        Literal::usize_unsuffixed(needed.len()),
        Literal::usize_unsuffixed(temporaries.max(1)),
    );
    let mut body = quote!(let mut z = [0.0f64; #nz]; let mut t = [0.0f64; #nt];);
    for (i, part) in statements.chunks(PART_STATEMENTS).enumerate() {
        let name = ident(&format!("part{i}"));
        body.extend(quote! {
            #[inline(never)]
            #[allow(unused_variables, clippy::too_many_arguments)]
            fn #name(#(#inputs: &[f64],)* z: &mut [f64], t: &mut [f64], #(#outputs: &mut [f64]),*) {
                #(#part)*
            }
            #name(#(&#inputs[..],)* &mut z, &mut t, #(&mut #outputs[..]),*);
        });
    }
    Ok((body, ops))
}

/// One evaluator: `exprs` over the symbols `params` (read from `sources`) into `targets`, as
/// statements over temporaries `t0, t1, ...` (or `t[0], t[1], ...` with `in_array`), and how
/// many temporaries they use.
fn block(
    exprs: &[Atom],
    params: &[Symbol],
    sources: &[TokenStream],
    targets: &[TokenStream],
    in_array: bool,
) -> Result<(Vec<TokenStream>, Ops, usize), Error> {
    if exprs.is_empty() {
        return Ok((Vec::new(), Ops::default(), 0));
    }
    let param_atoms: Vec<Atom> = params.iter().map(|s| Atom::var(*s)).collect();
    let size: usize = exprs.iter().map(|e| e.to_string().len()).sum();
    let label = format!(
        "evaluator of {} expressions ({size} characters) over {} inputs",
        exprs.len(),
        params.len()
    );
    let evaluator = crate::timing::stage(&label, || {
        Atom::evaluator_multiple(exprs, &param_atoms)
            .horner_iterations(if size > HORNER_SEARCH_LIMIT {
                1
            } else {
                HORNER_ITERATIONS
            })
            .cores(1)
            .build()
            .map_err(|e| Error::Symbolic(format!("building an evaluator: {e:?}")))
            .map(|e| e.map_coeff(&|c| c.re.to_f64()))
    })?;
    let exported = evaluator.export_instructions();
    if !exported.sub_evaluators.is_empty() {
        return Err(Error::Symbolic(
            "unexpected sub-evaluators in an exported evaluator".into(),
        ));
    }
    let constants = &exported.constants;
    let slot = |s: &Slot| -> TokenStream {
        match s {
            Slot::Param(i) => sources[*i].clone(),
            Slot::Const(i) => number(constants[*i]),
            Slot::Temp(i) if in_array => {
                let i = Literal::usize_unsuffixed(*i);
                quote!(t[#i])
            }
            Slot::Temp(i) => {
                let t = ident(&format!("t{i}"));
                quote!(#t)
            }
            Slot::Out(i) => targets[*i].clone(),
        }
    };
    let s = symbols();
    let mut ops = Ops::default();
    let mut body = Vec::new();
    for instruction in &exported.instructions {
        let statement = match instruction {
            Instruction::Add(o, args, _) => {
                ops.additions += args.len() - 1;
                let (o, args) = (slot(o), args.iter().map(slot));
                quote!(#o = #(#args)+*;)
            }
            Instruction::Mul(o, args, _) => {
                ops.multiplications += args.len() - 1;
                let o = slot(o);
                let mut product = slot(&args[0]);
                for a in &args[1..] {
                    let a = slot(a);
                    product = quote!(#product * #a);
                }
                quote!(#o = #product;)
            }
            Instruction::Pow(o, b, e, _) => {
                let (o, b) = (slot(o), slot(b));
                ops.multiplications += 1;
                match *e {
                    -1 => quote!(#o = 1.0 / #b;),
                    2 => quote!(#o = #b * #b;),
                    -2 => quote!(#o = 1.0 / (#b * #b);),
                    e => {
                        let e = Literal::i32_unsuffixed(e as i32);
                        quote!(#o = powi(#b, #e);)
                    }
                }
            }
            Instruction::Powf(o, b, e, _) => {
                ops.functions += 1;
                let exponent = match e {
                    Slot::Const(i) => Some(constants[*i]),
                    _ => None,
                };
                let (o, b, e) = (slot(o), slot(b), slot(e));
                // Half-integer powers (distances and their derivatives) by sqrt: several times
                // faster than pow, within an ulp or two of it.
                match exponent {
                    Some(0.5) => quote!(#o = sqrt(#b);),
                    Some(-0.5) => quote!(#o = 1.0 / sqrt(#b);),
                    Some(1.5) => quote!(#o = #b * sqrt(#b);),
                    Some(-1.5) => quote!(#o = 1.0 / (#b * sqrt(#b));),
                    _ => quote!(#o = powf(#b, #e);),
                }
            }
            Instruction::Fun(o, call, _) => {
                ops.functions += 1;
                let (symbol, _tags, args) = &**call;
                let name = if *symbol == Symbol::SIN {
                    "sin"
                } else if *symbol == Symbol::COS {
                    "cos"
                } else if *symbol == Symbol::SQRT {
                    "sqrt"
                } else if *symbol == Symbol::EXP {
                    "exp"
                } else if *symbol == Symbol::LOG {
                    "ln"
                } else if *symbol == Symbol::ABS {
                    "abs"
                } else if *symbol == s.max0 {
                    "max0"
                } else if *symbol == s.step {
                    "step"
                } else if *symbol == s.atan2 {
                    "atan2"
                } else {
                    return Err(Error::Symbolic(format!(
                        "no Rust helper for function {}",
                        symbol.get_name()
                    )));
                };
                let f = ident(name);
                let (o, args) = (slot(o), args.iter().map(slot));
                quote!(#o = #f(#(#args),*);)
            }
            Instruction::Assign(o, v) => {
                let (o, v) = (slot(o), slot(v));
                quote!(#o = #v;)
            }
            other => {
                return Err(Error::Symbolic(format!(
                    "unsupported evaluator instruction {other}"
                )))
            }
        };
        body.push(statement);
    }
    Ok((body, ops, exported.temporary_count))
}

pub fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// A float literal that round-trips exactly; negative values parenthesized.
pub fn number(x: f64) -> TokenStream {
    let lit = Literal::f64_unsuffixed(x.abs());
    if x.is_sign_negative() {
        quote!((-#lit))
    } else {
        quote!(#lit)
    }
}
