//! `mimic-ls [--stdio]`: the MIMIC language server.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match mimic_ls::parse_args(&args) {
        Ok(mimic_ls::Cli::Stdio) => {
            mimic_ls::memory::configure_heap();
            mimic_ls::run_stdio()
        }
        Ok(mimic_ls::Cli::Version) => {
            println!("mimic-ls {}", env!("CARGO_PKG_VERSION"));
            ExitCode::SUCCESS
        }
        Ok(mimic_ls::Cli::Help) => {
            print!("{}", mimic_ls::USAGE);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("mimic-ls: {e}\n\n{}", mimic_ls::USAGE);
            ExitCode::from(2)
        }
    }
}
