//! Every Symbolica symbol the generator uses, created once per process in one fixed order.
//!
//! Symbolica orders terms by symbol creation, so symbols are named by role and index (`q3`,
//! `v3`, `a3`, `p7`, `u1`) and all are created up front: the output for a spec is then the same
//! whichever specs were generated before it in the process.

use std::sync::{Mutex, OnceLock};

use symbolica::atom::AtomView;
use symbolica::prelude::*;

use crate::spec::expr::{Expr, Function};
// The largest model the symbol table covers: validation refuses larger ones.
use crate::spec::{MAX_COORDINATES, MAX_INPUTS, MAX_PARAMETERS};

/// The symbol table: coordinates q, velocities v, accelerations a, parameters p, inputs u, and
/// the non-smooth helper functions.
pub struct Symbols {
    pub q: Vec<Symbol>,
    pub v: Vec<Symbol>,
    pub a: Vec<Symbol>,
    pub p: Vec<Symbol>,
    pub u: Vec<Symbol>,
    /// `max0(x) = max(x, 0)`; its derivative is `step(x)`.
    pub max0: Symbol,
    /// `step(x) = 1 if x > 0 else 0`; its derivative is taken as 0 (exact away from x = 0).
    pub step: Symbol,
    /// `atan2(y, x)`, the angle of (x, y) in (-pi, pi].
    pub atan2: Symbol,
    /// `norm(x, z) = sqrt(x^2 + z^2)`, the length of a vector: its derivative along argument
    /// i is `div0(arg_i, norm(x, z))`, so at the zero vector, where the length has no
    /// derivative, it is the zero subgradient (the smallest element of the subdifferential, the
    /// unit disc). A length defined as an intermediate refers to itself instead
    /// (`Graph::definition_partial`).
    pub norm: Symbol,
    /// `norm3(x, y, z) = sqrt(x^2 + y^2 + z^2)`, a spatial vector's length, differentiated as
    /// `norm` is.
    pub norm3: Symbol,
    /// `div0(a, b) = a / b`, and 0 where b = 0 (a NaN in a or b still gives NaN).
    pub div0: Symbol,
    /// Intermediates z0, z1, ...: created on demand, always in index order.
    z: Mutex<Vec<Symbol>>,
}

/// The process-wide symbol table.
pub fn symbols() -> &'static Symbols {
    static SYMBOLS: OnceLock<Symbols> = OnceLock::new();
    SYMBOLS.get_or_init(create)
}

fn create() -> Symbols {
    let family = |prefix: &str, n: usize| -> Vec<Symbol> {
        (0..n).map(|i| symbol!(&format!("{prefix}{i}"))).collect()
    };
    let q = family("q", MAX_COORDINATES);
    let v = family("v", MAX_COORDINATES);
    let a = family("a", MAX_COORDINATES);
    let p = family("p", MAX_PARAMETERS);
    let u = family("u", MAX_INPUTS);
    let step = symbol!(
        "step",
        der = |_f, _arg, out| {
            out.to_num(0);
        },
        eval = EvaluationInfo::new().register(|x: &[f64]| if x[0] > 0.0 { 1.0 } else { 0.0 })
    );
    let max0 = symbol!(
        "max0",
        der = |f, _arg, out| {
            if let AtomView::Fun(call) = f {
                if let Some(x) = call.iter().next() {
                    **out = function!(symbol!("step"), x.to_owned());
                }
            }
        },
        eval = EvaluationInfo::new().register(|x: &[f64]| x[0].max(0.0))
    );
    let atan2 = symbol!(
        "atan2",
        der = |f, arg, out| {
            if let AtomView::Fun(call) = f {
                let args: Vec<Atom> = call.iter().map(|a| a.to_owned()).collect();
                if let [y, x] = args.as_slice() {
                    let r2 = x * x + y * y;
                    **out = if arg == 0 { x / &r2 } else { -(y / &r2) };
                }
            }
        },
        eval = EvaluationInfo::new().register(|x: &[f64]| x[0].atan2(x[1]))
    );
    let div0 = symbol!(
        "div0",
        der = |f, arg, out| {
            if let AtomView::Fun(call) = f {
                let args: Vec<Atom> = call.iter().map(|a| a.to_owned()).collect();
                if let [a, b] = args.as_slice() {
                    // Exact where b != 0: d(a/b)/da = 1/b, d(a/b)/db = -a/b^2.
                    let div0 = symbol!("div0");
                    **out = if arg == 0 {
                        function!(div0, Atom::num(1), b.to_owned())
                    } else {
                        -function!(div0, a.to_owned(), b * b)
                    };
                }
            }
        },
        eval = EvaluationInfo::new().register(|x: &[f64]| ratio_or_zero(x[0], x[1]))
    );
    let norm = symbol!(
        "norm",
        der = |f, arg, out| {
            if let AtomView::Fun(call) = f {
                if let Some(x) = call.iter().nth(arg) {
                    **out = function!(symbol!("div0"), x.to_owned(), f.to_owned());
                }
            }
        },
        eval = EvaluationInfo::new().register(|x: &[f64]| (x[0] * x[0] + x[1] * x[1]).sqrt())
    );
    // Created after every symbol of the planar models, so that their terms keep their order.
    let norm3 = symbol!(
        "norm3",
        der = |f, arg, out| {
            if let AtomView::Fun(call) = f {
                if let Some(x) = call.iter().nth(arg) {
                    **out = function!(symbol!("div0"), x.to_owned(), f.to_owned());
                }
            }
        },
        eval = EvaluationInfo::new()
            .register(|x: &[f64]| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt())
    );
    Symbols {
        q,
        v,
        a,
        p,
        u,
        max0,
        step,
        atan2,
        norm,
        norm3,
        div0,
        z: Mutex::new(Vec::new()),
    }
}

