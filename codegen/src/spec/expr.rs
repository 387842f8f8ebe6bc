//! The small expression language of spec values: numbers, parameter names, `+ - * / ^`,
//! parentheses, `pi` and the functions `sqrt sin cos tan exp ln abs`.
//!
//! Parsed without Symbolica, so a spec is validated (and its errors reported with columns)
//! before any symbolic work starts.

use std::fmt;

/// The longest expression text, in characters.
pub const MAX_EXPRESSION_LENGTH: usize = 4096;
/// The deepest nesting of an expression tree (parentheses, calls, signs, powers, each operator
/// of a chain), derived parameters substituted: the parser and the symbolic phase recurse on it.
pub const MAX_EXPRESSION_DEPTH: usize = 200;
/// The most nodes (numbers, names, operators, calls) of an expression, derived parameters
/// substituted.
pub const MAX_EXPRESSION_NODES: usize = 10_000;
/// The largest polynomial degree an expression may expand to (see [`Expr::degree`]): the
/// symbolic phase expands integer powers and products, so `(m*2)^1000000` would keep it busy
/// for minutes; the bundled specs stay below 10.
pub const MAX_EXPRESSION_DEGREE: f64 = 64.0;

/// A parsed expression; parameter names are resolved to indices by the validator.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Number(f64),
    /// A parameter, by index into [`crate::spec::Spec::parameters`].
    Parameter(usize),
    Pi,
    Neg(Box<Expr>),
    Add(Box<Expr>, Box<Expr>),
    Sub(Box<Expr>, Box<Expr>),
    Mul(Box<Expr>, Box<Expr>),
    Div(Box<Expr>, Box<Expr>),
    Pow(Box<Expr>, Box<Expr>),
    Call(Function, Box<Expr>),
}

/// The functions an expression may call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    Sqrt,
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Abs,
}

impl Function {
    fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "sqrt" => Self::Sqrt,
            "sin" => Self::Sin,
            "cos" => Self::Cos,
            "tan" => Self::Tan,
            "exp" => Self::Exp,
            "ln" => Self::Ln,
            "abs" => Self::Abs,
            _ => return None,
        })
    }

    fn apply(self, x: f64) -> f64 {
        match self {
            Self::Sqrt => x.sqrt(),
            Self::Sin => x.sin(),
            Self::Cos => x.cos(),
            Self::Tan => x.tan(),
            Self::Exp => x.exp(),
            Self::Ln => x.ln(),
            Self::Abs => x.abs(),
        }
    }
}

/// A syntax or name error at a character offset (0-based) in the expression text.
#[derive(Debug, Clone, PartialEq)]
pub struct ExprError {
    pub offset: usize,
    pub message: String,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{} (at character {})", self.message, self.offset + 1)
    }
}

impl Expr {
    /// Parses `text`, resolving each name through `lookup` (a parameter, or the expression of a
    /// derived parameter, which is substituted).
    ///
    /// Refuses, before any symbolic work, an expression beyond the limits: longer than
    /// [`MAX_EXPRESSION_LENGTH`] characters, nested deeper than [`MAX_EXPRESSION_DEPTH`], with
    /// more than [`MAX_EXPRESSION_NODES`] nodes or a degree above [`MAX_EXPRESSION_DEGREE`].
    pub fn parse(text: &str, lookup: &dyn Fn(&str) -> Option<Expr>) -> Result<Expr, ExprError> {
        let length = text.chars().count();
        if length > MAX_EXPRESSION_LENGTH {
            return Err(ExprError {
                offset: MAX_EXPRESSION_LENGTH,
                message: format!(
                    "the expression is {length} characters long, more than the limit of {MAX_EXPRESSION_LENGTH}"
                ),
            });
        }
        let mut parser = Parser {
            chars: text.chars().collect(),
            pos: 0,
            depth: 0,
            nodes: 0,
            lookup,
        };
        let expr = parser.sum()?;
        parser.skip_space();
        if let Some(c) = parser.peek() {
            return Err(parser.error(format!("unexpected '{c}'")));
        }
        let depth = expr.depth();
        if depth > MAX_EXPRESSION_DEPTH {
            return Err(ExprError {
                offset: 0,
                message: format!(
                    "the expression is nested {depth} levels deep (derived parameters substituted), more than the limit of {MAX_EXPRESSION_DEPTH}"
                ),
            });
        }
        let degree = expr.degree();
        if degree.is_nan() || degree > MAX_EXPRESSION_DEGREE {
            return Err(ExprError {
                offset: 0,
                message: format!(
                    "the expression expands to degree {degree:e} (derived parameters substituted), more than the limit of {MAX_EXPRESSION_DEGREE}: the symbolic phase would expand it"
                ),
            });
        }
        Ok(expr)
    }

