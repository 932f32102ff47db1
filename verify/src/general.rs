//! The general model (c_x ≠ 0, I_xz ≠ 0): which claims of Sections III–VI
//! still hold. The same exact checks run on it; the transcriptions of the
//! paper-model expressions (26)–(27) are left out, since the general g₁[5] and
//! g₁[6] gain the terms −M_b R c_x sin α and M_b R (R c_x sin α − c_x²).

use wip_derive::feedback::derive_feedback;
use wip_derive::DerivedModel;

use crate::check::{Check, Claim, Method};

/// The checks of Sections III–VI that are not transcriptions of paper-model
/// expressions, run on the general model; ids and claims are prefixed.
pub fn checks(general: &DerivedModel) -> Result<Vec<Check>, String> {
    let feedback = match derive_feedback(general) {
        Ok(feedback) => feedback,
        Err(e) => {
            return Ok(vec![Claim {
                id: "general.eq24_25.fields",
                equation: "24",
                claim: "general model: the feedback (23) gives the fields (24)-(25)",
                printed: "(24)-(25)",
            }
            .statement(format!("it does not: {e}"), false, Method::Exact)])
        }
    };
    let (section_3, _) = crate::section3::checks(general, &feedback)
        .map_err(|e| format!("Section III checks on the general model cannot run: {e}"))?;
    let section_4 = crate::section4::checks(general, &feedback)
        .map_err(|e| format!("Section IV checks on the general model cannot run: {e}"))?;
    // Sections V-VI: every check reruns, so the report shows which claims the
    // offsets c_x and I_xz change (a sign argument that no longer applies, f_ss
    // no longer odd, ...) and, in each check's derived text, how.
    let section_5 = crate::section5::checks(general, &feedback)
        .map_err(|e| format!("Section V-VI checks on the general model cannot run: {e}"))?;
    let controllers = crate::controllers::checks(general, &feedback).map_err(|e| {
        format!("the Section V-VI controller checks on the general model cannot run: {e}")
    })?;
    Ok(section_3
        .into_iter()
        .chain(section_4)
        .chain(section_5)
        .chain(controllers)
        .filter(|c| c.id != "eq26.g1_5" && c.id != "eq27.g1_6")
        .map(|mut c| {
            c.id = format!("general.{}", c.id);
            c.claim = format!("general model (c_x, I_xz free): {}", c.claim);
            c.required = false;
            c
        })
        .collect())
}
