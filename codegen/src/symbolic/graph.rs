//! Named intermediates `z_k := expression` and differentiation through them (forward-mode
//! chain rule), so that element laws, their Jacobians and outputs stay a compact graph instead
//! of trees in which every use repeats a whole subexpression.
//!
//! `d e / d x = partial e / partial x + sum_k (partial e / partial z_k) (d z_k / d x)`, where each
//! non-trivial `d z_k / d x` becomes an intermediate itself, memoized. The same rule along the
//! velocities, `sum_i (d e / d q_i) v_i`, gives rates in one pass however deep the graph is.
//! Equal definitions (and negated ones) share one intermediate.

use std::collections::HashMap;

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

/// The intermediates of one model, in definition order (each refers only to earlier ones).
#[derive(Default)]
pub struct Graph {
    definitions: Vec<(Symbol, Atom)>,
    index: HashMap<Symbol, usize>,
    /// Canonical text of each definition -> its intermediate.
    defined: HashMap<String, usize>,
    derivatives: HashMap<(usize, Direction), Atom>,
}

impl Graph {
    /// `z_k := definition`, returned as the atom `z_k`; numbers and multiples of one symbol are
    /// returned as they are, and a definition made before (or its negation) as that `z` (or `-z`).
    pub fn define(&mut self, definition: Atom) -> Atom {
        if is_scaled_symbol(&definition) {
            return definition;
        }
        if let Some(z) = self.existing(&definition) {
            return z;
        }
        let k = self.definitions.len();
        let z = symbols().z(k);
        self.defined.insert(definition.to_canonical_string(), k);
        self.definitions.push((z, definition));
        self.index.insert(z, k);
        Atom::var(z)
    }

    /// The intermediate `z` (or `-z`) whose definition is `e` (or `-e`), if there is one.
    fn existing(&self, e: &Atom) -> Option<Atom> {
        let z = |k: &usize| Atom::var(self.definitions[*k].0);
        if let Some(k) = self.defined.get(&e.to_canonical_string()) {
            return Some(z(k));
        }
        let negated = (-e).to_canonical_string();
        self.defined.get(&negated).map(|k| -z(k))
    }

    /// The intermediates in definition order.
    pub fn definitions(&self) -> &[(Symbol, Atom)] {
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
            Direction::Velocities => self.partial_rate(e, &symbols().q, &symbols().v),
            Direction::Accelerations => self.partial_rate(e, &symbols().v, &symbols().a),
        };
        for k in self.direct(e) {
            let dz = self.intermediate_derivative(k, direction);
            if !dz.is_zero() {
                let z = self.definitions[k].0;
                out += e.derivative(z) * dz;
            }
        }
        out
    }

    /// `sum_i (partial e / partial x_i) y_i`, a coefficient equal to an intermediate written as
    /// that intermediate: the rate of `cos(theta)` refers to the `sin(theta)` already defined.
    fn partial_rate(&self, e: &Atom, x: &[Symbol], y: &[Symbol]) -> Atom {
        let present = e.get_all_symbols(false);
        let mut out = Atom::num(0);
        for (xi, yi) in x.iter().zip(y).filter(|(xi, _)| present.contains(xi)) {
            let c = e.derivative(*xi);
            out += self.existing(&c).unwrap_or(c) * Atom::var(*yi);
        }
        out
    }

    fn intermediate_derivative(&mut self, k: usize, direction: Direction) -> Atom {
        if let Some(d) = self.derivatives.get(&(k, direction)) {
            return d.clone();
        }
        let definition = self.definitions[k].1.clone();
        let d = self.along(&definition, direction);
        let d = self.define(d);
        self.derivatives.insert((k, direction), d.clone());
        d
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
    pub fn closure(&self, exprs: &[Atom]) -> Vec<usize> {
        let mut needed = vec![false; self.definitions.len()];
        let mut stack: Vec<usize> = exprs.iter().flat_map(|e| self.direct(e)).collect();
        while let Some(k) = stack.pop() {
            if !needed[k] {
                needed[k] = true;
                stack.extend(self.direct(&self.definitions[k].1));
            }
        }
        (0..needed.len()).filter(|&k| needed[k]).collect()
    }

    /// Dependency depth of each intermediate in `ks` (0: defined from base symbols only).
    pub fn levels(&self, ks: &[usize]) -> HashMap<usize, usize> {
        let mut level = HashMap::new();
        for &k in ks {
            let l = self
                .direct(&self.definitions[k].1)
                .iter()
                .map(|j| level.get(j).map_or(0, |l| l + 1))
                .max()
                .unwrap_or(0);
            level.insert(k, l);
        }
        level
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
