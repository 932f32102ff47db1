//! Studies in slices: `--shard k/n` writes one slice's rows with a manifest,
//! and `wip robustness-merge` reads the slices back into one study.

use serde::Serialize;

use super::rows::{csv_header, parse_row, rows_csv, study_error, StudyError, CSV_FILE};
use super::study::{Header, TrialRow};

/// The k-th of n deterministic slices of a study's trials (k from 1): trial
/// number i of the study's order belongs to slice i mod n + 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Shard {
    /// k, from 1 to n.
    pub index: usize,
    /// n ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `k/n` with 1 ≤ k ≤ n.
    pub fn parse(text: &str) -> Result<Shard, StudyError> {
        let invalid = || {
            study_error(format!("invalid value `--shard` = {text:?}: accepted values are k/n with whole numbers 1 <= k <= n"))
        };
        let (k, n) = text.split_once('/').ok_or_else(invalid)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| invalid())?,
            n.trim().parse().map_err(|_| invalid())?,
        );
        if index == 0 || index > count {
            return Err(invalid());
        }
        Ok(Shard { index, count })
    }
}

/// A shard's manifest, beside its rows.
pub const SHARD_FILE: &str = "robustness-shard.json";

/// The manifest a shard writes beside its rows.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct ShardManifest {
    /// The study.
    pub header: Header,
    /// Which slice.
    pub shard: Shard,
    /// How many rows it holds.
    pub rows: usize,
    /// The SHA-256 of its `robustness.csv`, in hexadecimal: the merge refuses
    /// rows that were edited after the shard wrote them.
    pub digest: String,
}

pub use wip_sim::configuration::digest;

/// Writes one shard's files into `dir`, atomically: its rows and its manifest.
pub fn write_shard(
    dir: &std::path::Path,
    header: &Header,
    shard: Shard,
    rows: &[TrialRow],
) -> Result<Vec<std::path::PathBuf>, StudyError> {
    use crate::output::{bytes_writer, write_files_atomically, Writer};
    let csv = rows_csv(rows);
    let manifest = ShardManifest {
        header: header.clone(),
        shard,
        rows: rows.len(),
        digest: digest(csv.as_bytes()),
    };
    let mut json =
        serde_json::to_string_pretty(&manifest).map_err(|e| study_error(e.to_string()))?;
    json.push('\n');
    let files: Vec<(String, Writer<'_>)> = vec![
        (CSV_FILE.to_string(), bytes_writer(csv.into_bytes())),
        (SHARD_FILE.to_string(), bytes_writer(json.into_bytes())),
    ];
    write_files_atomically(dir, files)
}

/// Reads the shards in `dirs` and returns the study's header and all its
/// rows; every shard must belong to the same study and each slice 1..n must
/// be there exactly once.
pub fn read_shards(dirs: &[std::path::PathBuf]) -> Result<(Header, Vec<TrialRow>), StudyError> {
    let mut header: Option<Header> = None;
    let mut seen: Vec<Shard> = Vec::new();
    let mut rows = Vec::new();
    let mut identities = std::collections::BTreeSet::new();
    for dir in dirs {
        let (manifest, manifest_path) = read_manifest(dir)?;
        match &header {
            None => header = Some(manifest.header.clone()),
            Some(h) if *h != manifest.header => {
                return Err(study_error(format!("`{}` belongs to another study (scenario, seed, trials, levels, conditions or configuration differ: the robot, drive, gains, sensors, estimator or precision; configuration digests {} and {})", dir.display(), h.configuration.digest, manifest.header.configuration.digest)))
            }
            Some(_) => {}
        }
        if seen.iter().any(|s| s.count != manifest.shard.count) || seen.contains(&manifest.shard) {
            return Err(study_error(format!(
                "`{}` is shard {}/{}, which is given twice or does not fit the other shards",
                dir.display(),
                manifest.shard.index,
                manifest.shard.count
            )));
        }
        let h = header.as_ref().ok_or_else(|| study_error("no shard"))?;
        let total = study_size(h);
        let shard = manifest.shard;
        if shard.index == 0 || shard.index > shard.count || shard.count > total.max(1) {
            return Err(study_error(format!(
                "`{}` says it is shard {}/{}: accepted are k/n with 1 <= k <= n <= {total} (the study's trials)",
                manifest_path.display(),
                shard.index,
                shard.count
            )));
        }
        seen.push(shard);
        rows.extend(read_shard_rows(dir, h, &manifest, &mut identities)?);
    }
    let header = header.ok_or_else(|| study_error("no shard directory given"))?;
    check_complete(&header, &seen, rows.len())?;
    Ok((header, rows))
}

