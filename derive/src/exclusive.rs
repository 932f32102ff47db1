//! One Symbolica thread at a time within a process, for callers that run
//! work on several threads (a test harness): Symbolica's restricted mode
//! aborts the process when a second thread uses it while the first is alive.
//!
//! A mutex alone is not enough. A thread that has used Symbolica still counts
//! as a Symbolica thread until it has ended and its thread-local state is gone,
//! which happens after the code that held the mutex has returned. So
//! [`symbolica_lock`] also remembers the last thread that held it and, in
//! another thread, waits until that one has ended (Linux: its entry under
//! `/proc/self/task` is gone) before it returns. It never holds the mutex while
//! it waits, so the last thread may take it again meanwhile.

use std::marker::PhantomData;
use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};
use std::time::Duration;

/// The last thread that held the lock: its entry under `/proc/self/task`, or
/// `None` where the platform has none (then the mutex alone serialises).
static LAST_HOLDER: Mutex<Option<PathBuf>> = Mutex::new(None);

/// The calling thread's entry under `/proc/self/task`, if the platform has one.
fn this_thread() -> Option<PathBuf> {
    let link = std::fs::read_link("/proc/thread-self").ok()?;
    // The link reads `PID/task/TID`.
    let tid = link.file_name()?.to_owned();
    Some(PathBuf::from("/proc/self/task").join(tid))
}

/// Held while the calling thread may use Symbolica; not `Send`, since the
/// lock belongs to the thread that took it.
pub struct SymbolicaLock {
    _guard: MutexGuard<'static, Option<PathBuf>>,
    _this_thread: PhantomData<*const ()>,
}

/// Waits until no other thread of the process can be a Symbolica thread, then
/// holds the lock until the returned value is dropped.
pub fn symbolica_lock() -> SymbolicaLock {
    let me = this_thread();
    loop {
        // A thread that panicked while holding the lock leaves nothing that
        // the next one depends on, so a poisoned lock is still usable.
        let mut last = LAST_HOLDER
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let other_alive = match (&*last, &me) {
            (Some(previous), Some(me)) => previous != me && previous.exists(),
            _ => false,
        };
        if other_alive {
            drop(last);
            std::thread::sleep(Duration::from_millis(1));
            continue;
        }
        last.clone_from(&me);
        return SymbolicaLock {
            _guard: last,
            _this_thread: PhantomData,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_next_thread_waits_until_the_last_holder_has_ended() {
        let first_ended = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let flag = first_ended.clone();
        // The second thread starts only once the first has held and released
        // the lock: other tests of this harness take it too, and a timed
        // start would let the second win a race against the first for it.
        let (released, first_released) = std::sync::mpsc::channel();
        let first = std::thread::spawn(move || {
            let lock = symbolica_lock();
            drop(lock);
            released.send(()).unwrap();
            // The lock is free, but this thread lives on for a while.
            std::thread::sleep(Duration::from_millis(200));
            flag.store(true, std::sync::atomic::Ordering::SeqCst);
        });
        first_released.recv().unwrap();
        let second = std::thread::spawn(move || {
            let _lock = symbolica_lock();
            first_ended.load(std::sync::atomic::Ordering::SeqCst)
        });
        first.join().unwrap();
        let saw_first_ended = second.join().unwrap();
        if this_thread().is_some() {
            assert!(
                saw_first_ended,
                "the second thread took the lock while the first was alive"
            );
        }
        // The same thread takes it again at once.
        drop(symbolica_lock());
        drop(symbolica_lock());
    }
}
