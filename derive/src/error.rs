//! The derivation's error: an algebra error, or a structural property the
//! reduction relies on that was proven false.

use core::fmt;

use crate::algebra::AlgebraError;

/// A failure of the derivation: an algebra error, or a structural property the
/// reduction relies on that does not hold.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DeriveError {
    /// An error of the algebra layer.
    Algebra(AlgebraError),
    /// A property that was proven false.
    PropertyFails(String),
}

impl fmt::Display for DeriveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DeriveError::Algebra(e) => write!(f, "{e}"),
            DeriveError::PropertyFails(s) => write!(f, "derivation check failed: {s}"),
        }
    }
}

impl std::error::Error for DeriveError {}

impl From<AlgebraError> for DeriveError {
    fn from(e: AlgebraError) -> Self {
        DeriveError::Algebra(e)
    }
}

/// `Ok` if `condition` holds, else the failure of the property `what`.
pub(crate) fn require(condition: bool, what: &str) -> Result<(), DeriveError> {
    if condition {
        Ok(())
    } else {
        Err(DeriveError::PropertyFails(what.to_string()))
    }
}
