//! The command's printing: writes to standard output and standard error that return their
//! errors, a closed pipe ending the printing quietly, and the exit code that the first other
//! failure sets.

use std::fmt;
use std::io::{self, Write};
use std::process::ExitCode;

/// Which standard stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stream {
    Out,
    Err,
}

impl fmt::Display for Stream {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stream::Out => "standard output",
            Stream::Err => "standard error",
        })
    }
}

/// All the printing of the command: writes that return their errors, remembered per stream.
/// After a stream failed, nothing more is written to it; [`Console::finish`] turns the first
/// failure into the exit code.
#[derive(Default)]
pub(crate) struct Console {
    failed: [Option<io::Error>; 2],
}

impl Console {
    pub(crate) fn out(&mut self, text: fmt::Arguments) {
        let _ = self.write(Stream::Out, text);
    }

    pub(crate) fn err(&mut self, text: fmt::Arguments) {
        let _ = self.write(Stream::Err, text);
    }

    /// Writes and flushes `text`; a failure is remembered and returned.
    fn write(&mut self, stream: Stream, text: fmt::Arguments) -> io::Result<()> {
        let slot = &mut self.failed[stream as usize];
        if slot.is_some() {
            return Err(io::Error::other("the stream failed before"));
        }
        let result = match stream {
            Stream::Out => write_flush(&mut io::stdout().lock(), text),
            Stream::Err => write_flush(&mut io::stderr().lock(), text),
        };
        if let Err(e) = &result {
            *slot = Some(io::Error::new(e.kind(), e.to_string()));
        }
        result
    }

    /// The exit code: `code` if every write succeeded or a pipe was closed, 2 (with one line
    /// on standard error, if it still works) if a stream failed otherwise.
    pub(crate) fn finish(mut self, code: u8) -> ExitCode {
        let broken = [Stream::Out, Stream::Err].into_iter().find_map(|s| {
            let e = self.failed[s as usize].as_ref()?;
            (e.kind() != io::ErrorKind::BrokenPipe).then(|| (s, e.to_string()))
        });
        match broken {
            None => ExitCode::from(code),
            Some((stream, e)) => {
                self.failed[Stream::Err as usize] = None;
                self.err(format_args!("error: cannot write to {stream}: {e}\n"));
                ExitCode::from(2)
            }
        }
    }
}

pub(crate) fn write_flush(w: &mut impl Write, text: fmt::Arguments) -> io::Result<()> {
    w.write_fmt(text)?;
    w.flush()
}
