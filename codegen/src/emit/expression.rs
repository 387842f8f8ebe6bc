//! One expression -> one Rust expression, factored into a Horner form that reads like the
//! equation it computes.
//!
//! A sum is factored by its most frequent factor (a parameter, a velocity, a sine), recursively,
//! so `m_head * (a sin(x) + b cos(x)) + m_neck * (...)` comes out grouped by mass; calls whose
//! arguments are free of intermediates (`sin(q.pitch_pelvis + q.lumbar)`) become locals of the
//! function named after them (`sin_pitch_pelvis_lumbar`), computed once and shared by every
//! entry; calls of numbers are folded. Every choice depends on the expression alone, ordered by
//! the printed names of its symbols, never on Symbolica's internal order or on other entries,
//! so an edit that does not touch an expression does not change its code.

use std::collections::{BTreeMap, HashMap, HashSet};

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use symbolica::atom::AtomView;
use symbolica::coefficient::CoefficientView;
use symbolica::prelude::*;

use crate::symbolic::symbols::symbols;
use crate::Error;

/// Operation counts of emitted code, for reports and the scaling study.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ops {
    pub additions: usize,
    pub multiplications: usize,
    pub functions: usize,
}

impl Ops {
    pub fn total(&self) -> usize {
        self.additions + self.multiplications + self.functions
    }
}

/// How each symbol is written: base symbols (`q.lumbar`) and intermediates (`belt_stretch`).
pub struct Scope<'a> {
    pub symbols: &'a HashMap<Symbol, TokenStream>,
    /// The intermediates among the symbols: calls of them are not hoisted.
    pub intermediates: &'a HashSet<Symbol>,
    /// How a hoisted call is referred to: a local (`sin_lumbar`) or a field (`z.sin_lumbar`);
    /// `None`: calls are printed where they are used.
    pub hoisted_ref: Option<&'a dyn Fn(&Ident) -> TokenStream>,
}

/// Prints expressions of one function, collecting the calls it hoists.
pub struct Printer<'a> {
    scope: Scope<'a>,
    /// Name -> the call's Rust expression.
    hoisted: BTreeMap<String, TokenStream>,
    /// Canonical text of a hoisted call -> its name.
    hoisted_names: HashMap<String, String>,
    /// Printed names of symbols, for ordering.
    sort_names: HashMap<Symbol, String>,
    pub ops: Ops,
    /// Math helpers used (`sin`, `sqrt`, ...), for the module's imports.
    pub helpers: HashSet<&'static str>,
}

/// A printed subexpression and how tightly it binds.
#[derive(Clone)]
enum Tree {
    /// A name, literal, field or call.
    Leaf(TokenStream),
    /// Terms, each subtracted when its flag is set.
    Sum(Vec<(bool, Tree)>),
    /// Numerator and denominator factors.
    Product(Vec<Tree>, Vec<Tree>),
    Neg(Box<Tree>),
}

/// A term of a sum: coefficient times factors with non-zero integer exponents.
struct Term {
    coefficient: Coefficient,
    /// (factor key, exponent), sorted by key.
    factors: Vec<(usize, i64)>,
}

/// An exact rational where possible, else a float.
#[derive(Clone, Copy, PartialEq)]
enum Coefficient {
    Rational(i128, i128),
    Float(f64),
}

