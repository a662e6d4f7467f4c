//! `ExpressionBasedCoordinateForce`: a generalized force given as a Lepton expression of the
//! coordinate's value `q` (rad or m) and speed `qdot` (rad/s or m/s).
//!
//! [`Expression`] reproduces what OpenSim 4.6 does with the `expression` text
//! (`ExpressionBasedCoordinateForce::extendConnectToModel`, `Vendors/lepton`):
//!
//! 1. every whitespace character (C `isspace`) is removed, so `q dot` reads as `qdot`;
//! 2. the text is split at `;`: the first part is the expression, each later part a definition
//!    `name=expr`. Definitions are read from the **last** to the first, and each may use the
//!    names defined after it in the text (`2*a; a=b+1; b=q`); a use of a name substitutes its
//!    tree;
//! 3. Lepton's grammar: numbers (`digits[.digits][e[±]digits]`, also `.5`, `1.`), variables,
//!    `name(` function calls with comma-separated arguments, parentheses, and the binary
//!    operators `+ -` (precedence 0), `* /` (1), `^` (3, right-associative); a leading `-` is
//!    a negation binding tighter than `* /` but looser than `^`, so `-q^2 = -(q^2)`,
//!    `2^-q^2 = 2^(-(q^2))` and `-q*2 = (-q)*2`. There is no unary `+`;
//! 4. functions `sqrt exp log sin cos sec csc tan cot asin acos atan sinh cosh tanh erf erfc`
//!    `step` (x ≥ 0 → 1, else 0), `delta` (x = 0 → 1), `square cube recip abs` (one argument),
//!    `min max` (two; C++ `std::min`/`std::max` semantics for NaN);
//! 5. Lepton's `optimize()`: constant sub-trees are folded, then algebraic rewrites are applied
//!    until nothing changes (`x/c → x·(1/c)`, `x^2 → square(x)`, `x^3 → cube(x)`,
//!    `x^0.5 → sqrt(x)`, other constant powers with Lepton's repeated-squaring loop for integer
//!    exponents, `x·0 → 0`, `x − x → 0`, merged constant factors, ...). These rewrites change
//!    the last bits of some results (and e.g. make `0*x` finite for infinite `x`), so they are
//!    reproduced rule for rule; results are then bit-identical to OpenSim's on the same libm.
//!
//! Differences from OpenSim, all for inputs OpenSim cannot use either:
//! * a variable other than `q`/`qdot` that survives the optimization is an error here (OpenSim
//!   throws "No value specified for variable" at the first force evaluation);
//! * a malformed number (`1e`, `5e+`, `.`) is an error here (Lepton's `stringstream` silently
//!   reads it as 0);
//! * nesting deeper than [`MAX_DEPTH`] levels or trees larger than [`MAX_NODES`] nodes are
//!   refused (Lepton would recurse until the stack overflows).
//!
//! Evaluation ([`Expression::eval`]) runs a compiled postfix program on a fixed-size stack
//! array: no allocation.

use handsim_osim::ExpressionBasedCoordinateForce as OsimExpressionForce;

use crate::model::CoordinateInfo;

/// Largest nesting depth of an expression tree (after sub-expression substitution).
pub const MAX_DEPTH: usize = 500;

/// Largest number of nodes of an expression tree (after sub-expression substitution).
pub const MAX_NODES: usize = 100_000;

/// Evaluation stack slots; a tree of depth ≤ [`MAX_DEPTH`] never needs more than depth + 1.
const STACK: usize = MAX_DEPTH + 2;

/// Why an expression could not be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("expression '{expression}': {}{message}", position_text(*.position))]
pub struct ExpressionError {
    /// The expression as given.
    pub expression: String,
    /// 1-based character column in `expression` where the problem was found (0 when it
    /// concerns the whole expression, e.g. its end).
    pub position: usize,
    /// What is wrong and what was expected.
    pub message: String,
}

fn position_text(p: usize) -> String {
    if p == 0 {
        String::new()
    } else {
        format!("at column {p}: ")
    }
}

// ---------------------------------------------------------------------------------------------
// Expression trees (Lepton's ExpressionTreeNode / Operation)
// ---------------------------------------------------------------------------------------------

/// Lepton's operations; the ones with a value are the optimizer's constant forms.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    Constant(f64),
    /// A variable: index into the tree's name table (names compare by text).
    Variable(usize),
    Add,
    Subtract,
    Multiply,
    Divide,
    Power,
    Negate,
    Sqrt,
    Exp,
    Log,
    Sin,
    Cos,
    Sec,
    Csc,
    Tan,
    Cot,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Erf,
    Erfc,
    Step,
    Delta,
    Square,
    Cube,
    Reciprocal,
    AddConstant(f64),
    MultiplyConstant(f64),
    PowerConstant(f64),
    Min,
    Max,
    Abs,
}

impl Op {
    fn arguments(self) -> usize {
        match self {
            Op::Constant(_) | Op::Variable(_) => 0,
            Op::Add | Op::Subtract | Op::Multiply | Op::Divide | Op::Power | Op::Min | Op::Max => 2,
            _ => 1,
        }
    }

    /// Lepton's `isSymmetric` (only `+` and `*`): equality ignores the argument order.
    fn symmetric(self) -> bool {
        matches!(self, Op::Add | Op::Multiply)
    }