    /// The depth of the tree: 1 for a leaf.
    pub fn depth(&self) -> usize {
        match self {
            Expr::Number(_) | Expr::Parameter(_) | Expr::Pi => 1,
            Expr::Neg(a) | Expr::Call(_, a) => 1 + a.depth(),
            Expr::Add(a, b)
            | Expr::Sub(a, b)
            | Expr::Mul(a, b)
            | Expr::Div(a, b)
            | Expr::Pow(a, b) => 1 + a.depth().max(b.depth()),
        }
    }

    /// The number of nodes.
    pub fn size(&self) -> usize {
        match self {
            Expr::Number(_) | Expr::Parameter(_) | Expr::Pi => 1,
            Expr::Neg(a) | Expr::Call(_, a) => 1 + a.size(),
            Expr::Add(a, b)
            | Expr::Sub(a, b)
            | Expr::Mul(a, b)
            | Expr::Div(a, b)
            | Expr::Pow(a, b) => 1 + a.size() + b.size(),
        }
    }

    /// A bound of the polynomial degree the symbolic phase may expand the expression to: a
    /// parameter has degree 1, a number 0, a sum the largest of its terms', a product or a
    /// quotient the sum of its factors', a power with a constant exponent e |e| times its
    /// base's (at least 1), a power with a parameter in the exponent or a call at least 1.
    pub fn degree(&self) -> f64 {
        match self {
            Expr::Number(_) | Expr::Pi => 0.0,
            Expr::Parameter(_) => 1.0,
            Expr::Neg(a) => a.degree(),
            Expr::Call(_, a) => a.degree().max(1.0),
            Expr::Add(a, b) | Expr::Sub(a, b) => a.degree().max(b.degree()),
            Expr::Mul(a, b) | Expr::Div(a, b) => a.degree() + b.degree(),
            Expr::Pow(a, b) => match b.constant() {
                Some(e) => e.abs() * a.degree().max(1.0),
                None => a.degree().max(b.degree()).max(1.0),
            },
        }
    }

    /// The value of an expression that reads no parameter.
    fn constant(&self) -> Option<f64> {
        let mut read = Vec::new();
        self.parameters(&mut read);
        read.is_empty().then(|| self.eval(&[]))
    }

    /// Numeric value given parameter values.
    pub fn eval(&self, params: &[f64]) -> f64 {
        match self {
            Expr::Number(v) => *v,
            Expr::Parameter(i) => params[*i],
            Expr::Pi => std::f64::consts::PI,
            Expr::Neg(a) => -a.eval(params),
            Expr::Add(a, b) => a.eval(params) + b.eval(params),
            Expr::Sub(a, b) => a.eval(params) - b.eval(params),
            Expr::Mul(a, b) => a.eval(params) * b.eval(params),
            Expr::Div(a, b) => a.eval(params) / b.eval(params),
            Expr::Pow(a, b) => a.eval(params).powf(b.eval(params)),
            Expr::Call(f, a) => f.apply(a.eval(params)),
        }
    }

    /// Indices of the parameters the expression reads.
    pub fn parameters(&self, out: &mut Vec<usize>) {
        match self {
            Expr::Number(_) | Expr::Pi => {}
            Expr::Parameter(i) => out.push(*i),
            Expr::Neg(a) | Expr::Call(_, a) => a.parameters(out),
            Expr::Add(a, b)
            | Expr::Sub(a, b)
            | Expr::Mul(a, b)
            | Expr::Div(a, b)
            | Expr::Pow(a, b) => {
                a.parameters(out);
                b.parameters(out);
            }
        }
    }
}

struct Parser<'a> {
    chars: Vec<char>,
    pos: usize,
    /// The nesting of the rule being parsed (each level a recursion of the parser).
    depth: usize,
    /// Nodes built so far, substituted derived parameters included.
    nodes: usize,
    lookup: &'a dyn Fn(&str) -> Option<Expr>,
}

