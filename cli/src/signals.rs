//! Ctrl-C and SIGTERM: the command's handler sets a flag instead of ending
//! the process, and everything long checks it: a run before each sample, a
//! study before each trial and each sample, the writer before each file and
//! before it places the set. An interrupted command removes what it had
//! started to write and exits with code 2.

use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Installs the handler of Ctrl-C (SIGINT) and SIGTERM, once per process.
/// If no handler can be installed the signals keep their default action.
pub fn install() {
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
}

/// Whether Ctrl-C or SIGTERM has arrived.
#[must_use]
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}