    /// Lepton's `Operation::operator!=` negated: same kind, and equal value for the valued
    /// kinds (so a NaN constant never equals anything).
    fn same(self, other: Op, names: &[String]) -> bool {
        match (self, other) {
            (Op::Constant(a), Op::Constant(b))
            | (Op::AddConstant(a), Op::AddConstant(b))
            | (Op::MultiplyConstant(a), Op::MultiplyConstant(b))
            | (Op::PowerConstant(a), Op::PowerConstant(b)) => a == b,
            (Op::Variable(a), Op::Variable(b)) => names[a] == names[b],
            (a, b) => std::mem::discriminant(&a) == std::mem::discriminant(&b),
        }
    }

    fn function(name: &str) -> Option<Op> {
        Some(match name {
            "sqrt" => Op::Sqrt,
            "exp" => Op::Exp,
            "log" => Op::Log,
            "sin" => Op::Sin,
            "cos" => Op::Cos,
            "sec" => Op::Sec,
            "csc" => Op::Csc,
            "tan" => Op::Tan,
            "cot" => Op::Cot,
            "asin" => Op::Asin,
            "acos" => Op::Acos,
            "atan" => Op::Atan,
            "sinh" => Op::Sinh,
            "cosh" => Op::Cosh,
            "tanh" => Op::Tanh,
            "erf" => Op::Erf,
            "erfc" => Op::Erfc,
            "step" => Op::Step,
            "delta" => Op::Delta,
            "square" => Op::Square,
            "cube" => Op::Cube,
            "recip" => Op::Reciprocal,
            "min" => Op::Min,
            "max" => Op::Max,
            "abs" => Op::Abs,
            _ => return None,
        })
    }
}

extern "C" {
    // C99 libm, the functions Lepton calls (Rust's std has no erf).
    fn erf(x: f64) -> f64;
    fn erfc(x: f64) -> f64;
}

