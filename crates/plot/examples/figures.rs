//! Draws every picture and the report of a finished run:
//!
//! ```sh
//! cargo run --release -p tripod-plot --example figures -- RESULTS_DIR OUT_DIR [CONFIG]
//! ```
//!
//! reads `RESULTS_DIR/simulation.csv` (written by `tripod simulate --out
//! RESULTS_DIR`), takes the robot from `CONFIG` (a TOML file; default: the
//! embedded paper robot, which must be the one that made the run) and writes
//! the files of `tripod_plot::write_all` into `OUT_DIR`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 || args.len() > 3 {
        eprintln!("usage: figures RESULTS_DIR OUT_DIR [CONFIG]");
        return ExitCode::from(2);
    }
    let results = PathBuf::from(&args[0]);
    let out = PathBuf::from(&args[1]);
    let cfg = match args.get(2) {
        Some(p) => match tripod_config::load(p.as_ref()) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(3);
            }
        },
        None => tripod_config::paper_robot(),
    };
    let started = Instant::now();
    let series = match tripod_plot::Series::from_path(&results.join("simulation.csv")) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(5);
        }
    };
    let loaded = started.elapsed().as_secs_f64();
    match tripod_plot::write_all(&series, &cfg, &out, &tripod_plot::Options::default()) {
        Ok(paths) => {
            for p in &paths {
                println!("wrote {}", p.display());
            }
            println!(
                "{} samples: read in {:.3} s, drew and wrote in {:.3} s",
                series.len(),
                loaded,
                started.elapsed().as_secs_f64() - loaded
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(5)
        }
    }
}