impl Coefficient {
    fn value(self) -> f64 {
        match self {
            Coefficient::Rational(n, d) => n as f64 / d as f64,
            Coefficient::Float(x) => x,
        }
    }
    fn is_negative(self) -> bool {
        self.value() < 0.0
    }
    fn abs(self) -> Coefficient {
        match self {
            Coefficient::Rational(n, d) => Coefficient::Rational(n.abs(), d),
            Coefficient::Float(x) => Coefficient::Float(x.abs()),
        }
    }
    fn is_one(self) -> bool {
        matches!(self, Coefficient::Rational(1, 1)) || self == Coefficient::Float(1.0)
    }
    fn add(self, other: Coefficient) -> Coefficient {
        match (self, other) {
            (Coefficient::Rational(a, b), Coefficient::Rational(c, d)) => {
                match (a.checked_mul(d), c.checked_mul(b), b.checked_mul(d)) {
                    (Some(x), Some(y), Some(m)) if x.checked_add(y).is_some() => {
                        let n = x + y;
                        let g = gcd(n.unsigned_abs(), m.unsigned_abs()).max(1) as i128;
                        Coefficient::Rational(n / g, m / g)
                    }
                    _ => Coefficient::Float(self.value() + other.value()),
                }
            }
            _ => Coefficient::Float(self.value() + other.value()),
        }
    }
    fn mul(self, other: Coefficient) -> Coefficient {
        match (self, other) {
            (Coefficient::Rational(a, b), Coefficient::Rational(c, d)) => {
                match (a.checked_mul(c), b.checked_mul(d)) {
                    (Some(n), Some(m)) => {
                        let g = gcd(n.unsigned_abs(), m.unsigned_abs()).max(1) as i128;
                        Coefficient::Rational(n / g, m / g)
                    }
                    _ => Coefficient::Float(self.value() * other.value()),
                }
            }
            _ => Coefficient::Float(self.value() * other.value()),
        }
    }
}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// The distinct factors of one sum: their atoms and printed sort keys.
struct Factors {
    atoms: Vec<Atom>,
    keys: Vec<String>,
    index: HashMap<String, usize>,
}