/// C++ `std::min(a, b)`: `b < a ? b : a`.
fn cpp_min(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

/// C++ `std::max(a, b)`: `a < b ? b : a`.
fn cpp_max(a: f64, b: f64) -> f64 {
    if a < b {
        b
    } else {
        a
    }
}

/// Lepton's `PowerConstant`: repeated squaring for integer exponents, `pow` otherwise.
fn power_constant(x: f64, exponent: f64) -> f64 {
    // Lepton tests `(int)value == value`; exponents beyond ±2^31 take `pow` (as the C++ cast
    // of such values never compares equal, except −2^31 where Lepton's loop never ends).
    if exponent.abs() < 2_147_483_647.0 && (exponent as i64) as f64 == exponent {
        let mut e = exponent as i64;
        let mut base = x;
        if e < 0 {
            e = -e;
            base = 1.0 / base;
        }
        let mut result = 1.0;
        while e != 0 {
            if e & 1 == 1 {
                result *= base;
            }
            base *= base;
            e >>= 1;
        }
        result
    } else {
        x.powf(exponent)
    }
}

/// One operation applied to its arguments `a` (first) and `b` (second, binary only).
fn apply(op: Op, a: f64, b: f64) -> f64 {
    match op {
        Op::Constant(v) => v,
        Op::Variable(_) => f64::NAN,
        Op::Add => a + b,
        Op::Subtract => a - b,
        Op::Multiply => a * b,
        Op::Divide => a / b,
        Op::Power => a.powf(b),
        Op::Negate => -a,
        Op::Sqrt => a.sqrt(),
        Op::Exp => a.exp(),
        Op::Log => a.ln(),
        Op::Sin => a.sin(),
        Op::Cos => a.cos(),
        Op::Sec => 1.0 / a.cos(),
        Op::Csc => 1.0 / a.sin(),
        Op::Tan => a.tan(),
        Op::Cot => 1.0 / a.tan(),
        Op::Asin => a.asin(),
        Op::Acos => a.acos(),
        Op::Atan => a.atan(),
        Op::Sinh => a.sinh(),
        Op::Cosh => a.cosh(),
        Op::Tanh => a.tanh(),
        // SAFETY: plain C99 libm functions of one double, no pointers, no global state.
        Op::Erf => unsafe { erf(a) },
        // SAFETY: as above.
        Op::Erfc => unsafe { erfc(a) },
        Op::Step => {
            if a >= 0.0 {
                1.0
            } else {
                0.0
            }
        }
        Op::Delta => {
            if a == 0.0 {
                1.0
            } else {
                0.0
            }
        }
        Op::Square => a * a,
        Op::Cube => a * a * a,
        Op::Reciprocal => 1.0 / a,
        Op::AddConstant(v) => a + v,
        Op::MultiplyConstant(v) => a * v,
        Op::PowerConstant(v) => power_constant(a, v),
        Op::Min => cpp_min(a, b),
        Op::Max => cpp_max(a, b),
        Op::Abs => a.abs(),
    }
}

/// A tree node. `depth`/`size` are kept so deep or huge trees are refused before any
/// recursion could overflow the stack.
#[derive(Clone, Debug)]
struct Node {
    op: Op,
    children: Vec<Node>,
    depth: usize,
    size: usize,
    /// Byte offset in the whitespace-free text (for messages about variables).
    at: usize,
}

impl Node {
    fn leaf(op: Op, at: usize) -> Node {
        Node {
            op,
            children: Vec::new(),
            depth: 1,
            size: 1,
            at,
        }
    }

    fn new(op: Op, children: Vec<Node>, at: usize) -> Node {
        let depth = 1 + children.iter().map(|c| c.depth).max().unwrap_or(0);
        let size = 1 + children.iter().map(|c| c.size).sum::<usize>();
        Node {
            op,
            children,
            depth,
            size,
            at,
        }
    }

    fn un(op: Op, a: Node) -> Node {
        let at = a.at;
        Node::new(op, vec![a], at)
    }

    fn bin(op: Op, a: Node, b: Node) -> Node {
        let at = a.at;
        Node::new(op, vec![a, b], at)
    }

    fn constant(v: f64) -> Node {
        Node::leaf(Op::Constant(v), 0)
    }

    /// Lepton's `getConstantValue`: the value of a constant node, NaN otherwise.
    fn constant_value(&self) -> f64 {
        match self.op {
            Op::Constant(v) => v,
            _ => f64::NAN,
        }
    }

    fn is(&self, op: Op) -> bool {
        std::mem::discriminant(&self.op) == std::mem::discriminant(&op)
    }

    fn value_of(&self) -> f64 {
        match self.op {
            Op::MultiplyConstant(v) => v,
            _ => f64::NAN,
        }
    }

    fn child(&self, i: usize) -> Node {
        self.children[i].clone()
    }

    /// Lepton's `ExpressionTreeNode::operator==`.
    fn equals(&self, other: &Node, names: &[String]) -> bool {
        if !other.op.same(self.op, names) {
            return false;
        }
        if self.op.symmetric() && self.children.len() == 2 {
            let (a, b) = (&self.children, &other.children);
            return (a[0].equals(&b[0], names) && a[1].equals(&b[1], names))
                || (a[0].equals(&b[1], names) && a[1].equals(&b[0], names));
        }
        self.children
            .iter()
            .zip(&other.children)
            .all(|(a, b)| a.equals(b, names))
    }

    /// Tree evaluation of a variable-free tree (Lepton's constant folding).
    fn evaluate_constant(&self) -> f64 {
        let a = self.children.first().map_or(0.0, Node::evaluate_constant);
        let b = self.children.get(1).map_or(0.0, Node::evaluate_constant);
        apply(self.op, a, b)
    }
}

/// Lepton's `precalculateConstantSubexpressions`.
fn fold_constants(node: &Node) -> Node {
    let children: Vec<Node> = node.children.iter().map(fold_constants).collect();
    let result = Node::new(node.op, children, node.at);
    if matches!(node.op, Op::Variable(_)) {
        return result;
    }
    if result.children.iter().any(|c| !c.is(Op::Constant(0.0))) {
        return result;
    }
    Node::constant(result.evaluate_constant())
}

/// One pass of Lepton's `substituteSimplerExpression` (children first, then at most one rule
/// at this node).
fn simplify(node: &Node, names: &[String]) -> Node {
    let c: Vec<Node> = node.children.iter().map(|n| simplify(n, names)).collect();
    let neg = Op::Negate;
    let mulc = Op::MultiplyConstant(0.0);
    let konst = Op::Constant(0.0);
    let recip = Op::Reciprocal;
    match node.op {
        Op::Add => {
            let (first, second) = (c[0].constant_value(), c[1].constant_value());
            if first == 0.0 {
                return c[1].clone();
            }
            if second == 0.0 {
                return c[0].clone();
            }
            if !first.is_nan() {
                return Node::un(Op::AddConstant(first), c[1].clone());
            }
            if !second.is_nan() {
                return Node::un(Op::AddConstant(second), c[0].clone());
            }
            if c[1].is(neg) {
                return Node::bin(Op::Subtract, c[0].clone(), c[1].child(0));
            }
            if c[0].is(neg) {
                return Node::bin(Op::Subtract, c[1].clone(), c[0].child(0));
            }
        }
        Op::Subtract => {
            if c[0].equals(&c[1], names) {
                return Node::constant(0.0);
            }
            let first = c[0].constant_value();
            if first == 0.0 {
                return Node::un(Op::Negate, c[1].clone());
            }
            let second = c[1].constant_value();
            if second == 0.0 {
                return c[0].clone();
            }
            if !second.is_nan() {
                return Node::un(Op::AddConstant(-second), c[0].clone());
            }
            if c[1].is(neg) {
                return Node::bin(Op::Add, c[0].clone(), c[1].child(0));
            }
        }
        Op::Multiply => {
            let (first, second) = (c[0].constant_value(), c[1].constant_value());
            if first == 0.0 || second == 0.0 {
                return Node::constant(0.0);
            }
            if first == 1.0 {
                return c[1].clone();
            }
            if second == 1.0 {
                return c[0].clone();
            }
            if c[0].is(konst) {
                if c[1].is(mulc) {
                    return Node::un(Op::MultiplyConstant(first * c[1].value_of()), c[1].child(0));
                }
                return Node::un(Op::MultiplyConstant(first), c[1].clone());
            }
            if c[1].is(konst) {
                if c[0].is(mulc) {
                    return Node::un(
                        Op::MultiplyConstant(second * c[0].value_of()),
                        c[0].child(0),
                    );
                }
                return Node::un(Op::MultiplyConstant(second), c[0].clone());
            }
            if c[0].is(neg) && c[1].is(neg) {
                return Node::bin(Op::Multiply, c[0].child(0), c[1].child(0));
            }
            if c[0].is(neg) && c[1].is(mulc) {
                return Node::bin(
                    Op::Multiply,
                    c[0].child(0),
                    Node::un(Op::MultiplyConstant(-c[1].value_of()), c[1].child(0)),
                );
            }
            if c[1].is(neg) && c[0].is(mulc) {
                return Node::bin(
                    Op::Multiply,
                    Node::un(Op::MultiplyConstant(-c[0].value_of()), c[0].child(0)),
                    c[1].child(0),
                );
            }
            if c[0].is(neg) {
                return Node::un(
                    Op::Negate,
                    Node::bin(Op::Multiply, c[0].child(0), c[1].clone()),
                );
            }
            if c[1].is(neg) {
                return Node::un(
                    Op::Negate,
                    Node::bin(Op::Multiply, c[0].clone(), c[1].child(0)),
                );
            }
            if c[1].is(recip) {
                return Node::bin(Op::Divide, c[0].clone(), c[1].child(0));
            }
            if c[0].is(recip) {
                return Node::bin(Op::Divide, c[1].clone(), c[0].child(0));
            }
            if c[0].equals(&c[1], names) {
                return Node::un(Op::Square, c[0].clone());
            }
            if c[0].is(Op::Square) && c[0].children[0].equals(&c[1], names) {
                return Node::un(Op::Cube, c[1].clone());
            }
            if c[1].is(Op::Square) && c[1].children[0].equals(&c[0], names) {
                return Node::un(Op::Cube, c[0].clone());
            }
        }
        Op::Divide => {
            if c[0].equals(&c[1], names) {
                return Node::constant(1.0);
            }
            let numerator = c[0].constant_value();
            if numerator == 0.0 {
                return Node::constant(0.0);
            }
            if numerator == 1.0 {
                return Node::un(Op::Reciprocal, c[1].clone());
            }
            let denominator = c[1].constant_value();
            if denominator == 1.0 {
                return c[0].clone();
            }
            if c[1].is(konst) {
                if c[0].is(mulc) {
                    return Node::un(
                        Op::MultiplyConstant(c[0].value_of() / denominator),
                        c[0].child(0),
                    );
                }
                return Node::un(Op::MultiplyConstant(1.0 / denominator), c[0].clone());
            }
            if c[0].is(neg) && c[1].is(neg) {
                return Node::bin(Op::Divide, c[0].child(0), c[1].child(0));
            }
            if c[1].is(neg) && c[0].is(mulc) {
                return Node::bin(
                    Op::Divide,
                    Node::un(Op::MultiplyConstant(-c[0].value_of()), c[0].child(0)),
                    c[1].child(0),
                );
            }
            if c[0].is(neg) {
                return Node::un(
                    Op::Negate,
                    Node::bin(Op::Divide, c[0].child(0), c[1].clone()),
                );
            }
            if c[1].is(neg) {
                return Node::un(
                    Op::Negate,
                    Node::bin(Op::Divide, c[0].clone(), c[1].child(0)),
                );
            }
            if c[1].is(recip) {
                return Node::bin(Op::Multiply, c[0].clone(), c[1].child(0));
            }
        }
        Op::Power => {
            let base = c[0].constant_value();
            if base == 0.0 {
                return Node::constant(0.0);
            }
            if base == 1.0 {
                return Node::constant(1.0);
            }
            let exponent = c[1].constant_value();
            if exponent == 0.0 {
                return Node::constant(1.0);
            }
            if exponent == 1.0 {
                return c[0].clone();
            }
            if exponent == -1.0 {
                return Node::un(Op::Reciprocal, c[0].clone());
            }
            if exponent == 2.0 {
                return Node::un(Op::Square, c[0].clone());
            }
            if exponent == 3.0 {
                return Node::un(Op::Cube, c[0].clone());
            }
            if exponent == 0.5 {
                return Node::un(Op::Sqrt, c[0].clone());
            }
            if !exponent.is_nan() {
                return Node::un(Op::PowerConstant(exponent), c[0].clone());
            }
        }
        Op::Negate => {
            if c[0].is(mulc) {
                return Node::un(Op::MultiplyConstant(-c[0].value_of()), c[0].child(0));
            }
            if c[0].is(konst) {
                return Node::constant(-c[0].constant_value());
            }
            if c[0].is(neg) {
                return c[0].child(0);
            }
        }
        Op::MultiplyConstant(v) => {
            if c[0].is(mulc) {
                return Node::un(Op::MultiplyConstant(v * c[0].value_of()), c[0].child(0));
            }
            if c[0].is(konst) {
                return Node::constant(v * c[0].constant_value());
            }
            if c[0].is(neg) {
                return Node::un(Op::MultiplyConstant(-v), c[0].child(0));
            }
        }
        _ => {}
    }
    Node::new(node.op, c, node.at)
}

// ---------------------------------------------------------------------------------------------
// Tokens and parser (Lepton's Parser)
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Number,
    Operator,
    Variable,
    Function,
    LeftParen,
    RightParen,
    Comma,
}