/// A shard's manifest, and its path.
fn read_manifest(dir: &std::path::Path) -> Result<(ShardManifest, std::path::PathBuf), StudyError> {
    let manifest_path = dir.join(SHARD_FILE);
    let text = std::fs::read_to_string(&manifest_path).map_err(|e| {
        study_error(format!(
            "cannot read `{}`: {e} (is `{}` the --out of a `--shard k/n` run?)",
            manifest_path.display(),
            dir.display()
        ))
    })?;
    let manifest: ShardManifest = serde_json::from_str(&text).map_err(|e| {
        study_error(format!(
            "`{}` is not a shard manifest: {e}",
            manifest_path.display()
        ))
    })?;
    Ok((manifest, manifest_path))
}

/// A shard's rows: the file its manifest names (by digest), its header, and
/// every row a trial of this shard that no other shard gave.
fn read_shard_rows(
    dir: &std::path::Path,
    h: &Header,
    manifest: &ShardManifest,
    identities: &mut std::collections::BTreeSet<usize>,
) -> Result<Vec<TrialRow>, StudyError> {
    let shard = manifest.shard;
    let mut rows = Vec::new();
    let csv_path = dir.join(CSV_FILE);
    let text = std::fs::read_to_string(&csv_path)
        .map_err(|e| study_error(format!("cannot read `{}`: {e}", csv_path.display())))?;
    if digest(text.as_bytes()) != manifest.digest {
        return Err(study_error(format!(
            "`{}` is not the file its shard wrote: its SHA-256 differs from the manifest's",
            csv_path.display()
        )));
    }
    let mut lines = text.lines();
    if lines.next() != Some(csv_header().as_str()) {
        return Err(study_error(format!(
            "`{}` does not start with the header of robustness.csv",
            csv_path.display()
        )));
    }
    for line in lines {
        let row = parse_row(line, h)
            .map_err(|e| study_error(format!("{}: {}", csv_path.display(), e.message)))?;
        let index = study_index(h, &row).ok_or_else(|| {
            study_error(format!(
                "{}: a row names controller `{}`, which the study does not run (accepted: {})",
                csv_path.display(),
                row.controller,
                h.controllers.join(", ")
            ))
        })?;
        if index % shard.count != shard.index - 1 {
            return Err(study_error(format!(
                "{}: the row of {} {} at level {} trial {} belongs to shard {}/{}, not {}/{}",
                csv_path.display(),
                row.controller,
                row.setup,
                row.level,
                row.id.trial,
                index % shard.count + 1,
                shard.count,
                shard.index,
                shard.count
            )));
        }
        if !identities.insert(index) {
            return Err(study_error(format!(
                "{}: the row of {} {} at level {} trial {} is given twice",
                csv_path.display(),
                row.controller,
                row.setup,
                row.level,
                row.id.trial
            )));
        }
        rows.push(row);
    }
    if rows.len() != manifest.rows {
        return Err(study_error(format!(
            "`{}` holds {} rows, its manifest says {}",
            csv_path.display(),
            rows.len(),
            manifest.rows
        )));
    }
    Ok(rows)
}

/// Every shard of the count given, and every trial of the study.
fn check_complete(header: &Header, seen: &[Shard], rows: usize) -> Result<(), StudyError> {
    let count = seen.first().map_or(0, |s| s.count);
    if seen.len() != count {
        let missing: Vec<String> = (1..=count)
            .filter(|k| !seen.iter().any(|s| s.index == *k))
            .map(|k| format!("{k}/{count}"))
            .collect();
        return Err(study_error(format!(
            "shards missing: {}",
            missing.join(", ")
        )));
    }
    let total = study_size(header);
    if rows != total {
        return Err(study_error(format!(
            "the shards hold {} rows, the study has {total} trials",
            rows
        )));
    }
    Ok(())
}

/// The number of trials of a study: controllers × setups × levels × trials.
fn study_size(header: &Header) -> usize {
    header
        .controllers
        .len()
        .saturating_mul(header.setups.len())
        .saturating_mul(header.levels.len())
        .saturating_mul(header.trials_per_cell)
}

/// A row's position in the study's order (the run, the controller's setups
/// in order, then the level, then the trial), or `None` for a controller the
/// study does not run.
fn study_index(header: &Header, row: &TrialRow) -> Option<usize> {
    let controller = header
        .controllers
        .iter()
        .position(|c| *c == row.controller)?;
    let run = controller * header.setups.len() + row.id.setup;
    Some((run * header.levels.len() + row.id.level) * header.trials_per_cell + row.id.trial)
}
