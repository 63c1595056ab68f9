//! The `tripod` command. All the work is in the library (`tripod::run`).

use std::process::ExitCode;

fn main() -> ExitCode {
    match tripod::run(std::env::args_os()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => e.report(),
    }
}