#[derive(Clone, Copy, Debug)]
struct Token<'a> {
    kind: Kind,
    /// Text (for a function: the name without the `(`).
    text: &'a str,
    /// Byte offset in the whitespace-free text.
    at: usize,
}

const OPERATORS: &[u8] = b"+-*/^";

fn tokenize(text: &str, offset: usize) -> Vec<Token<'_>> {
    let b = text.as_bytes();
    let mut tokens = Vec::new();
    let mut pos = 0;
    while pos < b.len() {
        let c = b[pos];
        let start = pos;
        let kind = match c {
            b'(' => Kind::LeftParen,
            b')' => Kind::RightParen,
            b',' => Kind::Comma,
            _ if OPERATORS.contains(&c) => Kind::Operator,
            b'.' | b'0'..=b'9' => Kind::Number,
            _ => Kind::Variable,
        };
        let mut end = pos + 1;
        let mut name_end = end;
        match kind {
            Kind::Number => {
                let mut decimal = c == b'.';
                let mut exponent = false;
                while end < b.len() {
                    let d = b[end];
                    if d.is_ascii_digit() {
                    } else if d == b'.' && !decimal {
                        decimal = true;
                    } else if (d == b'e' || d == b'E') && !exponent {
                        exponent = true;
                        if end + 1 < b.len() && (b[end + 1] == b'-' || b[end + 1] == b'+') {
                            end += 1;
                        }
                    } else {
                        break;
                    }
                    end += 1;
                }
                name_end = end;
            }
            Kind::Variable => {
                end = pos;
                let mut function = false;
                while end < b.len() {
                    let d = b[end];
                    if d == b'(' {
                        function = true;
                        break;
                    }
                    if OPERATORS.contains(&d) || d == b',' || d == b')' {
                        break;
                    }
                    end += 1;
                }
                name_end = end;
                if function {
                    end += 1;
                    tokens.push(Token {
                        kind: Kind::Function,
                        text: &text[start..name_end],
                        at: offset + start,
                    });
                    pos = end;
                    continue;
                }
            }
            _ => {}
        }
        tokens.push(Token {
            kind,
            text: &text[start..name_end],
            at: offset + start,
        });
        pos = end;
    }
    tokens
}

