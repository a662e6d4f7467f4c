//! OpenSim's functions ([`handsim_functions::Function`]) as Simbody callback functions
//! ([`crate::simbody::AxisFunction`]): CustomJoint axes, coupler functions, prescribed motions.

use handsim_functions::Function;

use crate::simbody::AxisFunction;

/// An OpenSim function evaluated by Simbody.
///
/// The typed model's functions take one argument (except `Constant`, which takes none), as in
/// OpenSim. Simbody may hand a function more arguments than it reads (a CustomJoint axis lists
/// several coordinates for a one-argument function, or a Constant gets its axis' coordinate);
/// derivatives with respect to an argument the function does not read are 0, as OpenSim's
/// functions answer them.
#[derive(Clone, Debug)]
pub struct OpenSimFunction(pub Function);

impl AxisFunction for OpenSimFunction {
    fn value(&self, x: &[f64]) -> f64 {
        self.0.value(x)
    }

    fn derivative(&self, components: &[usize], x: &[f64]) -> f64 {
        let args = self.0.arg_count().max(1);
        if components.iter().any(|&c| c >= args) {
            return 0.0;
        }
        self.0.derivative(x, components)
    }

    fn max_derivative_order(&self) -> usize {
        self.0.max_derivative_order()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_pass_through_and_foreign_arguments_are_zero() {
        let f = OpenSimFunction(Function::polynomial(vec![2.0, 0.0, 1.0]).unwrap()); // 2x²+1
        assert_eq!(f.value(&[3.0]), 19.0);
        assert_eq!(f.derivative(&[0], &[3.0]), 12.0);
        assert_eq!(f.derivative(&[0, 0], &[3.0]), 4.0);
        assert_eq!(f.derivative(&[1], &[3.0, 5.0]), 0.0);
        let c = OpenSimFunction(Function::constant(0.25));
        assert_eq!(c.value(&[1.0]), 0.25);
        assert_eq!(c.derivative(&[0], &[1.0]), 0.0);
    }
}
