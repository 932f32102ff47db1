//! The prose inventory: every checkable sentence is decided by checks that
//! ran, every prose check decides a sentence, the verdicts are the
//! derivation's, and a check follows its sentence (alter the sentence and
//! the verdict changes).

use std::sync::OnceLock;

use wip_tests::symbolica_lock;
use wip_verify::prose::model::{steady_state, Target};
use wip_verify::prose::{counts, sentence_of, Assessment, SENTENCES};
use wip_verify::{verify_model, Check, Verdict};

/// The paper model's checks with the figures' (what `regenerate` reports,
/// without the general model's).
fn checks() -> &'static [Check] {
    static RESULT: OnceLock<Vec<Check>> = OnceLock::new();
    RESULT.get_or_init(|| {
        let guard = symbolica_lock();
        let model = wip_tests::paper(&guard);
        let feedback = wip_tests::paper_feedback(&guard);
        let mut checks = verify_model(model, feedback)
            .expect("every check runs")
            .checks;
        checks
            .extend(wip_verify::prose::figures::checks(feedback).expect("the figures' checks run"));
        checks
    })
}

fn check(id: &str) -> &'static Check {
    checks()
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no check `{id}`"))
}

#[test]
fn every_checkable_sentence_is_decided_by_checks_that_ran() {
    let counts = counts(checks());
    assert_eq!(counts.checked, counts.checkable, "{counts:#?}");
    assert_eq!(
        counts.read,
        counts.checkable + counts.not_checkable.iter().map(|(_, n)| n).sum::<usize>()
    );
    for sentence in SENTENCES {
        if let Assessment::Checked { checks: ids, .. } = sentence.assessment {
            assert!(!ids.is_empty(), "{sentence:?}");
            for id in ids {
                assert!(
                    checks().iter().any(|c| c.id == *id),
                    "{id} of {:?} did not run",
                    sentence.printed
                );
            }
        }
    }
}

#[test]
fn every_prose_check_decides_a_sentence_and_explains_its_verdict() {
    let prose: Vec<&Check> = checks()
        .iter()
        .filter(|c| c.id.starts_with("prose."))
        .collect();
    assert!(prose.len() >= 40, "{}", prose.len());
    for c in prose {
        let sentence = sentence_of(&c.id).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.printed, sentence.printed, "{}", c.id);
        assert_ne!(c.verdict, Verdict::Fails, "{c:#?}");
        if c.verdict != Verdict::Matches {
            let correction = c.correction.as_deref().unwrap_or_default();
            assert!(
                !correction.is_empty() && !correction.contains('\n'),
                "{c:#?}"
            );
        }
    }
}

#[test]
fn the_prose_verdicts_are_the_derivations() {
    use Verdict::{Differs, Matches, Ocr};
    for (id, verdict) in [
        ("prose.symmetry", Differs),
        ("prose.cross_reference_7", Differs),
        ("prose.torque_vector", Ocr),
        ("prose.constraints", Differs),
        ("prose.wheel_angles", Ocr),
        ("prose.truncated_s", Differs),
        ("prose.input_symmetry", Matches),
        ("prose.r_nonincreasing", Differs),
        ("prose.g1_of_alpha", Matches),
        ("prose.horizontal_limit", Differs),
        ("prose.steady_state_49", Ocr),
        ("prose.steady_state_61", Ocr),
        ("prose.proof_steady", Ocr),
        ("prose.subsecond", Differs),
        ("prose.subsecond_position", Matches),
        ("prose.lower_level_rest", Ocr),
        ("prose.gains_slow", Matches),
        ("prose.pitch_rate_factor", Ocr),
        ("prose.gating_rate", Ocr),
        ("prose.phi3", Matches),
        ("prose.positions", Ocr),
        ("prose.in_place_rotation", Matches),
        ("prose.brockett", Matches),
        ("prose.table_i", Matches),
        ("prose.table_i.wheel", Matches),
        ("prose.table_i.body", Matches),
        ("prose.table_ii", Matches),
        ("prose.fig2.sign", Matches),
        ("prose.fig6.f_max", Matches),
        ("prose.fig3.setup", Matches),
        ("prose.fig4.setup", Matches),
        ("prose.fig7.setup", Matches),
        ("prose.fig7.rho", Matches),
        ("prose.fig7.pitch", Matches),
        ("prose.fig7.at_rest", Differs),
    ] {
        let c = check(id);
        assert_eq!(c.verdict, verdict, "{id}: {c:#?}");
    }
}

#[test]
fn mutation_an_altered_steady_state_sentence_fails() {
    // (49)'s steady state as printed reads as alpha' = 0, theta' = 0 (ocr);
    // print theta' = 1 instead and neither it nor its reading gives f_ss.
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let feedback = wip_tests::paper_feedback(&guard);
    let id = "prose.steady_state_49";
    let printed = sentence_of(id).unwrap().printed;
    let claim = |printed: &'static str| wip_verify::check::Claim {
        id,
        equation: "V",
        claim: "",
        printed,
    };
    let as_printed =
        steady_state(model, feedback, claim(printed), printed, Target::WithoutYaw).unwrap();
    assert_eq!(as_printed.verdict, Verdict::Ocr, "{as_printed:#?}");
    let altered: &'static str = Box::leak(
        printed
            .replace("\\dot{\\theta} = 0", "\\dot{\\theta} = 1")
            .into_boxed_str(),
    );
    assert_ne!(altered, printed);
    let mutated =
        steady_state(model, feedback, claim(altered), altered, Target::WithoutYaw).unwrap();
    assert_eq!(mutated.verdict, Verdict::Fails, "{mutated:#?}");
    let dotted: &'static str = Box::leak(
        printed
            .replace("\\alpha = 0", "\\dot{\\alpha} = 0")
            .into_boxed_str(),
    );
    let restored =
        steady_state(model, feedback, claim(dotted), dotted, Target::WithoutYaw).unwrap();
    assert_eq!(restored.verdict, Verdict::Matches, "{restored:#?}");
}

#[test]
fn the_general_model_reruns_the_exact_prose_checks() {
    let guard = symbolica_lock();
    let general = wip_tests::general(&guard);
    let checks = wip_verify::general::checks(general).expect("the checks run");
    for id in [
        "prose.steady_state_49",
        "prose.input_symmetry",
        "prose.constraints",
        "prose.brockett",
    ] {
        let rerun = checks
            .iter()
            .find(|c| c.id == format!("general.{id}"))
            .unwrap_or_else(|| panic!("no general.{id}"));
        assert_ne!(rerun.verdict, Verdict::Fails, "{rerun:#?}");
    }
}

#[test]
fn the_inventory_is_the_ocr_text_as_printed() {
    // Where the paper's OCR text is on this machine (beside the repository),
    // every part of every sentence is in it verbatim (whitespace collapsed).
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/paper/pathak2005-wheeled-inverted-pendulum.md"
    );
    let Ok(paper) = std::fs::read_to_string(path) else {
        eprintln!("the OCR text is not at {path}: the transcription is not compared");
        return;
    };
    let paper = paper.split_whitespace().collect::<Vec<_>>().join(" ");
    for sentence in SENTENCES {
        for part in sentence.printed.split(" […] ") {
            assert!(paper.contains(part), "not in the OCR text: {part}");
        }
    }
}