/// Parser state for one (sub-)expression.
struct Parser<'a, 'd> {
    tokens: Vec<Token<'a>>,
    pos: usize,
    /// Sub-expression definitions known so far (later definitions replace earlier ones).
    defs: &'d [(String, Node)],
    names: &'d mut Vec<String>,
    /// Byte offset just past the end of this part of the text.
    end: usize,
}

/// A parse failure: byte offset in the whitespace-free text (`None` = the end) and message.
type Fail = (Option<usize>, String);

impl Parser<'_, '_> {
    fn check(&self, node: &Node) -> Result<(), Fail> {
        if node.depth > MAX_DEPTH {
            return Err((
                Some(node.at),
                format!("expression nested deeper than {MAX_DEPTH} levels"),
            ));
        }
        if node.size > MAX_NODES {
            return Err((
                Some(node.at),
                format!("expression larger than {MAX_NODES} operations"),
            ));
        }
        Ok(())
    }

    /// Lepton's `parsePrecedence`.
    fn precedence(&mut self, min: u8, level: usize) -> Result<Node, Fail> {
        if level > MAX_DEPTH {
            let at = self.tokens.get(self.pos).map_or(self.end, |t| t.at);
            return Err((
                Some(at),
                format!("expression nested deeper than {MAX_DEPTH} levels"),
            ));
        }
        let Some(&token) = self.tokens.get(self.pos) else {
            return Err((
                None,
                "unexpected end of expression: expected a number, a variable, a function \
                 call, '(' or '-'"
                    .to_string(),
            ));
        };
        let mut result = match token.kind {
            Kind::Number => {
                self.pos += 1;
                let v: f64 = token.text.parse().map_err(|_| {
                    (
                        Some(token.at),
                        format!(
                            "malformed number '{}' (digits, optional '.', optional \
                             exponent e±digits; OpenSim would silently read it as 0)",
                            token.text
                        ),
                    )
                })?;
                Node::leaf(Op::Constant(v), token.at)
            }
            Kind::Variable => {
                self.pos += 1;
                match self.defs.iter().rev().find(|(n, _)| n == token.text) {
                    Some((_, tree)) => tree.clone(),
                    None => {
                        let i = match self.names.iter().position(|n| n == token.text) {
                            Some(i) => i,
                            None => {
                                self.names.push(token.text.to_string());
                                self.names.len() - 1
                            }
                        };
                        Node::leaf(Op::Variable(i), token.at)
                    }
                }
            }
            Kind::LeftParen => {
                self.pos += 1;
                let inner = self.precedence(0, level + 1)?;
                self.expect_close("'('")?;
                inner
            }
            Kind::Function => {
                self.pos += 1;
                let mut args = Vec::new();
                loop {
                    args.push(self.precedence(0, level + 1)?);
                    match self.tokens.get(self.pos) {
                        Some(t) if t.kind == Kind::Comma => self.pos += 1,
                        _ => break,
                    }
                }
                self.expect_close(&format!("'{}('", token.text))?;
                let op = Op::function(token.text).ok_or_else(|| {
                    (
                        Some(token.at),
                        format!(
                            "unknown function '{}' (known: sqrt exp log sin cos sec csc tan \
                             cot asin acos atan sinh cosh tanh erf erfc step delta square \
                             cube recip min max abs)",
                            token.text
                        ),
                    )
                })?;
                if args.len() != op.arguments() {
                    return Err((
                        Some(token.at),
                        format!(
                            "wrong number of arguments to function '{}': {} given, {} expected",
                            token.text,
                            args.len(),
                            op.arguments()
                        ),
                    ));
                }
                Node::new(op, args, token.at)
            }
            Kind::Operator if token.text == "-" => {
                self.pos += 1;
                let operand = self.precedence(2, level + 1)?;
                Node::new(Op::Negate, vec![operand], token.at)
            }
            _ => {
                return Err((
                    Some(token.at),
                    format!(
                        "unexpected '{}': expected a number, a variable, a function call, '(' \
                         or '-'",
                        token.text
                    ),
                ))
            }
        };
        self.check(&result)?;
        while let Some(&t) = self.tokens.get(self.pos) {
            if t.kind != Kind::Operator {
                break;
            }
            let (op, prec, left) = match t.text {
                "+" => (Op::Add, 0, true),
                "-" => (Op::Subtract, 0, true),
                "*" => (Op::Multiply, 1, true),
                "/" => (Op::Divide, 1, true),
                _ => (Op::Power, 3, false),
            };
            if prec < min {
                return Ok(result);
            }
            self.pos += 1;
            let arg = self.precedence(if left { prec + 1 } else { prec }, level + 1)?;
            result = Node::new(op, vec![result, arg], t.at);
            self.check(&result)?;
        }
        Ok(result)
    }

