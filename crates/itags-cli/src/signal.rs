//! SIGINT (Ctrl-C) and SIGTERM: every command stops with status 130 and
//! never leaves half a file (output files are renamed into place whole,
//! under [`WRITING`]). `solve` first asks its run to stop and writes the
//! best answer found; `experiment` has a handler of its own (it says how
//! many runs it saved).

use itags::Cancel;

use crate::common::{EXIT_INTERRUPTED, WRITING};

/// On a signal: once no output file is being written, say so and exit
/// with status 130.
pub fn exit_on_interrupt() {
    let _ = ctrlc::set_handler(|| exit_interrupted("interrupted"));
}

/// On a first signal, raise `cancel` (the run stops at its next check and
/// the command writes what it has); on a second, exit at once (once no
/// output file is being written).
pub fn cancel_on_interrupt(cancel: Cancel) {
    let _ = ctrlc::set_handler(move || {
        if cancel.is_cancelled() {
            exit_interrupted("interrupted again: stopped at once, nothing written");
        }
        cancel.cancel();
    });
}

/// Says `what`, then exits 130 once no file is being written.
fn exit_interrupted(what: &str) -> ! {
    let _writing = WRITING.lock();
    say!("{what}");
    std::process::exit(EXIT_INTERRUPTED.into());
}
