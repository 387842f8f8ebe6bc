//! Named intermediates `name := expression` and differentiation through them (forward-mode
//! chain rule), so that element laws, their Jacobians and outputs stay a compact graph instead
//! of trees in which every use repeats a whole subexpression.
//!
//! `d e / d x = partial e / partial x + sum_k (partial e / partial z_k) (d z_k / d x)`, where each
//! non-trivial `d z_k / d x` becomes an intermediate itself, memoized. The same rule along the
//! velocities, `sum_i (d e / d q_i) qd_i`, gives rates in one pass however deep the graph is.
//! Equal definitions (and negated ones) share one intermediate.
//!
//! Every intermediate has a name that says what it measures, given by the element that defines
//! it (`seat_pelvis_penetration`, `belt_span0_tension`) or derived from the intermediate it is
//! the derivative of: `x__d_y` is dx/dy (y a coordinate, `y_dot` its velocity, a parameter or an
//! input; or another intermediate, the others held fixed), `x_rate` is `sum_i (dx/dq_i) qd_i` (for x of positions alone, its time derivative)
//! and `x_accel` is `sum_i (dx/dqd_i) qdd_i`. The generated code and the report use these names,
//! so they depend on the spec's element and coordinate names, never on the order in which
//! intermediates were created: a spec edit renames only what it changes.

use std::collections::{HashMap, HashSet};

use symbolica::atom::AtomView;
use symbolica::prelude::*;

use super::symbols::symbols;

/// What a derivative is taken along.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Direction {
    /// A base symbol x: d/dx.
    Symbol(Symbol),
    /// The velocities: `sum_i (d/dq_i) v_i`, the time derivative at zero accelerations.
    Velocities,
    /// The accelerations: `sum_i (d/dv_i) a_i`, the rest of the time derivative.
    Accelerations,
}

/// One intermediate: its symbol in expressions, its name in code and reports, its definition.
pub struct Definition {
    pub symbol: Symbol,
    pub name: String,
    pub value: Atom,
}

/// The intermediates of one model, in definition order (each refers only to earlier ones).
pub struct Graph {
    definitions: Vec<Definition>,
    index: HashMap<Symbol, usize>,
    /// Canonical text of each definition -> its intermediate.
    defined: HashMap<String, usize>,
    derivatives: HashMap<(usize, Direction), Atom>,
    /// d z_k / d z_j with the other intermediates fixed, itself an intermediate when it is not
    /// a number or a symbol: shared by the derivatives of z_k along every direction.
    partials: HashMap<(usize, usize), Atom>,
    /// Names of the base symbols (coordinates, velocities, parameters, inputs) in derived names.
    base_names: HashMap<Symbol, String>,
    /// Per intermediate: whether it depends on a velocity (directly or through others).
    moves: Vec<bool>,
    /// `z_rate` -> `z`, for the rates of intermediates of positions alone.
    rate_of: HashMap<usize, usize>,
    /// Every name given so far, and the names no intermediate may take.
    taken: HashSet<String>,
}

/// Names the generated functions use for their own arguments and helpers: never an
/// intermediate's.
const RESERVED: &[&str] = &[
    "p", "q", "qd", "qdd", "u", "m", "k", "qnc", "f", "y", "e", "z", "df_dq", "df_dqd", "df_du",
    "dma_dq", "dy_dq", "dy_dqd", "dy_dqdd", "dy_du", "sin", "cos", "sqrt", "exp", "ln", "abs",
    "max0", "step", "atan2", "powi", "powf", "norm", "norm3", "div0",
];

impl Graph {
    /// An empty graph; `base_names` names the base symbols in derived names.
    pub fn new(base_names: HashMap<Symbol, String>) -> Graph {
        Graph {
            definitions: Vec::new(),
            index: HashMap::new(),
            defined: HashMap::new(),
            derivatives: HashMap::new(),
            partials: HashMap::new(),
            base_names,
            moves: Vec::new(),
            rate_of: HashMap::new(),
            taken: RESERVED.iter().map(|s| s.to_string()).collect(),
        }
    }

    /// `name := definition`, returned as the intermediate's symbol; numbers (`sqrt(2)` too) and
    /// multiples of one symbol are returned as they are, and a definition made before (or its negation) as that
    /// intermediate (or its negation), whatever name was asked for.
    pub fn define(&mut self, name: &str, definition: Atom) -> Atom {
        if is_scaled_symbol(&definition) || definition.get_all_symbols(false).is_empty() {
            return definition;
        }
        let text = definition.to_canonical_string();
        if let Some(z) = self.existing_text(&text, &definition) {
            return z;
        }
        let k = self.definitions.len();
        let z = symbols().z(k);
        let name = self.unique(name);
        let velocities = &symbols().v;
        let moves = definition
            .get_all_symbols(false)
            .iter()
            .any(|s| velocities.contains(s) || self.position(*s).is_some_and(|j| self.moves[j]));
        self.moves.push(moves);
        self.defined.insert(text, k);
        self.definitions.push(Definition {
            symbol: z,
            name,
            value: definition,
        });
        self.index.insert(z, k);
        Atom::var(z)
    }