    fn expect_close(&mut self, what: &str) -> Result<(), Fail> {
        match self.tokens.get(self.pos) {
            Some(t) if t.kind == Kind::RightParen => {
                self.pos += 1;
                Ok(())
            }
            Some(t) => Err((
                Some(t.at),
                format!(
                    "unbalanced parentheses: expected ')' to close {what}, found '{}'",
                    t.text
                ),
            )),
            None => Err((
                None,
                format!("unbalanced parentheses: expected ')' to close {what} before the end"),
            )),
        }
    }

    /// Parses the whole token list; text left over is an error.
    fn all(&mut self, what: &str) -> Result<Node, Fail> {
        let node = self.precedence(0, 0)?;
        if let Some(t) = self.tokens.get(self.pos) {
            return Err((
                Some(t.at),
                format!(
                    "unexpected text at end of {what}: '{}' (expected an operator + - * / ^, \
                     or the end)",
                    t.text
                ),
            ));
        }
        Ok(node)
    }
}

// ---------------------------------------------------------------------------------------------
// Compiled program
// ---------------------------------------------------------------------------------------------

/// A parsed, optimized and compiled Lepton expression of `q` and `qdot`. Immutable; evaluation
/// does not allocate.
#[derive(Clone, Debug, PartialEq)]
pub struct Expression {
    /// Postfix program.
    program: Vec<Instr>,
    source: String,
}

/// One postfix instruction: push a value, or apply an operation to the top of the stack.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Instr {
    Q,
    Qdot,
    Apply(Op),
}

fn compile(node: &Node, names: &[String], out: &mut Vec<Instr>) {
    for c in &node.children {
        compile(c, names, out);
    }
    out.push(match node.op {
        Op::Variable(i) if names[i] == "q" => Instr::Q,
        Op::Variable(_) => Instr::Qdot,
        op => Instr::Apply(op),
    });
}

/// The first variable other than `q`/`qdot` in the tree.
fn unknown_variable<'n>(node: &Node, names: &'n [String]) -> Option<(&'n str, usize)> {
    if let Op::Variable(i) = node.op {
        let n = names[i].as_str();
        if n != "q" && n != "qdot" {
            return Some((n, node.at));
        }
    }
    node.children
        .iter()
        .find_map(|c| unknown_variable(c, names))
}

impl Expression {
    /// Parses `text` as OpenSim 4.6 does (whitespace removed, Lepton grammar, sub-expressions,
    /// `optimize()`), and compiles it. Errors give the 1-based column in `text` and what was
    /// expected there.
    pub fn parse(text: &str) -> Result<Expression, ExpressionError> {
        // Whitespace-free text and, per byte of it, the character column in `text`.
        let mut stripped = String::with_capacity(text.len());
        let mut column = Vec::with_capacity(text.len() + 1);
        for (k, ch) in text.chars().enumerate() {
            // C `isspace` in the "C" locale: space, \t, \n, \v, \f, \r.
            if matches!(ch, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r') {
                continue;
            }
            stripped.push(ch);
            column.extend(std::iter::repeat_n(k + 1, ch.len_utf8()));
        }
        let error = |(at, message): Fail| ExpressionError {
            expression: text.to_string(),
            position: at.map_or(0, |a| column.get(a).copied().unwrap_or(0)),
            message,
        };
        let mut names: Vec<String> = Vec::new();
        let primary = parse_parts(&stripped, &mut names).map_err(error)?;
        // Lepton's optimize(): fold constants once, then rewrite to a fixed point.
        let mut tree = fold_constants(&primary);
        let mut rounds = 0;
        loop {
            let next = simplify(&tree, &names);
            if next.equals(&tree, &names) {
                break;
            }
            tree = next;
            rounds += 1;
            if rounds > 10_000 {
                return Err(error((None, "optimization does not terminate".to_string())));
            }
        }
        if let Some((name, at)) = unknown_variable(&tree, &names) {
            return Err(error((
                Some(at),
                format!(
                    "unknown variable '{name}': an ExpressionBasedCoordinateForce knows only q \
                     and qdot (a sub-expression can use only names defined after it; OpenSim \
                     would fail at the first evaluation)"
                ),
            )));
        }
        if tree.depth > MAX_DEPTH {
            return Err(error((
                None,
                format!("expression nested deeper than {MAX_DEPTH} levels"),
            )));
        }
        let mut program = Vec::with_capacity(tree.size);
        compile(&tree, &names, &mut program);
        Ok(Expression {
            program,
            source: text.to_string(),
        })
    }

