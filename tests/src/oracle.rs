//! Shared pieces of the oracle comparisons: the values of the model's
//! variables at a point, Symbolica's evaluation of an expression there, and
//! the running worst relative difference.

use std::collections::BTreeMap;

use nalgebra::SMatrix;
use wip_derive::variables::{parameters, Argument, Var, STATE};
use wip_derive::Expr;
use wip_dynamics::general::Params as GeneralParams;
use wip_dynamics::State;

/// The values of the model's variables at general parameters (the paper
/// model's are `GeneralParams::from(p)`), a state and extra symbols.
pub fn values(p: &GeneralParams, x: &State, extra: &[(Var, f64)]) -> BTreeMap<Argument, f64> {
    let mut values = BTreeMap::new();
    // The parameters by their variables, matched to the emitted fields through
    // the derivation's description.
    for (field, value) in p.fields() {
        let variable = parameters()
            .find(|(d, _)| d.field == field)
            .map(|(_, variable)| variable)
            .unwrap_or_else(|| panic!("the field `{field}` is not a parameter of the description"));
        values.insert(Argument::Var(variable), value);
    }
    for (argument, value) in STATE.iter().zip(x.iter()) {
        values.insert(*argument, *value);
    }
    for (variable, value) in extra {
        values.insert(Argument::Var(*variable), *value);
    }
    values
}

/// Symbolica's evaluation of an exact expression at the values.
pub fn evaluate(e: &Expr, values: &BTreeMap<Argument, f64>) -> f64 {
    e.evaluate(values)
        .unwrap_or_else(|error| panic!("cannot evaluate: {error}"))
}

/// The largest relative difference seen, and where.
pub struct WorstCase {
    /// The largest relative difference so far.
    pub relative: f64,
    /// Where it was, with both values.
    pub what: String,
}

impl Default for WorstCase {
    fn default() -> WorstCase {
        WorstCase::new()
    }
}

impl WorstCase {
    /// No comparison yet.
    pub fn new() -> WorstCase {
        WorstCase {
            relative: 0.0,
            what: String::new(),
        }
    }

    /// Compares relative to the larger magnitude of the pair.
    pub fn compare(&mut self, what: &str, value: f64, reference: f64) {
        self.compare_with_floor(what, value, reference, f64::MIN_POSITIVE);
    }

    /// Compares relative to the larger of the pair's magnitude and `floor`; a
    /// NaN difference counts as the worst.
    pub fn compare_with_floor(&mut self, what: &str, value: f64, reference: f64, floor: f64) {
        let relative = if value == reference {
            0.0
        } else {
            (value - reference).abs() / reference.abs().max(value.abs()).max(floor)
        };
        if relative.is_nan() || relative > self.relative {
            self.relative = if relative.is_nan() {
                f64::INFINITY
            } else {
                relative
            };
            self.what = format!("{what}: {value:e} vs {reference:e}");
        }
    }

    /// Compares two matrices entry by entry, relative to the larger of each
    /// entry's magnitude and 1e-6 of the matrices' largest entry: an entry that
    /// is exactly zero (such as ∂α̈/∂v) comes out of the dual-number oracle as a
    /// cancellation at the rounding level of the large entries (2.5e-15 against
    /// 4.7), which has no relative accuracy of its own.
    pub fn matrices<const R: usize, const C: usize>(
        &mut self,
        what: &str,
        value: &SMatrix<f64, R, C>,
        reference: &SMatrix<f64, R, C>,
    ) {
        let floor = 1e-6 * reference.amax().max(value.amax()).max(f64::MIN_POSITIVE);
        for i in 0..R {
            for j in 0..C {
                self.compare_with_floor(
                    &format!("{what}[{i}][{j}]"),
                    value[(i, j)],
                    reference[(i, j)],
                    floor,
                );
            }
        }
    }
}
