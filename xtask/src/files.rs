//! The emitted files and their writing: each written only when its content
//! changes, atomically (a hidden temporary renamed into place), and in check
//! mode not at all: a stale file is an error with its unified diff and the
//! command that fixes it.

use std::path::{Path, PathBuf};

/// The command that writes `generated/`, named in every header and error.
pub const REGENERATE_COMMAND: &str = "cargo xtask regenerate";

/// One generated file: its path under the workspace root and its contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneratedFile {
    /// The path relative to the workspace root, with `/` separators.
    pub relative_path: &'static str,
    /// The full contents.
    pub contents: String,
}

/// Whether `regenerate` writes files or only checks them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Write every file whose content changed.
    Write,
    /// Write nothing; fail if any file is stale.
    Check,
}

/// Brings the files under `root` up to date (or checks them).
///
/// In write mode every new content is first written to a sibling temporary
/// file; only when all of them are written are they renamed into place, so a
/// failure leaves the old files whole. Returns the paths that changed (write
/// mode) or an error listing each stale file with its diff (check mode).
pub fn ensure_files(
    root: &Path,
    files: &[GeneratedFile],
    mode: Mode,
) -> Result<Vec<PathBuf>, String> {
    let mut stale = Vec::new();
    for file in files {
        let path = root.join(file.relative_path);
        let current = std::fs::read_to_string(&path).ok();
        if current.as_deref() != Some(file.contents.as_str()) {
            stale.push((file, path, current));
        }
    }
    match mode {
        Mode::Check => {
            if stale.is_empty() {
                return Ok(Vec::new());
            }
            let mut message = String::new();
            for (file, _, current) in &stale {
                message.push_str(&format!("stale generated file: {}\n", file.relative_path));
                message.push_str(&unified_diff(
                    current.as_deref().unwrap_or(""),
                    &file.contents,
                    file.relative_path,
                ));
            }
            message.push_str(&format!(
                "{} generated file(s) are out of date; run `{REGENERATE_COMMAND}` and commit the result",
                stale.len()
            ));
            Err(message)
        }
        Mode::Write => {
            let mut temporaries = Vec::new();
            for (file, path, _) in &stale {
                let parent = path
                    .parent()
                    .ok_or_else(|| format!("{} has no parent directory", path.display()))?;
                if let Err(e) = std::fs::create_dir_all(parent) {
                    remove_all(&temporaries);
                    return Err(format!("cannot create {}: {e}", parent.display()));
                }
                let name = path
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let temporary = parent.join(format!(".{name}.regenerate.tmp"));
                if let Err(e) = std::fs::write(&temporary, &file.contents) {
                    remove_all(&temporaries);
                    return Err(format!("cannot write {}: {e}", temporary.display()));
                }
                temporaries.push((temporary, path.clone()));
            }
            let mut written = Vec::new();
            for (temporary, path) in &temporaries {
                std::fs::rename(temporary, path)
                    .map_err(|e| format!("cannot replace {}: {e}", path.display()))?;
                written.push(path.clone());
            }
            Ok(written)
        }
    }
}

fn remove_all(temporaries: &[(PathBuf, PathBuf)]) {
    for (temporary, _) in temporaries {
        let _ = std::fs::remove_file(temporary);
    }
}

/// A line diff in unified style (no context folding; the files are small).
fn unified_diff(old: &str, new: &str, path: &str) -> String {
    let old_lines: Vec<&str> = old.lines().collect();
    let new_lines: Vec<&str> = new.lines().collect();
    // Longest common subsequence table.
    let (n, m) = (old_lines.len(), new_lines.len());
    let mut lcs = vec![vec![0u32; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            lcs[i][j] = if old_lines[i] == new_lines[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let mut out = format!("--- {path} (on disk)\n+++ {path} (regenerated)\n");
    let (mut i, mut j) = (0, 0);
    while i < n || j < m {
        if i < n && j < m && old_lines[i] == new_lines[j] {
            i += 1;
            j += 1;
        } else if j < m && (i == n || lcs[i][j + 1] >= lcs[i + 1][j]) {
            out.push_str(&format!("@@ line {} @@\n+{}\n", j + 1, new_lines[j]));
            j += 1;
        } else {
            out.push_str(&format!("@@ line {} @@\n-{}\n", i + 1, old_lines[i]));
            i += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("wipsym-codegen-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn sample() -> Vec<GeneratedFile> {
        vec![
            GeneratedFile {
                relative_path: "generated/a.rs",
                contents: "fn a() {}\n".into(),
            },
            GeneratedFile {
                relative_path: "generated/src/b.rs",
                contents: "fn b() {}\n".into(),
            },
        ]
    }

    #[test]
    fn check_mode_names_a_hand_edited_file_and_the_fix() {
        let root = scratch("check");
        ensure_files(&root, &sample(), Mode::Write).unwrap();
        assert!(ensure_files(&root, &sample(), Mode::Check)
            .unwrap()
            .is_empty());
        std::fs::write(root.join("generated/src/b.rs"), "fn b() { edited() }\n").unwrap();
        let error = ensure_files(&root, &sample(), Mode::Check).unwrap_err();
        assert!(
            error.contains("stale generated file: generated/src/b.rs"),
            "{error}"
        );
        assert!(!error.contains("generated/a.rs"), "{error}");
        assert!(
            error.contains("-fn b() { edited() }") && error.contains("+fn b() {}"),
            "{error}"
        );
        assert!(error.contains(REGENERATE_COMMAND), "{error}");
        // Check mode changed nothing.
        assert_eq!(
            std::fs::read_to_string(root.join("generated/src/b.rs")).unwrap(),
            "fn b() { edited() }\n"
        );
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn write_mode_writes_only_changed_files() {
        let root = scratch("write");
        assert_eq!(
            ensure_files(&root, &sample(), Mode::Write).unwrap().len(),
            2
        );
        assert!(ensure_files(&root, &sample(), Mode::Write)
            .unwrap()
            .is_empty());
        std::fs::write(root.join("generated/a.rs"), "old").unwrap();
        let written = ensure_files(&root, &sample(), Mode::Write).unwrap();
        assert_eq!(written, vec![root.join("generated/a.rs")]);
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_failed_write_leaves_the_old_files_whole() {
        let root = scratch("atomic");
        ensure_files(&root, &sample(), Mode::Write).unwrap();
        let mut files = sample();
        files[0].contents = "fn a() { new() }\n".into();
        // A directory where the second file's parent should be makes its write fail.
        files.push(GeneratedFile {
            relative_path: "generated/blocked/c.rs",
            contents: "x".into(),
        });
        std::fs::write(root.join("generated/blocked"), "a file, not a directory").unwrap();
        assert!(ensure_files(&root, &files, Mode::Write).is_err());
        assert_eq!(
            std::fs::read_to_string(root.join("generated/a.rs")).unwrap(),
            "fn a() {}\n"
        );
        assert!(!root.join("generated/.a.rs.regenerate.tmp").exists());
        std::fs::remove_dir_all(&root).unwrap();
    }
}
