//! Reading OpenSim `Function` elements into [`handsim_functions::Function`].

use handsim_functions::{Function, FunctionError};

use crate::error::ErrorKind;
use crate::node::{Node, Res};

/// Function element tags the reader understands (renamed types included).
pub(crate) const FUNCTION_TYPES: &[&str] = &[
    "Constant",
    "LinearFunction",
    "PolynomialFunction",
    "MultiplierFunction",
    "PiecewiseLinearFunction",
    "PiecewiseConstantFunction",
    "SimmSpline",
    "NaturalCubicSpline",
    "natCubicSpline",
    "GCVSpline",
    "Sine",
    "StepFunction",
];

/// Function types OpenSim has that this reader does not (reported as unsupported, not ignored).
const OTHER_OPENSIM_FUNCTIONS: &[&str] = &[
    "SineFunction",
    "PiecewiseLinearFunctionXY",
    "ExpressionBasedFunction",
    "MultivariatePolynomialFunction",
    "FunctionAdapter",
    "PolynomialFunctionXY",
];

/// Whether `tag` names a function type (one we read, or one OpenSim has).
pub(crate) fn is_function_tag(tag: &str) -> bool {
    FUNCTION_TYPES.contains(&tag) || OTHER_OPENSIM_FUNCTIONS.contains(&tag)
}

fn supported_list() -> String {
    "Constant, LinearFunction, PolynomialFunction, MultiplierFunction, PiecewiseLinearFunction, \
     PiecewiseConstantFunction, SimmSpline (also NaturalCubicSpline, natCubicSpline), GCVSpline, Sine, \
     StepFunction"
        .to_string()
}

/// The `x` and `y` lists of a tabulated function.
fn xy(node: &Node) -> Res<(Vec<f64>, Vec<f64>)> {
    Ok((node.f64_list("x")?, node.f64_list("y")?))
}

/// Locates a function-construction error at the function element.
fn located(node: &Node, r: Result<Function, FunctionError>) -> Res<Function> {
    r.map_err(|e| {
        let kind = match e {
            FunctionError::LengthMismatch { .. } => ErrorKind::VectorLength,
            _ => ErrorKind::InvalidValue,
        };
        node.err(kind, format!("invalid {}: {e}", node.tag()))
    })
}

/// Reads a function element (`node` is the `<SimmSpline>` etc. itself).
pub(crate) fn read_function(node: &Node) -> Res<Function> {
    match node.tag() {
        "Constant" => Ok(Function::constant(node.f64_or("value", 0.0)?)),
        "LinearFunction" => {
            let c = node.vec_or("coefficients", [1.0, 0.0])?;
            Ok(Function::linear(c[0], c[1]))
        }
        "PolynomialFunction" => {
            let c = match node.child("coefficients").filter(|c| !c.text().is_empty()) {
                Some(c) => c.as_f64_list()?,
                None => vec![1.0],
            };
            located(node, Function::polynomial(c))
        }
        "MultiplierFunction" => {
            let inner = function_prop(node, "function")?.ok_or_else(|| {
                node.err(
                    ErrorKind::MissingProperty,
                    "a MultiplierFunction needs a function to multiply",
                )
            })?;
            Ok(Function::multiplier(inner, node.f64_or("scale", 1.0)?))
        }
        "PiecewiseLinearFunction" => {
            let (x, y) = xy(node)?;
            located(node, Function::piecewise_linear(x, y))
        }
        "PiecewiseConstantFunction" => {
            let (x, y) = xy(node)?;
            located(node, Function::piecewise_constant(x, y))
        }
        "SimmSpline" | "NaturalCubicSpline" | "natCubicSpline" => {
            let (x, y) = xy(node)?;
            located(node, Function::simm_spline(x, y))
        }
        "GCVSpline" => {
            let half_order = match node.child("half_order").filter(|c| !c.text().is_empty()) {
                Some(c) => c.as_i64()?,
                None => 0,
            };
            let Ok(half_order) = usize::try_from(half_order) else {
                return Err(node.err(
                    ErrorKind::InvalidValue,
                    format!("half_order must be ≥ 1, found {half_order}"),
                ));
            };
            let (x, y) = xy(node)?;
            located(
                node,
                Function::gcv_spline(half_order, node.f64_or("error_variance", 0.0)?, x, y),
            )
        }
        "Sine" => located(
            node,
            Function::sine(
                node.f64_or("amplitude", 1.0)?,
                node.f64_or("omega", 1.0)?,
                node.f64_or("phase", 0.0)?,
                node.f64_or("offset", 0.0)?,
            ),
        ),
        "StepFunction" => located(
            node,
            Function::step(
                node.f64_or("transition_start_time", 0.99)?,
                node.f64_or("transition_end_time", 1.01)?,
                node.f64_or("start_value", 0.0)?,
                node.f64_or("end_value", 1.0)?,
            ),
        ),
        other => Err(node.err(
            ErrorKind::Unsupported,
            format!(
                "function type {other} is not supported; supported: {}",
                supported_list()
            ),
        )),
    }
}

/// Reads the function property `prop` of an object with several function properties: the
/// wrapper `<prop><Type>…</Type></prop>` (files before 4.0) or `<Type name="prop">`, never an
/// unnamed function child (which would be ambiguous). `Ok(None)` when absent or empty.
pub(crate) fn named_function_prop(owner: &Node, prop: &str) -> Res<Option<Function>> {
    if owner.child(prop).is_some() {
        return function_prop(owner, prop);
    }
    let named = owner
        .children()
        .find(|c| is_function_tag(c.tag()) && c.name() == prop);
    match named {
        Some(f) => {
            f.mark();
            read_function(&f).map(Some)
        }
        None => Ok(None),
    }
}

/// Reads the one-object function property `prop` of `owner`, trying OpenSim's three forms in
/// order: wrapper `<prop><Type>…</Type></prop>`, `<Type name="prop">`, then the first unnamed
/// function child. `Ok(None)` when the property is absent or its wrapper is empty.
pub(crate) fn function_prop(owner: &Node, prop: &str) -> Res<Option<Function>> {
    if let Some(w) = owner.child(prop) {
        let inner: Vec<Node> = w.children().collect();
        return match inner.first() {
            None => Ok(None),
            Some(f) if is_function_tag(f.tag()) => read_function(f).map(Some),
            Some(f) => Err(f.err(
                ErrorKind::Unsupported,
                format!(
                    "<{}> is not a function type; {prop} expects one of: {}",
                    f.tag(),
                    supported_list()
                ),
            )),
        };
    }
    let named = owner
        .children()
        .find(|c| is_function_tag(c.tag()) && c.name() == prop);
    if let Some(f) = named {
        f.mark();
        return read_function(&f).map(Some);
    }
    let unnamed = owner
        .children()
        .find(|c| is_function_tag(c.tag()) && c.el.attr("name").is_none());
    match unnamed {
        Some(f) => {
            f.mark();
            read_function(&f).map(Some)
        }
        None => Ok(None),
    }
}