    /// The text this expression was parsed from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The value at coordinate value `q` (rad or m) and speed `qdot` (rad/s or m/s).
    pub fn eval(&self, q: f64, qdot: f64) -> f64 {
        let mut stack = [0.0f64; STACK];
        let mut top = 0usize;
        for &instr in &self.program {
            let v = match instr {
                Instr::Q => q,
                Instr::Qdot => qdot,
                Instr::Apply(op) => match op.arguments() {
                    0 => apply(op, 0.0, 0.0),
                    1 => {
                        top -= 1;
                        apply(op, stack[top], 0.0)
                    }
                    _ => {
                        top -= 2;
                        apply(op, stack[top], stack[top + 1])
                    }
                },
            };
            stack[top] = v;
            top += 1;
        }
        stack[0]
    }
}

/// Splits at `;` and parses the sub-expression definitions (last first), then the primary
/// expression; returns the primary tree.
fn parse_parts(text: &str, names: &mut Vec<String>) -> Result<Node, Fail> {
    let mut parts: Vec<(usize, &str)> = Vec::new();
    let mut start = 0;
    for (i, ch) in text.char_indices() {
        if ch == ';' {
            parts.push((start, &text[start..i]));
            start = i + 1;
        }
    }
    parts.push((start, &text[start..]));
    let mut defs: Vec<(String, Node)> = Vec::new();
    for &(offset, sub) in parts[1..].iter().rev() {
        if sub.is_empty() {
            continue;
        }
        let Some(eq) = sub.find('=') else {
            return Err((
                Some(offset),
                format!("sub-expression '{sub}' does not specify a name (expected name=expr)"),
            ));
        };
        if eq == 0 {
            return Err((
                Some(offset),
                format!("sub-expression '{sub}' does not specify a name (expected name=expr)"),
            ));
        }
        let name = &sub[..eq];
        let body_at = offset + eq + 1;
        let tree = {
            let mut p = Parser {
                tokens: tokenize(&sub[eq + 1..], body_at),
                pos: 0,
                defs: &defs,
                names,
                end: offset + sub.len(),
            };
            p.all(&format!("sub-expression '{name}'"))?
        };
        defs.push((name.to_string(), tree));
    }
    let (_, primary) = parts[0];
    let mut p = Parser {
        tokens: tokenize(primary, 0),
        pos: 0,
        defs: &defs,
        names,
        end: primary.len(),
    };
    p.all("expression")
}

// ---------------------------------------------------------------------------------------------
// The force element
// ---------------------------------------------------------------------------------------------

/// An `ExpressionBasedCoordinateForce` could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("ExpressionBasedCoordinateForce '{force}': {source}")]
pub struct ExpressionForceError {
    /// The force's name.
    pub force: String,
    /// The parse error, located in the force's `expression`.
    pub source: ExpressionError,
}

/// `ExpressionBasedCoordinateForce`: generalized force `expression(q, qdot)` (N·m or N) on one
/// coordinate's mobility.
#[derive(Clone, Debug, PartialEq)]
pub struct ExpressionCoordinateForce {
    /// Index into the system's u (the mobility the force acts on).
    pub u_index: usize,
    /// Index into the system's q (the coordinate value `q`).
    pub q_index: usize,
    /// The compiled expression.
    pub expression: Expression,
}

impl ExpressionCoordinateForce {
    /// Builds the force named `name` from the typed element and its coordinate.
    pub fn new(
        name: &str,
        osim: &OsimExpressionForce,
        coordinate: &CoordinateInfo,
    ) -> Result<ExpressionCoordinateForce, ExpressionForceError> {
        let expression =
            Expression::parse(&osim.expression).map_err(|source| ExpressionForceError {
                force: name.to_string(),
                source,
            })?;
        Ok(ExpressionCoordinateForce {
            u_index: coordinate.u_index,
            q_index: coordinate.q_index,
            expression,
        })
    }