impl<'a> Printer<'a> {
    pub fn new(scope: Scope<'a>, sort_names: HashMap<Symbol, String>) -> Printer<'a> {
        Printer {
            scope,
            hoisted: BTreeMap::new(),
            hoisted_names: HashMap::new(),
            sort_names,
            ops: Ops::default(),
            helpers: HashSet::new(),
        }
    }

    /// The hoisted calls, `(name, expression)` sorted by name.
    pub fn hoisted(&self) -> Vec<(Ident, TokenStream)> {
        self.hoisted
            .iter()
            .map(|(name, e)| (ident(name), e.clone()))
            .collect()
    }

    /// `e` as a Rust expression. A call that is the whole expression is printed in place:
    /// hoisting it would only give the value a second name.
    pub fn print(&mut self, e: &Atom) -> Result<TokenStream, Error> {
        let tree = match e.as_view() {
            AtomView::Fun(_) => self.call(e.as_view(), false)?,
            v => self.tree(v)?,
        };
        Ok(render(&tree))
    }

    fn tree(&mut self, e: AtomView) -> Result<Tree, Error> {
        match e {
            AtomView::Num(_) => {
                let c = coefficient(e)?;
                Ok(signed(number_tree(c.abs()), c.is_negative()))
            }
            AtomView::Var(v) => self.symbol(v.get_symbol()),
            AtomView::Fun(_) => self.call(e, true),
            AtomView::Pow(_) | AtomView::Mul(_) | AtomView::Add(_) => {
                let mut factors = Factors {
                    atoms: Vec::new(),
                    keys: Vec::new(),
                    index: HashMap::new(),
                };
                let terms = match e {
                    AtomView::Add(a) => a
                        .iter()
                        .map(|t| self.term(t, &mut factors))
                        .collect::<Result<Vec<_>, _>>()?,
                    _ => vec![self.term(e, &mut factors)?],
                };
                self.horner(terms, &factors)
            }
        }
    }

    fn symbol(&mut self, s: Symbol) -> Result<Tree, Error> {
        if let Some(t) = self.scope.symbols.get(&s) {
            return Ok(Tree::Leaf(t.clone()));
        }
        if s == Symbol::PI {
            return Ok(Tree::Leaf(quote!(core::f64::consts::PI)));
        }
        if s == Symbol::E {
            return Ok(Tree::Leaf(quote!(core::f64::consts::E)));
        }
        Err(Error::Symbolic(format!(
            "no name for symbol {} in emitted code",
            s.get_name()
        )))
    }

    /// A product (or a single factor) as a coefficient and factor powers.
    fn term(&mut self, t: AtomView, factors: &mut Factors) -> Result<Term, Error> {
        let mut term = Term {
            coefficient: Coefficient::Rational(1, 1),
            factors: Vec::new(),
        };
        let items: Vec<AtomView> = match t {
            AtomView::Mul(m) => m.iter().collect(),
            _ => vec![t],
        };
        for f in items {
            match f {
                AtomView::Num(_) => term.coefficient = term.coefficient.mul(coefficient(f)?),
                AtomView::Pow(p) if is_number(p.get_base()) && is_number(p.get_exp()) => {
                    term.coefficient = term.coefficient.mul(Coefficient::Float(evaluate(f)?));
                }
                AtomView::Pow(p) => {
                    let (base, exp) = p.get_base_exp();
                    let euler = matches!(base, AtomView::Var(v) if v.get_symbol() == Symbol::E);
                    match integer(exp).filter(|_| !euler) {
                        Some(n) => push(&mut term, self.factor(base, factors), n),
                        None => {
                            // b^r with r not an integer: an opaque factor b^|r|, in the
                            // denominator for r < 0.
                            let negative = coefficient(exp).is_ok_and(|c| c.is_negative());
                            let magnitude = if negative {
                                base.to_owned().pow(-exp.to_owned())
                            } else {
                                f.to_owned()
                            };
                            let k = self.factor(magnitude.as_view(), factors);
                            push(&mut term, k, if negative { -1 } else { 1 });
                        }
                    }
                }
                _ => push(&mut term, self.factor(f, factors), 1),
            }
        }
        term.factors.sort_unstable();
        Ok(term)
    }

    fn factor(&mut self, f: AtomView, factors: &mut Factors) -> usize {
        let text = f.to_canonical_string();
        if let Some(&k) = factors.index.get(&text) {
            return k;
        }
        let k = factors.atoms.len();
        factors.index.insert(text, k);
        factors.keys.push(self.sort_key(f));
        factors.atoms.push(f.to_owned());
        k
    }

    /// The order factors are tried and printed in: by the spec names they contain.
    fn sort_key(&self, f: AtomView) -> String {
        let symbols = f.to_owned().get_all_symbols(true);
        let mut names: Vec<&str> = symbols
            .iter()
            .map(|s| {
                self.sort_names
                    .get(s)
                    .map_or_else(|| s.get_name(), |n| n.as_str())
            })
            .collect::<Vec<_>>();
        names.sort_unstable();
        let kind = match f {
            AtomView::Var(_) => "0",
            AtomView::Fun(_) => "1",
            _ => "2",
        };
        format!("{kind}{}", names.join(","))
    }

    /// Sum of `terms` by Horner's rule on the most frequent factor.
    fn horner(&mut self, terms: Vec<Term>, factors: &Factors) -> Result<Tree, Error> {
        let terms = combine(terms);
        if terms.is_empty() {
            return Ok(Tree::Leaf(quote!(0.0)));
        }
        // The factor (and exponent sign) in most terms; ties by sort key.
        let mut counts: BTreeMap<(usize, bool), usize> = BTreeMap::new();
        for t in &terms {
            for &(k, e) in &t.factors {
                *counts.entry((k, e > 0)).or_default() += 1;
            }
        }
        let best = counts
            .iter()
            .filter(|(_, &n)| n >= 2)
            .max_by(|(a, na), (b, nb)| {
                na.cmp(nb)
                    .then_with(|| factors.keys[b.0].cmp(&factors.keys[a.0]))
                    .then_with(|| a.1.cmp(&b.1))
            })
            .map(|(&key, _)| key);
        let Some((k, positive)) = best else {
            return self.plain_sum(terms, factors);
        };
        let (with, without): (Vec<Term>, Vec<Term>) = terms.into_iter().partition(|t| {
            t.factors
                .iter()
                .any(|&(j, e)| j == k && (e > 0) == positive)
        });
        let power = with
            .iter()
            .map(|t| {
                t.factors
                    .iter()
                    .find(|&&(j, _)| j == k)
                    .map_or(0, |&(_, e)| e.abs())
            })
            .min()
            .unwrap_or(1);
        let reduced: Vec<Term> = with
            .into_iter()
            .map(|mut t| {
                for f in &mut t.factors {
                    if f.0 == k {
                        f.1 -= if positive { power } else { -power };
                    }
                }
                t.factors.retain(|f| f.1 != 0);
                t
            })
            .collect();
        let inner = self.horner(reduced, factors)?;
        let factor = self.power(k, power, factors)?;
        self.ops.multiplications += 1;
        let grouped = if positive {
            product(vec![factor, inner], vec![])
        } else {
            product(vec![inner], vec![factor])
        };
        if without.is_empty() {
            return Ok(grouped);
        }
        let rest = self.horner(without, factors)?;
        self.ops.additions += 1;
        Ok(sum(vec![(false, grouped), (false, rest)]))
    }

    /// A sum without a common factor: terms in the order of their factors' sort keys.
    fn plain_sum(&mut self, mut terms: Vec<Term>, factors: &Factors) -> Result<Tree, Error> {
        terms.sort_by(|a, b| {
            let key = |t: &Term| -> Vec<&str> {
                t.factors
                    .iter()
                    .map(|&(k, _)| factors.keys[k].as_str())
                    .collect()
            };
            key(a).cmp(&key(b))
        });
        let mut items = Vec::with_capacity(terms.len());
        for t in terms {
            let negative = t.coefficient.is_negative();
            let mut numerator = Vec::new();
            let mut denominator = Vec::new();
            let c = t.coefficient.abs();
            if !c.is_one() || t.factors.iter().all(|&(_, e)| e < 0) {
                numerator.push(number_tree(c));
            }
            for &(k, e) in &t.factors {
                let p = self.power(k, e.abs(), factors)?;
                if e > 0 {
                    numerator.push(p);
                } else {
                    denominator.push(p);
                }
            }
            self.ops.multiplications += (numerator.len() + denominator.len()).saturating_sub(1);
            items.push((negative, product(numerator, denominator)));
        }
        self.ops.additions += items.len() - 1;
        if items.len() == 1 {
            let (negative, t) = items.pop().expect("one term");
            return Ok(signed(t, negative));
        }
        Ok(sum(items))
    }

    /// Factor `k` to the power `n >= 1`.
    fn power(&mut self, k: usize, n: i64, factors: &Factors) -> Result<Tree, Error> {
        let atom = &factors.atoms[k];
        let base = match atom.as_view() {
            AtomView::Pow(p) => {
                // An opaque b^r, r not an integer.
                let (b, r) = p.get_base_exp();
                let euler = matches!(b, AtomView::Var(v) if v.get_symbol() == Symbol::E);
                match coefficient(r) {
                    Ok(r) if !euler => self.fractional_power(b, r)?,
                    _ if euler => {
                        let r = self.tree(r)?;
                        let r = render(&r);
                        self.ops.functions += 1;
                        self.helpers.insert("exp");
                        Tree::Leaf(quote!(exp(#r)))
                    }
                    _ => {
                        let (b, r) = (self.tree(b)?, self.tree(r)?);
                        let (b, r) = (render(&b), render(&r));
                        self.ops.functions += 1;
                        self.helpers.insert("powf");
                        Tree::Leaf(quote!(powf(#b, #r)))
                    }
                }
            }
            v => self.tree(v)?,
        };
        Ok(match n {
            1 => base,
            2 if matches!(base, Tree::Leaf(_)) => {
                self.ops.multiplications += 1;
                product(vec![base.clone(), base], vec![])
            }
            n => {
                self.ops.multiplications += 1;
                self.helpers.insert("powi");
                let (b, n) = (render(&base), Literal::i64_unsuffixed(n));
                Tree::Leaf(quote!(powi(#b, #n)))
            }
        })
    }

    /// `b^r` for a positive non-integer r: half-integer powers by sqrt (several times faster than
    /// pow, within an ulp of it).
    fn fractional_power(&mut self, b: AtomView, r: Coefficient) -> Result<Tree, Error> {
        let base = self.tree(b)?;
        self.ops.functions += 1;
        let rendered = render(&base);
        match r.value() {
            0.5 => {
                self.helpers.insert("sqrt");
                Ok(Tree::Leaf(quote!(sqrt(#rendered))))
            }
            1.5 => {
                self.helpers.insert("sqrt");
                self.ops.multiplications += 1;
                Ok(product(
                    vec![base, Tree::Leaf(quote!(sqrt(#rendered)))],
                    vec![],
                ))
            }
            x => {
                self.helpers.insert("powf");
                let x = number(x);
                Ok(Tree::Leaf(quote!(powf(#rendered, #x))))
            }
        }
    }

    /// A function call: folded if its arguments are numbers, hoisted (if `hoist`) if they are
    /// sums of plus or minus base symbols (`sin(q.pitch_pelvis + q.lumbar)`), else printed in
    /// place.
    fn call(&mut self, e: AtomView, hoist: bool) -> Result<Tree, Error> {
        let AtomView::Fun(f) = e else {
            unreachable!("call of a function atom")
        };
        let args: Vec<AtomView> = f.iter().collect();
        if args.iter().all(|a| is_number(*a)) {
            let value = evaluate(e)?;
            return Ok(signed(
                number_tree(Coefficient::Float(value.abs())),
                value < 0.0,
            ));
        }
        let name = helper(f.get_symbol())?;
        self.helpers.insert(name);
        self.ops.functions += 1;
        let function = ident(name);
        let printed = args
            .iter()
            .map(|a| self.tree(*a).map(|t| render(&t)))
            .collect::<Result<Vec<_>, _>>()?;
        let call = quote!(#function(#(#printed),*));
        let named: Option<Vec<String>> = args.iter().map(|a| self.argument_name(*a)).collect();
        let (Some(hoisted_ref), Some(parts), true) = (self.scope.hoisted_ref, named, hoist) else {
            return Ok(Tree::Leaf(call));
        };
        let text = e.to_canonical_string();
        let local = match self.hoisted_names.get(&text) {
            Some(local) => local.clone(),
            None => {
                let mut local = format!("{name}_{}", parts.join("__"));
                while self.hoisted.contains_key(&local) {
                    local.push('_');
                }
                self.hoisted_names.insert(text, local.clone());
                self.hoisted.insert(local.clone(), call);
                local
            }
        };
        Ok(Tree::Leaf(hoisted_ref(&ident(&local))))
    }

    /// `pitch_pelvis_lumbar` for the argument pitch_pelvis + lumbar: base symbols (never
    /// intermediates) with coefficients plus or minus one; `None` for anything else.
    fn argument_name(&self, a: AtomView) -> Option<String> {
        let symbol_name = |v: AtomView| match v {
            AtomView::Var(s) if !self.scope.intermediates.contains(&s.get_symbol()) => {
                self.sort_names.get(&s.get_symbol()).cloned()
            }
            _ => None,
        };
        let term = |t: AtomView| -> Option<(String, bool)> {
            match t {
                AtomView::Var(_) => symbol_name(t).map(|n| (n, false)),
                AtomView::Mul(m) => {
                    let items: Vec<AtomView> = m.iter().collect();
                    match items.as_slice() {
                        [AtomView::Num(_), v] | [v, AtomView::Num(_)] => {
                            let c = items
                                .iter()
                                .find(|i| matches!(i, AtomView::Num(_)))
                                .and_then(|n| coefficient(*n).ok())?;
                            (c == Coefficient::Rational(-1, 1))
                                .then(|| symbol_name(*v).map(|n| (n, true)))?
                        }
                        _ => None,
                    }
                }
                _ => None,
            }
        };
        let mut parts: Vec<(String, bool)> = match a {
            AtomView::Add(s) => s.iter().map(term).collect::<Option<_>>()?,
            _ => vec![term(a)?],
        };
        parts.sort();
        let words: Vec<String> = parts
            .into_iter()
            .map(|(n, minus)| if minus { format!("minus_{n}") } else { n })
            .collect();
        let name = words.join("_");
        (name.len() <= 60).then_some(name)
    }
}

/// Terms with the same factors added into one (numbers that Symbolica kept apart, a rational
/// and a float); terms that cancel dropped.
fn combine(terms: Vec<Term>) -> Vec<Term> {
    let mut out: Vec<Term> = Vec::with_capacity(terms.len());
    for t in terms {
        match out.iter_mut().find(|o| o.factors == t.factors) {
            Some(o) => o.coefficient = o.coefficient.add(t.coefficient),
            None => out.push(t),
        }
    }
    out.retain(|t| t.coefficient.value() != 0.0);
    out
}

fn push(term: &mut Term, k: usize, n: i64) {
    match term.factors.iter_mut().find(|f| f.0 == k) {
        Some(f) => f.1 += n,
        None => term.factors.push((k, n)),
    }
    term.factors.retain(|f| f.1 != 0);
}

/// The Rust helper of a function symbol.
fn helper(f: Symbol) -> Result<&'static str, Error> {
    let s = symbols();
    Ok(if f == Symbol::SIN {
        "sin"
    } else if f == Symbol::COS {
        "cos"
    } else if f == Symbol::SQRT {
        "sqrt"
    } else if f == Symbol::EXP {
        "exp"
    } else if f == Symbol::LOG {
        "ln"
    } else if f == Symbol::ABS {
        "abs"
    } else if f == s.max0 {
        "max0"
    } else if f == s.step {
        "step"
    } else if f == s.atan2 {
        "atan2"
    } else if f == s.norm {
        "norm"
    } else if f == s.norm3 {
        "norm3"
    } else if f == s.div0 {
        "div0"
    } else {
        return Err(Error::Symbolic(format!(
            "no Rust helper for function {}",
            f.get_name()
        )));
    })
}

/// The value of a number atom.
fn coefficient(e: AtomView) -> Result<Coefficient, Error> {
    let AtomView::Num(n) = e else {
        return Err(Error::Symbolic(format!("{e} is not a number")));
    };
    match n.get_coeff_view() {
        CoefficientView::Natural(num, den, 0, _) => {
            Ok(Coefficient::Rational(num as i128, den as i128))
        }
        _ => Ok(Coefficient::Float(evaluate(e)?)),
    }
}

fn is_number(e: AtomView) -> bool {
    matches!(e, AtomView::Num(_))
}

/// The value of an expression of numbers.
fn evaluate(e: AtomView) -> Result<f64, Error> {
    e.to_owned()
        .evaluate(&HashMap::<Atom, f64>::new())
        .map_err(|err| Error::Symbolic(format!("evaluating {e}: {err:?}")))
}

/// An integer exponent.
fn integer(e: AtomView) -> Option<i64> {
    match coefficient(e).ok()? {
        Coefficient::Rational(n, 1) => i64::try_from(n).ok(),
        _ => None,
    }
}

fn number_tree(c: Coefficient) -> Tree {
    Tree::Leaf(match c {
        // A ratio whose decimal is long (1/3, 1/12) reads better as a division, which the
        // compiler folds to the same correctly rounded value.
        Coefficient::Rational(n, d) if d != 1 && decimal_digits(n as f64 / d as f64) > 8 => {
            let (n, d) = (number(n as f64), number(d as f64));
            quote!((#n / #d))
        }
        c => number(c.value()),
    })
}

/// Significant digits of the shortest round-trip decimal of `x`.
fn decimal_digits(x: f64) -> usize {
    let text = format!("{:e}", x.abs());
    let mantissa = text.split('e').next().unwrap_or("");
    mantissa.chars().filter(|c| c.is_ascii_digit()).count()
}

fn signed(t: Tree, negative: bool) -> Tree {
    if negative {
        Tree::Neg(Box::new(t))
    } else {
        t
    }
}

/// The product of the factors, flattened, with their signs pulled out in front.
fn product(numerator: Vec<Tree>, denominator: Vec<Tree>) -> Tree {
    let mut negative = false;
    let mut strip = |t: Tree| match t {
        Tree::Neg(x) => {
            negative = !negative;
            *x
        }
        t => t,
    };
    let mut num = Vec::new();
    for t in numerator {
        match strip(t) {
            Tree::Product(n, d) if d.is_empty() => num.extend(n),
            t => num.push(t),
        }
    }
    let den: Vec<Tree> = denominator.into_iter().map(&mut strip).collect();
    let t = if num.len() == 1 && den.is_empty() {
        num.pop().expect("one factor")
    } else {
        Tree::Product(num, den)
    };
    signed(t, negative)
}

fn sum(items: Vec<(bool, Tree)>) -> Tree {
    let mut out = Vec::new();
    for (minus, t) in items {
        match t {
            Tree::Sum(inner) => out.extend(inner.into_iter().map(|(m, t)| (m != minus, t))),
            Tree::Neg(t) => out.push((!minus, *t)),
            t => out.push((minus, t)),
        }
    }
    // Start with an added term where there is one: `b - a`, not `-a + b`.
    if let Some(i) = out.iter().position(|(minus, _)| !minus) {
        let first = out.remove(i);
        out.insert(0, first);
    }
    Tree::Sum(out)
}

/// Tokens with the fewest parentheses that keep the tree's meaning.
fn render(t: &Tree) -> TokenStream {
    match t {
        Tree::Leaf(x) => x.clone(),
        Tree::Neg(x) => {
            let inner = render_factor(x);
            quote!(-#inner)
        }
        Tree::Sum(items) => {
            let mut out = TokenStream::new();
            for (i, (minus, x)) in items.iter().enumerate() {
                let term = match x {
                    Tree::Sum(_) => {
                        let r = render(x);
                        quote!((#r))
                    }
                    _ => render(x),
                };
                out.extend(match (i, minus) {
                    (0, false) => term,
                    (0, true) => quote!(-#term),
                    (_, false) => quote!(+ #term),
                    (_, true) => quote!(- #term),
                });
            }
            out
        }
        Tree::Product(numerator, denominator) => {
            let num: Vec<TokenStream> = numerator.iter().map(render_factor).collect();
            let out = if num.is_empty() {
                quote!(1.0)
            } else {
                times(&num)
            };
            match denominator.len() {
                0 => out,
                1 if matches!(denominator[0], Tree::Leaf(_)) => {
                    let d = render(&denominator[0]);
                    quote!(#out / #d)
                }
                1 => {
                    let d = render(&denominator[0]);
                    quote!(#out / (#d))
                }
                _ => {
                    let d: Vec<TokenStream> = denominator.iter().map(render_factor).collect();
                    let d = times(&d);
                    quote!(#out / (#d))
                }
            }
        }
    }
}

/// `a * b * c`.
fn times(factors: &[TokenStream]) -> TokenStream {
    let mut out = factors[0].clone();
    for f in &factors[1..] {
        out.extend(quote!(* #f));
    }
    out
}

/// A factor of a product: sums, negations and products with a denominator in parentheses.
fn render_factor(t: &Tree) -> TokenStream {
    match t {
        Tree::Leaf(_) => render(t),
        Tree::Product(_, d) if d.is_empty() => render(t),
        _ => {
            let r = render(t);
            quote!((#r))
        }
    }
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
