//! The prose of Sections II–VI, the appendix, the captions of Figs. 1–7 and
//! the rows of Tables I and II: every sentence, transcribed as printed (the
//! OCR text, whitespace collapsed), with either the checks that decide it or
//! the reason it states nothing checkable.
//!
//! - [`inventory`]: the sentences, in the order of the paper.
//! - [`reading`]: what a check reads off a printed sentence (its numbers, its
//!   assignments, the symbols it names), so that a check follows its text.
//! - [`model`]: the exact checks on a derived model (run on both models).
//! - [`text`]: the checks of the paper's own statements (symmetry, units,
//!   gains, cross-references, the tables' values).
//! - [`figures`]: f_ss's curves of Figs. 2 and 6 on the derived function, and
//!   Figs. 3, 4 and 7 on the simulator's runs of their set-ups.

pub mod figures;
pub mod inventory;
pub mod model;
pub mod reading;
pub mod text;

use crate::check::{Check, Claim};

pub use inventory::SENTENCES;

/// Why a sentence states nothing checkable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Reason {
    /// A definition or a notation the derivation adopts.
    Definition,
    /// An assumption about the robot that the derivation adopts.
    Assumption,
    /// What the paper sets out to do, or why: a design intention.
    Intention,
    /// A statement about other works, or a theorem cited from them.
    Literature,
    /// A recommendation for real systems, not a property of the model.
    Advice,
    /// About simulations or approaches the paper does not show.
    Unshown,
    /// A property of a drawing alone (its marks, arrows, line styles).
    Drawing,
    /// About the paper's layout (where an expression is printed).
    Layout,
}

impl Reason {
    /// The reason as written in the reports.
    pub fn as_str(self) -> &'static str {
        match self {
            Reason::Definition => "a definition or notation",
            Reason::Assumption => "an assumption about the robot",
            Reason::Intention => "a design intention",
            Reason::Literature => "about the literature",
            Reason::Advice => "advice for real systems",
            Reason::Unshown => "about simulations not shown",
            Reason::Drawing => "a property of the drawing",
            Reason::Layout => "about the layout",
        }
    }
}

/// How a sentence is assessed.
#[derive(Clone, Copy, Debug)]
pub enum Assessment {
    /// Decided by these checks (ids of the report); `note` says what the
    /// transcription garbles, or how the checks bear on the sentence.
    Checked {
        /// The checks' ids.
        checks: &'static [&'static str],
        /// A remark, or "".
        note: &'static str,
    },
    /// States nothing checkable, for `reason`, as `why` says.
    NotCheckable {
        /// The kind of reason.
        reason: Reason,
        /// The reason in one line.
        why: &'static str,
    },
}

/// One sentence of the paper (or one row of a table).
#[derive(Clone, Copy, Debug)]
pub struct Sentence {
    /// `II` … `VI-D`, `Appendix`, `Fig. 1` … `Fig. 7`, `Table I`, `Table II`.
    pub section: &'static str,
    /// Where: after or before which equation, `caption`, or the table's row.
    pub place: &'static str,
    /// As printed: the OCR text with whitespace collapsed; ` […] ` joins the
    /// parts of a sentence that a figure, a table or a column break splits.
    pub printed: &'static str,
    /// Its checks, or why it has none.
    pub assessment: Assessment,
}

/// The printed text of the first sentence that `check` decides: what that
/// check reads. An id no sentence names is an error of the inventory.
pub fn sentence_of(check: &str) -> Result<&'static Sentence, String> {
    SENTENCES
        .iter()
        .find(|s| matches!(s.assessment, Assessment::Checked { checks, .. } if checks.contains(&check)))
        .ok_or_else(|| format!("the prose inventory has no sentence for the check {check}"))
}

/// An error's text, for the prose checks' `Result<_, String>`.
pub(crate) fn message(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// A claim of the prose: `id`'s sentence, as the inventory holds it, with the
/// section it is in and the claim in words.
pub(crate) fn claim(
    id: &'static str,
    section: &'static str,
    words: &'static str,
) -> Result<Claim<'static>, String> {
    Ok(Claim {
        id,
        equation: section,
        claim: words,
        printed: sentence_of(id)?.printed,
    })
}

/// The inventory's counts, as the report's summary states them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Counts {
    /// Sentences and table rows read.
    pub read: usize,
    /// Those that state something checkable.
    pub checkable: usize,
    /// Those whose every check is in the report.
    pub checked: usize,
    /// Those that state nothing checkable, by reason.
    pub not_checkable: Vec<(Reason, usize)>,
    /// The `prose.*` checks.
    pub prose_checks: usize,
}

/// The counts of the inventory against the checks that ran.
pub fn counts(checks: &[Check]) -> Counts {
    let mut not_checkable: Vec<(Reason, usize)> = Vec::new();
    let (mut checkable, mut checked) = (0, 0);
    for sentence in SENTENCES {
        match sentence.assessment {
            Assessment::Checked { checks: ids, .. } => {
                checkable += 1;
                if ids.iter().all(|id| checks.iter().any(|c| c.id == *id)) {
                    checked += 1;
                }
            }
            Assessment::NotCheckable { reason, .. } => {
                match not_checkable.iter_mut().find(|(r, _)| *r == reason) {
                    Some((_, n)) => *n += 1,
                    None => not_checkable.push((reason, 1)),
                }
            }
        }
    }
    not_checkable.sort();
    Counts {
        read: SENTENCES.len(),
        checkable,
        checked,
        not_checkable,
        prose_checks: checks.iter().filter(|c| c.id.starts_with("prose.")).count(),
    }
}