    /// `name`, or `name_2`, `name_3`, ... if it is taken.
    fn unique(&mut self, name: &str) -> String {
        let mut candidate = name.to_string();
        let mut n = 2;
        while self.taken.contains(&candidate) {
            candidate = format!("{name}_{n}");
            n += 1;
        }
        self.taken.insert(candidate.clone());
        candidate
    }

    /// The intermediate (or its negation) defined as `e`, whose canonical text is `text`.
    fn existing_text(&self, text: &str, e: &Atom) -> Option<Atom> {
        let z = |k: &usize| Atom::var(self.definitions[*k].symbol);
        if let Some(k) = self.defined.get(text) {
            return Some(z(k));
        }
        let negated = (-e).to_canonical_string();
        self.defined.get(&negated).map(|k| -z(k))
    }

    /// The intermediate `z` (or `-z`) whose definition is `e` (or `-e`), if there is one.
    fn existing(&self, e: &Atom) -> Option<Atom> {
        self.existing_text(&e.to_canonical_string(), e)
    }

    /// The printed name of every symbol: the base symbols' and the intermediates'.
    pub fn names(&self) -> HashMap<Symbol, String> {
        let mut names = self.base_names.clone();
        names.extend(self.definitions.iter().map(|d| (d.symbol, d.name.clone())));
        names
    }

    /// The intermediates in definition order.
    pub fn definitions(&self) -> &[Definition] {
        &self.definitions
    }

    /// Index of an intermediate symbol.
    pub fn position(&self, z: Symbol) -> Option<usize> {
        self.index.get(&z).copied()
    }

    /// Intermediates appearing directly in `e`, in definition order.
    pub fn direct(&self, e: &Atom) -> Vec<usize> {
        let mut ks: Vec<usize> = e
            .get_all_symbols(false)
            .into_iter()
            .filter_map(|s| self.position(s))
            .collect();
        ks.sort_unstable();
        ks
    }

    /// Total derivative of `e` with respect to the base symbol `x`.
    pub fn derivative(&mut self, e: &Atom, x: Symbol) -> Atom {
        self.along(e, Direction::Symbol(x))
    }

    /// `sum_i (d e / d q_i) v_i`: the rate of `e` at the current velocities and zero
    /// accelerations, through the intermediates in one forward pass.
    pub fn along_velocities(&mut self, e: &Atom) -> Atom {
        self.along(e, Direction::Velocities)
    }

    /// `sum_i (d e / d v_i) a_i`, in one forward pass: for a momentum `p = M v`, `M a`.
    pub fn along_accelerations(&mut self, e: &Atom) -> Atom {
        self.along(e, Direction::Accelerations)
    }

    fn along(&mut self, e: &Atom, direction: Direction) -> Atom {
        let mut out = match direction {
            Direction::Symbol(x) if e.contains_symbol(x) => e.derivative(x),
            Direction::Symbol(_) => Atom::num(0),
            Direction::Velocities => self.partial_rate(e, None, &symbols().q, &symbols().v),
            Direction::Accelerations => self.partial_rate(e, None, &symbols().v, &symbols().a),
        };
        for k in self.direct(e) {
            let dz = self.intermediate_derivative(k, direction);
            if !dz.is_zero() {
                let z = self.definitions[k].symbol;
                out += e.derivative(z) * dz;
            }
        }
        out
    }

    /// `sum_i (partial e / partial x_i) y_i`, a coefficient equal to an intermediate written as
    /// that intermediate: the rate of `cos(theta)` refers to the `sin(theta)` already defined.
    /// `own`: `e` is the definition of that intermediate (see [`Graph::definition_partial`]).
    fn partial_rate(&self, e: &Atom, own: Option<usize>, x: &[Symbol], y: &[Symbol]) -> Atom {
        let present = e.get_all_symbols(false);
        let mut out = Atom::num(0);
        for (xi, yi) in x.iter().zip(y).filter(|(xi, _)| present.contains(xi)) {
            let c = match own {
                Some(k) => self.definition_partial(k, *xi),
                None => e.derivative(*xi),
            };
            out += self.existing(&c).unwrap_or(c) * Atom::var(*yi);
        }
        out
    }

    /// The partial derivative of intermediate k's definition by the symbol x, every other
    /// symbol held fixed. A length refers to itself: for `z_k = norm(a, b)` it is
    /// `div0(a, z_k) da/dx + div0(b, z_k) db/dx`, the zero subgradient where a = b = 0, where
    /// differentiating the definition would write `norm(a, b)` again in place of `z_k` (and the
    /// generated code compute the square root again). (One reciprocal `div0(1, z_k)` shared by
    /// the partials, multiplied, measured more instructions and more time than a division each.)
    fn definition_partial(&self, k: usize, x: Symbol) -> Atom {
        let s = symbols();
        let definition = &self.definitions[k].value;
        let AtomView::Fun(call) = definition.as_view() else {
            return definition.derivative(x);
        };
        if call.get_symbol() != s.norm && call.get_symbol() != s.norm3 {
            return definition.derivative(x);
        }
        let length = Atom::var(self.definitions[k].symbol);
        let mut out = Atom::num(0);
        for argument in call.iter().map(|a| a.to_owned()) {
            if argument.contains_symbol(x) {
                out += s.div0(argument.clone(), length.clone()) * argument.derivative(x);
            }
        }
        out
    }

