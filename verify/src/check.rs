//! A check of one claim of the paper against the derivation, with its verdict.

use wip_derive::{AlgebraError, Expr};

/// How a printed claim compares with the derivation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Exactly equal to the derivation.
    Matches,
    /// Equal once a stated convention is applied.
    MatchesUnderConvention,
    /// Not equal; the stated correction is proven to make it equal.
    Differs,
    /// Fails only for parameters no physical robot can have (the correction
    /// says which and why, e.g. a centre of mass below the ground), and is
    /// proven for every physical robot.
    HoldsForPhysicalRobots,
    /// The text is garbled; the stated reading is proven to match.
    Ocr,
    /// Not equal, and no stated correction or reading matches: the check fails.
    Fails,
}

impl Verdict {
    /// The verdict as written in `verification.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Matches => "matches",
            Verdict::MatchesUnderConvention => "matches-under-convention",
            Verdict::Differs => "differs",
            Verdict::HoldsForPhysicalRobots => "holds-for-physical-robots",
            Verdict::Ocr => "ocr",
            Verdict::Fails => "fails",
        }
    }
}

/// How a check decides its verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// An identity in the canonical form (modulo sin² + cos² = 1).
    Exact,
    /// A sign proven by a positivity certificate (coefficients of one sign).
    ExactSign,
    /// A rank in exact rational arithmetic.
    ExactRank,
    /// Units: the powers of seconds and radians of a printed symbol against
    /// the unit a table gives it.
    Dimensions,
    /// In floating point, at stated values (a table's, or a grid's), with the
    /// values and the margin in the derived text.
    Numeric,
    /// On the simulator's run of a figure's set-up, measured as the derived
    /// text states.
    Simulation,
}

impl Method {
    /// The method as written in `verification.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Exact => "exact",
            Method::ExactSign => "exact-sign",
            Method::ExactRank => "exact-rank",
            Method::Dimensions => "dimensions",
            Method::Numeric => "numeric",
            Method::Simulation => "simulation",
        }
    }
}

/// One checked claim.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Check {
    /// A stable identifier, such as `eq83.g1.5`.
    pub id: String,
    /// The paper's equation number (`"83"`), or its section (`"III"`) for prose.
    pub equation: String,
    /// The claim, in words.
    pub claim: String,
    /// The verdict.
    pub verdict: Verdict,
    /// The claim as printed (transcribed), or the printed statement.
    pub printed: String,
    /// What the derivation gives.
    pub derived: String,
    /// The convention, correction or reading that makes the claim hold, if any.
    pub correction: Option<String>,
    /// How it was decided.
    pub method: Method,
    /// Whether the generated code or the controllers rely on this claim.
    pub required: bool,
}

/// A claim of the paper, with named fields (no positional strings).
pub struct Claim<'a> {
    /// A stable identifier, such as `eq69.decrease`.
    pub id: &'a str,
    /// The paper's equation number, or its section for prose.
    pub equation: &'a str,
    /// The claim, in words.
    pub claim: &'a str,
    /// The claim as printed.
    pub printed: &'a str,
}

impl Claim<'_> {
    /// A check that holds when `holds`; `derived` says what was found.
    pub fn statement(&self, derived: String, holds: bool, method: Method) -> Check {
        Check {
            id: self.id.to_string(),
            equation: self.equation.to_string(),
            claim: self.claim.to_string(),
            verdict: if holds {
                Verdict::Matches
            } else {
                Verdict::Fails
            },
            printed: self.printed.to_string(),
            derived,
            correction: None,
            method,
            required: false,
        }
    }

    /// A check that the printed expression equals the derived one, or one of
    /// the alternatives does (the first that holds gives the verdict).
    pub fn compare(&self, printed: &Expr, derived: &Expr, alternatives: Vec<Alternative>) -> Check {
        self.compare_with(Some(printed), derived, alternatives)
    }

    /// As [`Claim::compare`], for a printed expression that may be missing
    /// (a transcription that does not parse, a term the paper leaves out):
    /// exact equality first, then each alternative in turn; the first that
    /// holds exactly gives the verdict.
    pub fn compare_with(
        &self,
        printed: Option<&Expr>,
        derived: &Expr,
        alternatives: Vec<Alternative>,
    ) -> Check {
        let mut check = self.statement(derived.canonical_string(), false, Method::Exact);
        if printed.is_some_and(|p| p.equals(derived)) {
            check.verdict = Verdict::Matches;
            return check;
        }
        for alternative in alternatives {
            let (verdict, description, candidate) = match alternative {
                Alternative::Convention(d, e) => (Verdict::MatchesUnderConvention, d, e),
                Alternative::Correction(d, e) => (Verdict::Differs, d, e),
                Alternative::Reading(d, e) => (Verdict::Ocr, d, e),
            };
            if candidate.equals(derived) {
                check.verdict = verdict;
                check.correction = Some(description);
                return check;
            }
        }
        check
    }

    /// A check that `difference` is exactly zero.
    pub fn identity(&self, difference: &Expr) -> Check {
        self.statement(
            difference_text(difference),
            difference.is_zero(),
            Method::Exact,
        )
    }

    /// A check that holds when `holds`, with a verdict other than `matches`
    /// (a convention, a correction, a reading) stated when it does.
    pub fn qualified(
        &self,
        derived: String,
        holds: bool,
        method: Method,
        verdict: Verdict,
        correction: &str,
    ) -> Check {
        let mut check = self.statement(derived, holds, method);
        if holds {
            check.verdict = verdict;
            check.correction = Some(correction.to_string());
        }
        check
    }
}

/// Runs a table of check functions over their shared context, in order.
pub fn run_table<C: ?Sized, F: Fn(&C) -> Result<Vec<Check>, AlgebraError>>(
    context: &C,
    table: &[F],
) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    for checks in table {
        out.extend(checks(context)?);
    }
    Ok(out)
}

/// "the difference is exactly 0", or the difference.
pub fn difference_text(difference: &Expr) -> String {
    if difference.is_zero() {
        "the difference is exactly 0".to_string()
    } else {
        format!("difference: {}", difference.canonical_string())
    }
}

/// A way to make a printed expression agree with the derivation.
pub enum Alternative {
    /// A convention, described, with the printed expression after applying it.
    Convention(String, Expr),
    /// A correction, described, with the corrected expression.
    Correction(String, Expr),
    /// A reading of garbled text, described, with the expression it gives.
    Reading(String, Expr),
}

/// Parses a transcription; a failure is reported as an error naming it.
pub fn transcribed(id: &str, text: &str) -> Result<Expr, AlgebraError> {
    Expr::parse(text).map_err(|e| AlgebraError::Transcription {
        id: id.to_string(),
        cause: Box::new(e),
    })
}

impl Check {
    /// Marks the check as one the generated code or the controllers rely on.
    pub fn required(mut self) -> Check {
        self.required = true;
        self
    }
}

/// A vector of expressions in canonical form, `(e1, e2, …)`, for a check's text.
pub fn show_vector(entries: &[Expr]) -> String {
    format!(
        "({})",
        entries
            .iter()
            .map(Expr::canonical_string)
            .collect::<Vec<_>>()
            .join(", ")
    )
}
