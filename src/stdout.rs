//! Standard output and standard error that cannot panic (`println!` panics on a closed
//! pipe or a full disk).
//!
//! `out!`/`outln!` write to standard output and return a [`Result`]: a reader that
//! closed the pipe (`tmdopt simulate | head -1`) is [`StdoutError::Closed`], which ends
//! the program quietly with exit code 0 (as ripgrep does); any other failure (`> /dev/full`)
//! is [`StdoutError::Failed`], one line on standard error and exit code 1. Each write is
//! flushed, so that the failure surfaces where it happens and not at exit, where Rust
//! would drop it. `errln!` writes a line to standard error and ignores failures: there
//! is nowhere left to report them.

use std::io::Write as _;

/// Standard output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum StdoutError {
    /// The reader closed the pipe: the program ends quietly.
    #[error("standard output closed")]
    Closed,
    /// Any other failure (a full disk, a read-only file): the OS's message.
    #[error("cannot write to standard output: {0}")]
    Failed(String),
}

/// Writes `text` to standard output and flushes it.
pub fn write(text: &str) -> Result<(), StdoutError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::BrokenPipe => StdoutError::Closed,
            _ => StdoutError::Failed(crate::error::io_message(&e)),
        })
}

/// `print!` that returns a [`StdoutError`] instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::stdout::write(&format!($($arg)*))
    };
}

/// `println!` that returns a [`StdoutError`] instead of panicking.
macro_rules! outln {
    () => {
        $crate::stdout::write("\n")
    };
    ($($arg:tt)*) => {
        $crate::stdout::write(&format!("{}\n", format_args!($($arg)*)))
    };
}

/// `errln!` that ignores a failure to write (a closed or full standard error).
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}