impl Symbols {
    /// The intermediate symbol `z{k}`.
    pub fn z(&self, k: usize) -> Symbol {
        let mut z = self.z.lock().expect("symbol table lock");
        while z.len() <= k {
            let next = symbol!(&format!("z{}", z.len()));
            z.push(next);
        }
        z[k]
    }

    pub fn max0(&self, x: Atom) -> Atom {
        function!(self.max0, x)
    }
    pub fn step(&self, x: Atom) -> Atom {
        function!(self.step, x)
    }
    pub fn atan2(&self, y: Atom, x: Atom) -> Atom {
        function!(self.atan2, y, x)
    }
    pub fn norm(&self, x: Atom, z: Atom) -> Atom {
        function!(self.norm, x, z)
    }
    pub fn norm3(&self, x: Atom, y: Atom, z: Atom) -> Atom {
        function!(self.norm3, x, y, z)
    }
    pub fn div0(&self, a: Atom, b: Atom) -> Atom {
        function!(self.div0, a, b)
    }
}

/// `a / b`, 0 where `b = 0`: the generated helper of the same name.
fn ratio_or_zero(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        0.0
    } else {
        a / b
    }
}

/// An exact number: decimals as written in the spec become rationals (0.1 -> 1/10).
pub fn number(x: f64) -> Atom {
    if x == x.trunc() && x.abs() < 1e15 {
        return Atom::num(x as i64);
    }
    let text = format!("{x:e}");
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let negative = mantissa.starts_with('-');
    let (int, frac) = mantissa
        .trim_start_matches('-')
        .split_once('.')
        .unwrap_or((mantissa.trim_start_matches('-'), ""));
    let digits: i128 = format!("{int}{frac}").parse().unwrap_or(0);
    let scale = exponent - frac.len() as i32;
    if scale.unsigned_abs() > 36 {
        return Atom::num(x);
    }
    let sign = if negative { -1 } else { 1 };
    if scale >= 0 {
        Atom::num(sign * digits * 10i128.pow(scale as u32))
    } else {
        Atom::num((sign * digits, 10i128.pow((-scale) as u32)))
    }
}

/// A spec expression as an atom over the parameter symbols.
pub fn to_atom(e: &Expr) -> Atom {
    let s = symbols();
    let b = |x: &Expr| to_atom(x);
    match e {
        Expr::Number(x) => number(*x),
        Expr::Parameter(i) => Atom::var(s.p[*i]),
        Expr::Pi => Atom::var(Symbol::PI),
        Expr::Neg(x) => -b(x),
        Expr::Add(x, y) => b(x) + b(y),
        Expr::Sub(x, y) => b(x) - b(y),
        Expr::Mul(x, y) => b(x) * b(y),
        Expr::Div(x, y) => b(x) / b(y),
        Expr::Pow(x, y) => b(x).pow(b(y)),
        Expr::Call(f, x) => {
            let symbol = match f {
                Function::Sqrt => Symbol::SQRT,
                Function::Sin => Symbol::SIN,
                Function::Cos => Symbol::COS,
                Function::Tan => {
                    return function!(Symbol::SIN, b(x)) / function!(Symbol::COS, b(x))
                }
                Function::Exp => Symbol::EXP,
                Function::Ln => Symbol::LOG,
                Function::Abs => Symbol::ABS,
            };
            function!(symbol, b(x))
        }
    }
}
