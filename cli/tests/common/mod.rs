//! Helpers shared by the command-line tests: scratch directories, running
//! the `wip` binary, listing what a directory holds.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh, empty directory under the system's temporary directory.
pub fn scratch(name: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "wip-cli-{}-{}-{name}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `wip` with `arguments`: (exit code, stdout, stderr). `WIP_BIN`
/// names another build of `wip` to run instead of this crate's. A run that
/// takes more than [`time_limit`] is killed and reported with exit code −2, so
/// that unbounded work fails a test instead of hanging it.
pub fn wip(arguments: &[&str]) -> (i32, String, String) {
    use std::io::Read as _;
    let binary = std::env::var("WIP_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_wip").to_string());
    let mut child = Command::new(binary)
        .args(arguments)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Read both pipes on their own threads so that a full pipe never blocks the child.
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut text = Vec::new();
        let _ = stdout.read_to_end(&mut text);
        text
    });
    let err = std::thread::spawn(move || {
        let mut text = Vec::new();
        let _ = stderr.read_to_end(&mut text);
        text
    });
    let started = std::time::Instant::now();
    let code = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status.code().unwrap_or(-1);
        }
        if started.elapsed() > time_limit() {
            let _ = child.kill();
            let _ = child.wait();
            break -2;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    let mut stderr_text = String::from_utf8_lossy(&err.join().unwrap()).into_owned();
    if code == -2 {
        stderr_text.push_str(&format!("\n(killed after {:?})", time_limit()));
    }
    (
        code,
        String::from_utf8_lossy(&out.join().unwrap()).into_owned(),
        stderr_text,
    )
}

/// The longest a run of `wip` may take in a test: 120 s, or
/// `WIP_TIME_LIMIT_SECS`.
pub fn time_limit() -> std::time::Duration {
    let seconds = std::env::var("WIP_TIME_LIMIT_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(120);
    std::time::Duration::from_secs(seconds)
}

/// The names of the files in `dir`, sorted; none if it does not exist.
pub fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir).map_or(Vec::new(), |entries| {
        entries
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect()
    });
    names.sort();
    names
}
