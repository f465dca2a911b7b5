//! Parameter checks shared by the laws' `validate()`: one wording for every law, and errors that
//! name the field.

use std::fmt;

/// A parameter a law rejects: the field, as a dotted path relative to the law's table (e.g.
/// `k2_max`, or `tangential.mu_dynamic` from a [`crate::contact::LawSpec`]), and what was
/// expected.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub field: String,
    pub message: String,
}

impl ParamError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        ParamError {
            field: field.into(),
            message: message.into(),
        }
    }

    /// The same error with its field inside the table `prefix`.
    pub fn within(self, prefix: &str) -> Self {
        ParamError {
            field: format!("{prefix}.{}", self.field),
            message: self.message,
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "field `{}`: {}", self.field, self.message)
    }
}

impl std::error::Error for ParamError {}

/// `value` > 0 and finite, else "expected a positive {what}, got {value}".
pub fn positive(field: &str, value: f64, what: &str) -> Result<(), ParamError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format!("expected a positive {what}, got {value}"),
        ))
    }
}

/// `value` ≥ 0 and finite, else "expected a non-negative {what}, got {value}".
pub fn non_negative(field: &str, value: f64, what: &str) -> Result<(), ParamError> {
    if value >= 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format!("expected a non-negative {what}, got {value}"),
        ))
    }
}

/// A restitution coefficient in (0, 1], when one is given.
pub fn restitution(field: &str, value: Option<f64>) -> Result<(), ParamError> {
    match value {
        Some(e) if !(e > 0.0 && e <= 1.0) => Err(ParamError::new(
            field,
            format!("expected a restitution in (0, 1], got {e}"),
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_reject_nan_and_name_the_field() {
        assert!(positive("k", 1.0, "stiffness in N/m").is_ok());
        let e = positive("k", f64::NAN, "stiffness in N/m").unwrap_err();
        assert_eq!(
            e.to_string(),
            "field `k`: expected a positive stiffness in N/m, got NaN"
        );
        assert!(non_negative("g", 0.0, "damping").is_ok());
        assert!(non_negative("g", -1e-9, "damping").is_err());
        assert!(restitution("e", Some(1.0)).is_ok());
        assert!(restitution("e", Some(0.0)).is_err());
        assert_eq!(
            ParamError::new("mu", "x").within("rolling").field,
            "rolling.mu"
        );
    }
}