    /// The generalized force (N·m for a rotation, N for a translation) at coordinate value `q`
    /// and speed `qdot`.
    pub fn generalized_force(&self, q: f64, qdot: f64) -> f64 {
        self.expression.eval(q, qdot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(text: &str, q: f64, qdot: f64) -> f64 {
        Expression::parse(text)
            .unwrap_or_else(|e| panic!("{e}"))
            .eval(q, qdot)
    }

    fn err(text: &str) -> ExpressionError {
        Expression::parse(text).expect_err(text)
    }

    #[test]
    fn precedence_and_associativity() {
        let q = 0.7;
        assert_eq!(ev("1+2*3", q, 0.0), 7.0);
        assert_eq!(ev("2^3^2", q, 0.0), 512.0);
        assert_eq!(ev("-q^2", q, 0.0), -(q * q));
        assert_eq!(ev("-q*2", q, 0.0), -q * 2.0);
        assert_eq!(ev("2^-1", q, 0.0), 0.5);
        assert_eq!(ev("8/2/2", q, 0.0), 2.0);
        assert_eq!(ev("8-2-2", q, 0.0), 4.0);
        assert_eq!(ev("q - -q", q, 0.0), 2.0 * q);
        assert_eq!(ev("(1+2)*3", q, 0.0), 9.0);
    }

    #[test]
    fn whitespace_is_removed_first() {
        // OpenSim strips whitespace before parsing: "q dot" is the variable qdot.
        assert_eq!(ev("q dot * 2", 1.0, 3.0), 6.0);
        assert_eq!(ev(" 1 2 ", 0.0, 0.0), 12.0);
    }

    #[test]
    fn functions() {
        let x = 0.3;
        assert_eq!(ev("sqrt(q)", x, 0.0), x.sqrt());
        assert_eq!(ev("sec(q)", x, 0.0), 1.0 / x.cos());
        assert_eq!(ev("step(q)", 0.0, 0.0), 1.0);
        assert_eq!(ev("step(q)", -1e-300, 0.0), 0.0);
        assert_eq!(ev("delta(q)", 0.0, 0.0), 1.0);
        assert_eq!(ev("delta(q)", 1e-300, 0.0), 0.0);
        assert_eq!(ev("min(q, qdot)", 1.0, 2.0), 1.0);
        assert_eq!(ev("max(q, qdot)", 1.0, 2.0), 2.0);
        assert_eq!(ev("abs(-q)", x, 0.0), x);
        assert_eq!(ev("cube(q)", 2.0, 0.0), 8.0);
        assert_eq!(ev("recip(q)", 4.0, 0.0), 0.25);
        assert!((ev("erf(q)", 0.5, 0.0) - 0.520_499_877_813_046_5).abs() < 1e-15);
        assert!((ev("erfc(q)", 0.5, 0.0) - 0.479_500_122_186_953_5).abs() < 1e-15);
        // C++ std::min/max with NaN: the first argument unless the comparison holds.
        assert!(ev("min(q, qdot)", f64::NAN, 1.0).is_nan());
        assert_eq!(ev("min(qdot, q)", f64::NAN, 1.0), 1.0);
    }

    #[test]
    fn sub_expressions_use_later_definitions() {
        assert_eq!(ev("2*a; a=b+1; b=q", 3.0, 0.0), 8.0);
        assert_eq!(ev("a;;a=q", 3.0, 0.0), 3.0);
        let e = err("a; b=q; a=b");
        assert!(e.message.contains("unknown variable 'b'"), "{e}");
    }

    #[test]
    fn optimizer_rewrites_like_lepton() {
        // x/3 becomes x*(1/3): differs from a plain division in the last bit for some x.
        let q = 0.1;
        assert_eq!(ev("q/3", q, 0.0), q * (1.0 / 3.0));
        // 0*x folds to 0 even when x is infinite; x-x is 0 too.
        assert_eq!(ev("0*exp(q)", 1000.0, 0.0), 0.0);
        assert_eq!(ev("exp(q)-exp(q)", 1000.0, 0.0), 0.0);
        // Integer constant powers by repeated squaring.
        assert_eq!(ev("q^5", 1.1, 0.0), power_constant(1.1, 5.0));
        assert_eq!(ev("q^-4", 1.1, 0.0), power_constant(1.1, -4.0));
        // Unknown variables that the optimizer removes are fine (as in OpenSim).
        assert_eq!(ev("0*x + q", 2.0, 0.0), 2.0);
    }

    #[test]
    fn errors_are_located() {
        let e = err("q +");
        assert_eq!(e.position, 0);
        assert!(e.message.contains("unexpected end"), "{e}");
        let e = err("q*(2+q");
        assert!(e.message.contains("unbalanced"), "{e}");
        let e = err("foo(q)");
        assert_eq!(e.position, 1);
        assert!(e.message.contains("unknown function 'foo'"), "{e}");
        let e = err("1 + min(q)");
        assert_eq!(e.position, 5);
        assert!(e.message.contains("wrong number of arguments"), "{e}");
        let e = err("2(q)");
        assert_eq!(e.position, 2);
        assert!(e.message.contains("unexpected text at end"), "{e}");
        let e = err("+q");
        assert_eq!(e.position, 1);
        let e = err("q * x");
        assert_eq!(e.position, 5);
        assert!(e.message.contains("unknown variable 'x'"), "{e}");
        let e = err("q*1e");
        assert_eq!(e.position, 3);
        assert!(e.message.contains("malformed number"), "{e}");
        let e = err("q;=q");
        assert!(e.message.contains("does not specify a name"), "{e}");
        let e = err("");
        assert!(e.message.contains("unexpected end"), "{e}");
        let deep = format!("{}q{}", "(".repeat(1000), ")".repeat(1000));
        assert!(err(&deep).message.contains("nested deeper"));
        let long = vec!["q"; 5000].join("+");
        assert!(err(&long).message.contains("nested deeper"));
        let text = format!("{e}");
        assert!(text.contains("expression '") && text.contains("unexpected end"));
    }

    #[test]
    fn no_allocation_types_are_send_sync() {
        fn send_sync<T: Send + Sync>() {}
        send_sync::<Expression>();
        send_sync::<ExpressionCoordinateForce>();
    }
}
