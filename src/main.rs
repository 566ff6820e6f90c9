//! The `cushion` binary: parse, run, map the result to an exit code:
//! 0 success, 1 bad input (a file, field or value that cannot be used),
//! 2 bad usage (clap's argument errors, and usage errors found later).

use clap::Parser;

mod cli;

fn main() -> std::process::ExitCode {
    // Past a file-size limit (`ulimit -f`), a write fails with EFBIG and
    // is reported as any other write failure (exit 1) instead of the
    // signal SIGXFSZ killing the process in the middle of a file.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_IGN before any thread
    // starts; no handler runs.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
    let cli = match cli::Cli::try_parse() {
        Ok(c) => c,
        // `--help` and `--version` exit 0; argument errors exit 2.
        Err(e) => e.exit(),
    };
    match cli::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => match e.downcast_ref::<clap::Error>() {
            Some(usage) => {
                let _ = usage.print();
                std::process::ExitCode::from(2)
            }
            None => {
                eprintln!("error: {e:#}");
                std::process::ExitCode::from(1)
            }
        },
    }
}
