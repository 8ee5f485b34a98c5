//! [`Constraint`]: a differentiable function with its right-hand side, `f(q) ⊖ rhs = 0`.
//!
//! Conventions: the right-hand side has the function's `value_size` coordinates. A
//! *parametric* constraint (a foliation parameter: a complement, a locked joint, the feet of
//! a balancing robot) gets its right-hand side from a configuration with
//! [`super::ConstraintSet::set_rhs_from_configuration`]; the others keep theirs (zero, or
//! the identity, unless set explicitly).

use std::sync::Arc;

use super::{ConstraintError, DifferentiableFunction};

/// A function, its right-hand side and whether that is taken from configurations.
#[derive(Clone, Debug)]
pub struct Constraint {
    function: Arc<dyn DifferentiableFunction>,
    rhs: Vec<f64>,
    parametric: bool,
}

impl Constraint {
    /// `f(q) ⊖ default_rhs = 0`, with a fixed right-hand side.
    pub fn new(function: Arc<dyn DifferentiableFunction>) -> Constraint {
        let mut rhs = vec![0.0; function.value_size()];
        function.default_rhs(&mut rhs);
        Constraint {
            function,
            rhs,
            parametric: false,
        }
    }

    /// A parametric constraint: its right-hand side is taken from configurations.
    pub fn parametric(function: Arc<dyn DifferentiableFunction>) -> Constraint {
        Constraint {
            parametric: true,
            ..Constraint::new(function)
        }
    }

    /// The function.
    pub fn function(&self) -> &Arc<dyn DifferentiableFunction> {
        &self.function
    }

    /// Its name (the function's).
    pub fn name(&self) -> &str {
        self.function.name()
    }

    /// The right-hand side (`value_size` numbers).
    pub fn rhs(&self) -> &[f64] {
        &self.rhs
    }

    /// Whether the right-hand side is taken from configurations.
    pub fn is_parametric(&self) -> bool {
        self.parametric
    }

    /// Sets the right-hand side (`value_size` numbers).
    pub fn set_rhs(&mut self, rhs: &[f64]) -> Result<(), ConstraintError> {
        if rhs.len() != self.rhs.len() {
            return Err(ConstraintError::DimensionMismatch {
                what: "right-hand side",
                expected: self.rhs.len(),
                found: rhs.len(),
            });
        }
        self.rhs.copy_from_slice(rhs);
        Ok(())
    }

    pub(crate) fn rhs_mut(&mut self) -> &mut [f64] {
        &mut self.rhs
    }
}
