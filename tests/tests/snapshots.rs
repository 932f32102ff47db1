//! insta YAML snapshots of the derived model in canonical form, printed for
//! review: one term per line (`Expr::readable_terms`: `-I_xx*cos(alpha)^2`,
//! sorted by degree, then by factors), the denominator under its own key when
//! it is not 1.
//!
//! The canonical form is unique (see `wip_derive::algebra`), so a snapshot
//! changes only when the mathematics changes. Review changes with
//! `cargo insta review`; CI never writes snapshots.

use std::collections::BTreeMap;

use wip_derive::{Expr, Matrix, Variant};
use wip_tests::{symbolica_lock, SymbolicaLock};

type Snapshot = BTreeMap<String, Vec<String>>;

fn add(out: &mut Snapshot, key: String, e: &Expr) {
    let (numerator, denominator) = e.readable_terms();
    if denominator == ["1"] {
        out.insert(key, numerator);
    } else {
        out.insert(format!("{key} numerator"), numerator);
        out.insert(format!("{key} denominator"), denominator);
    }
}

fn add_matrix(out: &mut Snapshot, name: &str, m: &Matrix) {
    for i in 0..m.rows() {
        for j in 0..m.columns() {
            let key = if m.columns() == 1 {
                format!("{name}[{}]", i + 1)
            } else {
                format!("{name}[{}][{}]", i + 1, j + 1)
            };
            add(out, key, m.get(i, j));
        }
    }
}

fn model_snapshot(lock: &SymbolicaLock, variant: Variant) -> Snapshot {
    let model = match variant {
        Variant::Paper => wip_tests::paper(lock),
        Variant::General => wip_tests::general(lock),
    };
    let mut out = BTreeMap::new();
    add_matrix(&mut out, "M", &model.mass_matrix);
    add_matrix(&mut out, "V", &model.velocity_terms);
    add_matrix(&mut out, "StMS", &model.reduced_mass_matrix);
    add(&mut out, "D_alpha".into(), &model.d_alpha);
    add(&mut out, "G_alpha".into(), &model.g_alpha);
    add_matrix(&mut out, "g", &model.g_lower());
    add_matrix(&mut out, "f2", &model.f2());
    out
}

#[test]
fn paper_model_snapshot() {
    let guard = symbolica_lock();
    insta::assert_yaml_snapshot!("paper_model", model_snapshot(&guard, Variant::Paper));
}

#[test]
fn general_model_snapshot() {
    let guard = symbolica_lock();
    insta::assert_yaml_snapshot!("general_model", model_snapshot(&guard, Variant::General));
}