    fn intermediate_derivative(&mut self, k: usize, direction: Direction) -> Atom {
        if let Some(d) = self.derivatives.get(&(k, direction)) {
            return d.clone();
        }
        // d(x_rate)/d(qd_i) = dx/dq_i for x of positions alone: the velocity Jacobians of the
        // mass matrix are the position Jacobians of the bias forces.
        if let (Direction::Symbol(x), Some(&source)) = (direction, self.rate_of.get(&k)) {
            let s = symbols();
            if let Some(i) = s.v.iter().position(|v| *v == x) {
                let z = Atom::var(self.definitions[source].symbol);
                let d = self.derivative(&z, s.q[i]);
                self.derivatives.insert((k, direction), d.clone());
                return d;
            }
        }
        let definition = self.definitions[k].value.clone();
        let mut d = match direction {
            Direction::Symbol(x) if definition.contains_symbol(x) => self.definition_partial(k, x),
            Direction::Symbol(_) => Atom::num(0),
            Direction::Velocities => {
                self.partial_rate(&definition, Some(k), &symbols().q, &symbols().v)
            }
            Direction::Accelerations => {
                self.partial_rate(&definition, Some(k), &symbols().v, &symbols().a)
            }
        };
        for j in self.direct(&definition) {
            let dz = self.intermediate_derivative(j, direction);
            if !dz.is_zero() {
                d += self.partial(k, j) * dz;
            }
        }
        let base = &self.definitions[k].name;
        let name = match direction {
            Direction::Symbol(x) => format!("{base}__d_{}", self.base_name(x)),
            Direction::Velocities => format!("{base}_rate"),
            Direction::Accelerations => format!("{base}_accel"),
        };
        let d = self.define(&name, d);
        if let (Direction::Velocities, false, Some(j)) = (
            direction,
            self.moves[k],
            d.get_all_symbols(false)
                .into_iter()
                .next()
                .and_then(|s| self.position(s)),
        ) {
            if Atom::var(self.definitions[j].symbol) == d {
                self.rate_of.insert(j, k);
            }
        }
        self.derivatives.insert((k, direction), d.clone());
        d
    }

    /// d z_k / d z_j with the other intermediates held fixed, named `z_k__d_z_j`.
    fn partial(&mut self, k: usize, j: usize) -> Atom {
        if let Some(p) = self.partials.get(&(k, j)) {
            return p.clone();
        }
        let p = self.definition_partial(k, self.definitions[j].symbol);
        let name = format!(
            "{}__d_{}",
            self.definitions[k].name, self.definitions[j].name
        );
        let p = self.define(&name, p);
        self.partials.insert((k, j), p.clone());
        p
    }

    fn base_name(&self, x: Symbol) -> String {
        self.base_names
            .get(&x)
            .cloned()
            .unwrap_or_else(|| x.get_name().to_string())
    }

    /// d e / dt for `e` in q and v (and intermediates): sum_i (de/dq_i) v_i + (de/dv_i) a_i.
    pub fn time_derivative(&mut self, e: &Atom, nq: usize) -> Atom {
        let s = symbols();
        let mut out = Atom::num(0);
        for i in 0..nq {
            let dq = self.derivative(e, s.q[i]);
            if !dq.is_zero() {
                out += dq * Atom::var(s.v[i]);
            }
            let dv = self.derivative(e, s.v[i]);
            if !dv.is_zero() {
                out += dv * Atom::var(s.a[i]);
            }
        }
        out
    }

    /// Row-major Jacobian d exprs / d wrt.
    pub fn jacobian(&mut self, exprs: &[Atom], wrt: &[Symbol]) -> Vec<Atom> {
        let mut out = Vec::with_capacity(exprs.len() * wrt.len());
        for e in exprs {
            for &x in wrt {
                out.push(self.derivative(e, x));
            }
        }
        out
    }

    /// All intermediates `exprs` need (transitively), in definition order.
    pub fn closure<'a>(&self, exprs: impl IntoIterator<Item = &'a Atom>) -> Vec<usize> {
        let mut needed = vec![false; self.definitions.len()];
        let mut stack: Vec<usize> = exprs.into_iter().flat_map(|e| self.direct(e)).collect();
        while let Some(k) = stack.pop() {
            if !needed[k] {
                needed[k] = true;
                stack.extend(self.direct(&self.definitions[k].value));
            }
        }
        (0..needed.len()).filter(|&k| needed[k]).collect()
    }
}

/// A number, a symbol, or a number times a symbol.
fn is_scaled_symbol(e: &Atom) -> bool {
    match e.as_view() {
        AtomView::Num(_) | AtomView::Var(_) => true,
        AtomView::Mul(m) => {
            let mut symbols = 0;
            for f in m.iter() {
                match f {
                    AtomView::Num(_) => {}
                    AtomView::Var(_) => symbols += 1,
                    _ => return false,
                }
            }
            symbols <= 1
        }
        _ => false,
    }
}