impl Parser<'_> {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    /// Enters one more level of nesting, refused beyond [`MAX_EXPRESSION_DEPTH`] before the
    /// parser recurses into it.
    fn nest(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_EXPRESSION_DEPTH {
            return Err(self.error(format!(
                "the expression is nested more than {MAX_EXPRESSION_DEPTH} levels deep (the limit)"
            )));
        }
        Ok(())
    }

    /// Counts `n` more nodes, refused beyond [`MAX_EXPRESSION_NODES`].
    fn count(&mut self, n: usize) -> Result<(), ExprError> {
        self.nodes += n;
        if self.nodes > MAX_EXPRESSION_NODES {
            return Err(self.error(format!(
                "the expression has more than {MAX_EXPRESSION_NODES} nodes (derived parameters substituted; the limit)"
            )));
        }
        Ok(())
    }

    fn skip_space(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.pos += 1;
        }
    }

    fn error(&self, message: String) -> ExprError {
        ExprError {
            offset: self.pos,
            message,
        }
    }

    fn eat(&mut self, c: char) -> bool {
        self.skip_space();
        if self.peek() == Some(c) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    /// sum := product (('+' | '-') product)*
    fn sum(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.product()?;
        loop {
            if matches!(self.peek_operator(), Some('+' | '-')) {
                self.count(1)?;
            }
            if self.eat('+') {
                lhs = Expr::Add(Box::new(lhs), Box::new(self.product()?));
            } else if self.eat('-') {
                lhs = Expr::Sub(Box::new(lhs), Box::new(self.product()?));
            } else {
                return Ok(lhs);
            }
        }
    }

    /// product := unary (('*' | '/') unary)*
    fn product(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.unary()?;
        loop {
            if matches!(self.peek_operator(), Some('*' | '/')) {
                self.count(1)?;
            }
            if self.eat('*') {
                lhs = Expr::Mul(Box::new(lhs), Box::new(self.unary()?));
            } else if self.eat('/') {
                lhs = Expr::Div(Box::new(lhs), Box::new(self.unary()?));
            } else {
                return Ok(lhs);
            }
        }
    }

    /// unary := '-' unary | power
    fn unary(&mut self) -> Result<Expr, ExprError> {
        if self.eat('-') {
            self.nest()?;
            self.count(1)?;
            let operand = self.unary()?;
            self.depth -= 1;
            Ok(Expr::Neg(Box::new(operand)))
        } else {
            self.power()
        }
    }

    /// power := atom ('^' unary)?   (right-associative, binds tighter than unary minus on the left)
    fn power(&mut self) -> Result<Expr, ExprError> {
        let base = self.atom()?;
        if self.eat('^') {
            self.nest()?;
            self.count(1)?;
            let exponent = self.unary()?;
            self.depth -= 1;
            Ok(Expr::Pow(Box::new(base), Box::new(exponent)))
        } else {
            Ok(base)
        }
    }

    fn atom(&mut self) -> Result<Expr, ExprError> {
        self.skip_space();
        let start = self.pos;
        match self.peek() {
            Some('(') => {
                self.pos += 1;
                self.nest()?;
                let inner = self.sum()?;
                self.depth -= 1;
                if !self.eat(')') {
                    return Err(self.error("expected ')'".into()));
                }
                Ok(inner)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => {
                self.count(1)?;
                self.number()
            }
            Some(c) if c.is_alphabetic() || c == '_' => {
                let name = self.identifier();
                if self.eat('(') {
                    let Some(function) = Function::from_name(&name) else {
                        return Err(ExprError {
                            offset: start,
                            message: format!("unknown function '{name}'"),
                        });
                    };
                    self.nest()?;
                    self.count(1)?;
                    let arg = self.sum()?;
                    self.depth -= 1;
                    if !self.eat(')') {
                        return Err(self.error("expected ')'".into()));
                    }
                    return Ok(Expr::Call(function, Box::new(arg)));
                }
                if name == "pi" {
                    self.count(1)?;
                    return Ok(Expr::Pi);
                }
                match (self.lookup)(&name) {
                    Some(expr) => {
                        self.count(expr.size())?;
                        Ok(expr)
                    }
                    None => Err(ExprError {
                        offset: start,
                        message: format!("unknown parameter '{name}'"),
                    }),
                }
            }
            Some(c) => Err(self.error(format!("unexpected '{c}'"))),
            None => Err(self.error("unexpected end of expression".into())),
        }
    }

    /// The next character after white space, without consuming it.
    fn peek_operator(&mut self) -> Option<char> {
        self.skip_space();
        self.peek()
    }

    fn identifier(&mut self) -> String {
        let mut name = String::new();
        while let Some(c) = self.peek().filter(|c| c.is_alphanumeric() || *c == '_') {
            name.push(c);
            self.pos += 1;
        }
        name
    }

    fn number(&mut self) -> Result<Expr, ExprError> {
        let start = self.pos;
        let mut text = String::new();
        while let Some(c) = self.peek() {
            let exponent_sign = (c == '+' || c == '-') && text.ends_with(['e', 'E']);
            if c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E' || exponent_sign {
                text.push(c);
                self.pos += 1;
            } else {
                break;
            }
        }
        text.parse::<f64>()
            .map(Expr::Number)
            .map_err(|_| ExprError {
                offset: start,
                message: format!("malformed number '{text}'"),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lookup(name: &str) -> Option<Expr> {
        ["a", "b"]
            .iter()
            .position(|n| *n == name)
            .map(Expr::Parameter)
    }

    #[test]
    fn precedence_and_functions() {
        let e = Expr::parse("-a^2 + b*3/2 - sqrt(4) + 1e-1 + cos(pi)", &lookup).unwrap();
        let v = e.eval(&[3.0, 2.0]);
        assert!((v - (-9.0 + 3.0 - 2.0 + 0.1 - 1.0)).abs() < 1e-14, "{v}");
    }

    #[test]
    fn errors_name_the_offset() {
        let err = Expr::parse("a + c", &lookup).unwrap_err();
        assert_eq!(err.offset, 4);
        assert!(err.message.contains("unknown parameter 'c'"));
        assert!(Expr::parse("(a + b", &lookup).is_err());
        assert!(Expr::parse("a +", &lookup).is_err());
        assert!(Expr::parse("foo(a)", &lookup)
            .unwrap_err()
            .message
            .contains("unknown function"));
    }

    #[test]
    fn limits_are_refused_before_the_parser_recurses_past_them() {
        let deep = format!("{}a{}", "-(".repeat(1000), ")".repeat(1000));
        let error = Expr::parse(&deep, &lookup).unwrap_err();
        assert!(error.message.contains("nested more than 200"), "{error}");
        let deep = format!("{}a{}", "-(".repeat(10_000), ")".repeat(10_000));
        let error = Expr::parse(&deep, &lookup).unwrap_err();
        assert!(error.message.contains("characters long"), "{error}");
        let parentheses = format!("{}a{}", "(".repeat(50_000), ")".repeat(50_000));
        let error = Expr::parse(&parentheses, &lookup).unwrap_err();
        assert!(error.message.contains("characters long"), "{error}");
        // Just inside and just outside the depth limit (each parenthesis one level).
        let nested = |n: usize| format!("{}a{}", "(".repeat(n), ")".repeat(n));
        assert!(Expr::parse(&nested(199), &lookup).is_ok());
        assert!(Expr::parse(&nested(201), &lookup).is_err());
        // A left-leaning chain of 300 sums is as deep as it is long.
        let chain = vec!["a"; 301].join("+");
        let error = Expr::parse(&chain, &lookup).unwrap_err();
        assert!(error.message.contains("nested 301 levels deep"), "{error}");
        // Pow keeps its degree: 64 is the limit, 65 is refused, whatever the base.
        assert!(Expr::parse("(a*2)^64", &lookup).is_ok());
        for text in [
            "(a*2)^1000000*0.05",
            "(a*b)^33",
            "2^65",
            "(a^8)^9",
            "a^-(70)",
        ] {
            let error = Expr::parse(text, &lookup).unwrap_err();
            assert!(
                error.message.contains("expands to degree"),
                "{text}: {error}"
            );
        }
        // Substitution: a derived expression's nodes count where it is used.
        let big = Expr::parse(&vec!["a*b"; 100].join("+"), &lookup).unwrap();
        let derived = |name: &str| {
            (name == "big")
                .then(|| big.clone())
                .or_else(|| lookup(name))
        };
        let many = vec!["big"; 40].join("*0+");
        let error = Expr::parse(&many, &derived).unwrap_err();
        assert!(error.message.contains("more than 10000 nodes"), "{error}");
    }
}
